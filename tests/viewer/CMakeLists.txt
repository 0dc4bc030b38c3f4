# kite-viewer integration tests (services/viewer/README.md), in network namespaces.
# viewer_flight: Foxglove client vs. the recording, the operator page in headless
#   Chromium, bad input; artifacts (screenshot, received.json, flight.mcap) in
#   build/tests/viewer_flight/.
# viewer_load: a client that never reads and ten clients at once, interleaved with runs
#   without a viewer: missed deadlines and latency within the spread (figures.json).
# Both skip (77) without tests/node/node_modules or chromium (deploy/setup.sh).
if(TARGET kite-viewer AND KITE_BUILD_TESTS)
  set(_netns ${CMAKE_SOURCE_DIR}/tests/netns/run_in_netns.sh)
  add_test(NAME viewer_flight
           COMMAND ${_netns} sh ${CMAKE_CURRENT_SOURCE_DIR}/viewer_flight.sh ${CMAKE_SOURCE_DIR}
                   ${CMAKE_BINARY_DIR}/bin ${CMAKE_BINARY_DIR}/tests/viewer_flight)
  set_tests_properties(viewer_flight PROPERTIES LABELS integration TIMEOUT 240 SKIP_RETURN_CODE 77
                       RUN_SERIAL TRUE)
  add_test(NAME viewer_load
           COMMAND ${_netns} python3 ${CMAKE_CURRENT_SOURCE_DIR}/viewer_load.py
                   --bin ${CMAKE_BINARY_DIR}/bin --out ${CMAKE_BINARY_DIR}/tests/viewer_load
                   --runs 3 --duration 25 --clients 10 --stalled --check)
  set_tests_properties(viewer_load PROPERTIES LABELS integration TIMEOUT 400 SKIP_RETURN_CODE 77
                       RUN_SERIAL TRUE)
endif()
