# Golden replay tests (docs/replay.md): the committed flight recording replayed in
# lockstep into a fresh estimator and a fresh mpc_guidance must reproduce the recorded
# outputs bit for bit. Skipped (77) until the services and tests/golden/flight.mcap exist.
# By hand: `tests/golden/golden.sh BUILD "" estimator|mpc_guidance|all`; refresh the
# recording on purpose with `tests/golden/refresh.sh BUILD` (builds what it needs).
if(KITE_BUILD_TESTS AND TARGET kite-replay)
  foreach(which estimator mpc_guidance)
    add_test(NAME golden_${which}
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/golden.sh ${CMAKE_BINARY_DIR} "" ${which})
    set_tests_properties(golden_${which} PROPERTIES LABELS integration TIMEOUT 120
                         SKIP_RETURN_CODE 77)
  endforeach()
endif()
