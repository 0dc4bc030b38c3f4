# System tests (label integration): the whole ground station as separate processes over
# DDS, started through deploy/kite-run, each test case inside its own network namespace
# (tests/netns/run_in_netns.sh). About 3 minutes in total on 2 cores.
if(KITE_BUILD_TESTS)
  add_executable(system_test system_test.cpp)
  set_target_properties(system_test PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  target_link_libraries(system_test PRIVATE GTest::gtest GTest::gtest_main nlohmann_json::nlohmann_json kite_warnings)
  target_compile_definitions(system_test PRIVATE KITE_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                             KITE_BINARY_DIR="${CMAKE_BINARY_DIR}")
  set(_svc kite-kite_sim kite-sensor_acquisition kite-estimator kite-path_planner
           kite-mpc_guidance kite-tracking_loop kite-monitor)
  if(TARGET kite-fly)
    list(APPEND _svc kite-fly)
  endif()
  add_dependencies(system_test ${_svc})
  foreach(_case FullFlight GuidanceKilled EstimatorKilled MachineStall CorruptFrames
                LinkForgedFutureFrame LinkSenderRestart LinkReplayedStream
                ServicesStartReportStop)
    add_test(NAME system_${_case}
             COMMAND ${CMAKE_SOURCE_DIR}/tests/netns/run_in_netns.sh $<TARGET_FILE:system_test>
                     --gtest_filter=System.${_case})
    set_tests_properties(system_${_case} PROPERTIES LABELS integration TIMEOUT 120)
  endforeach()
endif()
