# libFuzzer targets (KITE_FUZZ=ON, clang; .ci/run runs each for a bounded time on its
# committed corpus, tests/fuzz/run.sh). fuzz-make-seeds wrote the corpora's seed files.
if(NOT KITE_FUZZ)
  return()
endif()
add_executable(fuzz-hwlink hwlink_fuzz.cpp)
target_link_libraries(fuzz-hwlink PRIVATE kite_hwlink kite_warnings)
target_link_options(fuzz-hwlink PRIVATE -fsanitize=fuzzer)

add_executable(fuzz-mcap mcap_fuzz.cpp)
target_link_libraries(fuzz-mcap PRIVATE kite_mcap kite_warnings)
target_link_options(fuzz-mcap PRIVATE -fsanitize=fuzzer)

add_executable(fuzz-make-seeds make_seeds.cpp)
target_link_libraries(fuzz-make-seeds PRIVATE kite_hwlink kite_mcap kite_warnings)
