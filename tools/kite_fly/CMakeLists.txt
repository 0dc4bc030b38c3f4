# kite-fly: the cascade in one process against the simulated kite (issue 4, items 5, 6).
# The closed-loop runner is a library so that tests/closed_loop and bench/fly fly it too.
add_library(kite_fly_lib STATIC flight.cpp output.cpp)
target_include_directories(kite_fly_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(kite_fly_lib PUBLIC kite_cascade kite_stats kite_system_config kite_sim kite_hwlink kite_hwlink_convert
                      nlohmann_json::nlohmann_json PRIVATE kite_warnings)

add_executable(kite-fly main.cpp)
target_compile_definitions(kite-fly PRIVATE KITE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_link_libraries(kite-fly PRIVATE kite_fly_lib CLI11::CLI11 kite_warnings)

# The process itself: exit code 0 and a complete run directory (tools/kite_fly/test).
if(KITE_BUILD_TESTS)
  add_test(NAME kite_fly_exit
           COMMAND ${CMAKE_SOURCE_DIR}/tests/netns/run_in_netns.sh
                   ${CMAKE_CURRENT_SOURCE_DIR}/test/kite_fly_exit.sh $<TARGET_FILE:kite-fly>
                   ${CMAKE_SOURCE_DIR})
  set_tests_properties(kite_fly_exit PROPERTIES LABELS integration TIMEOUT 300)
endif()
