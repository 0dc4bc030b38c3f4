# Hot standbys in flight (issue 14): the owner of each of the four services SIGKILLed with a
# standby running, and the estimator owner out for 10 s and 30 s (standby_test.py). One
# flight of 30-50 s per case, each inside its own network namespace.
if(KITE_BUILD_TESTS)
  find_package(Python3 COMPONENTS Interpreter REQUIRED)
  set(_ns ${CMAKE_SOURCE_DIR}/tests/netns/run_in_netns.sh)
  foreach(_case kill_estimator kill_path_planner kill_mpc_guidance kill_tracking_loop
                estimator_outage_10s estimator_outage_30s)
    add_test(NAME standby_${_case}
             COMMAND ${_ns} ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/standby_test.py
                     ${CMAKE_BINARY_DIR}/bin ${_case})
    set_tests_properties(standby_${_case} PROPERTIES LABELS "integration;standby" TIMEOUT 300
                         RUN_SERIAL TRUE)
  endforeach()
endif()
