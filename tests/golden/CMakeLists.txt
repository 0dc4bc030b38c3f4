# Golden replay tests (docs/replay.md): the committed flight recording replayed in
# lockstep into a fresh estimator and a fresh mpc_guidance must reproduce the recorded
# outputs bit for bit. Skipped (77) until the services and tests/golden/flight.mcap exist.
if(KITE_BUILD_TESTS AND TARGET kite-replay)
  add_test(NAME golden_replay COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/golden.sh ${CMAKE_BINARY_DIR})
  set_tests_properties(golden_replay PROPERTIES LABELS integration TIMEOUT 120 SKIP_RETURN_CODE 77)
endif()
