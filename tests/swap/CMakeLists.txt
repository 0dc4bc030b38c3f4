# Integration tests of the checked hand-over (issue 14 item 3, deploy/kite-swap): a live swap
# of each of the four services during a flight (two flights of two swaps) and a replacement
# MPC with other weights that is refused. Each case inside its own network namespace.
if(KITE_BUILD_TESTS)
  find_package(Python3 COMPONENTS Interpreter REQUIRED)
  foreach(_case live_estimator_planner live_mpc_tracking refused_mpc_weights)
    add_test(NAME swap_${_case}
             COMMAND ${CMAKE_SOURCE_DIR}/tests/netns/run_in_netns.sh ${Python3_EXECUTABLE}
                     ${CMAKE_CURRENT_SOURCE_DIR}/swap_test.py ${CMAKE_BINARY_DIR}/bin ${_case})
    set_tests_properties(swap_${_case} PROPERTIES LABELS "integration;swap" TIMEOUT 300
                         RUN_SERIAL TRUE)
  endforeach()
endif()
