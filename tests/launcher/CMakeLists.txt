# Integration tests of deploy/kite-run's supervision (launcher_test.py: bad options,
# survivors, the monitor killed, a refused configuration, the loss rule's counters) and the
# fault matrices of issue 12 (bench/system/fault_matrix.py --profile test --assert-no-crash).
# Each case inside its own network namespace.
if(KITE_BUILD_TESTS)
  find_package(Python3 COMPONENTS Interpreter REQUIRED)
  set(_ns ${CMAKE_SOURCE_DIR}/tests/netns/run_in_netns.sh)
  set(_bin ${CMAKE_BINARY_DIR}/bin)
  foreach(_case bad_options survivors monitor_killed config_failure loss_rule)
    add_test(NAME launcher_${_case}
             COMMAND ${_ns} ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/launcher_test.py
                     ${_bin} ${_case})
    set_tests_properties(launcher_${_case} PROPERTIES LABELS integration TIMEOUT 240)
  endforeach()
  # The matrices: no crash in any asserted cell (1-10 % loss on all UDP and on DDS only,
  # 8 flights of 40 s; a 0.5 s and a 2 s SIGSTOP of each process, 6 flights of 40 s).
  # Expected to fail until the graded fallbacks of issue 12 (items 1 and 2) are in.
  set(_fm ${CMAKE_SOURCE_DIR}/bench/system/fault_matrix.py)
  add_test(NAME fault_matrix_loss
           COMMAND ${_ns} ${Python3_EXECUTABLE} ${_fm} --matrix loss --profile test --bin ${_bin}
                   --assert-no-crash --json ${CMAKE_BINARY_DIR}/tests/fault_matrix_loss.json)
  add_test(NAME fault_matrix_stall
           COMMAND ${_ns} ${Python3_EXECUTABLE} ${_fm} --matrix stall --profile test --bin ${_bin}
                   --assert-no-crash --json ${CMAKE_BINARY_DIR}/tests/fault_matrix_stall.json)
  set_tests_properties(fault_matrix_loss fault_matrix_stall PROPERTIES
                       LABELS "integration;fault_matrix" TIMEOUT 900 RUN_SERIAL TRUE)
endif()
