# Guidance benchmarks: QP solve and full guidance step (prediction + reference search +
# linearisation + QP) at H = 30. `guidance-bench --json` prints the percentile figures;
# `guidance_benchmark` is the Google Benchmark view of the same work.
if(NOT KITE_BUILD_BENCH)
  return()
endif()
add_library(kite_guidance_bench_common STATIC bench_common.cpp)
target_link_libraries(kite_guidance_bench_common PUBLIC kite_stats kite_mpc kite_planner kite_qp PRIVATE kite_warnings)
target_include_directories(kite_guidance_bench_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

add_executable(guidance-bench guidance_bench.cpp)
target_link_libraries(guidance-bench PRIVATE kite_guidance_bench_common nlohmann_json::nlohmann_json
                      CLI11::CLI11 kite_warnings)

add_executable(guidance_benchmark guidance_benchmark.cpp)
target_link_libraries(guidance_benchmark PRIVATE kite_guidance_bench_common benchmark::benchmark
                      kite_warnings)

kite_test(NAME guidance_bench_common_test SOURCES test/bench_common_test.cpp
          DEPS kite_guidance_bench_common LABELS unit)
