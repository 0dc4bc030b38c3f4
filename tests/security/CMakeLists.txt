# DDS Security tests (docs/security.md), each inside its own network namespace.
add_executable(security_probe security_probe.cpp)
target_link_libraries(security_probe PRIVATE kite_dds kite_warnings)
add_executable(type_probe type_probe.cpp)
target_link_libraries(type_probe PRIVATE kite_dds kite_warnings)

if(KITE_BUILD_TESTS)
  # Bad keystores refused at start (exit 2, the file named); no flight.
  add_test(NAME security_startup_refusal
           COMMAND ${CMAKE_SOURCE_DIR}/tests/netns/run_in_netns.sh
                   ${CMAKE_CURRENT_SOURCE_DIR}/startup_refusal_test.sh ${CMAKE_BINARY_DIR}/bin
                   ${CMAKE_SOURCE_DIR})
  set_tests_properties(security_startup_refusal PROPERTIES LABELS integration TIMEOUT 240)
  # A secured flight with a rogue writer, a denied writer and a capture on lo.
  add_test(NAME security_secured_flight
           COMMAND ${CMAKE_SOURCE_DIR}/tests/netns/run_in_netns.sh
                   ${CMAKE_CURRENT_SOURCE_DIR}/secured_flight_test.sh ${CMAKE_BINARY_DIR}/bin
                   ${CMAKE_SOURCE_DIR} 25)
  set_tests_properties(security_secured_flight PROPERTIES LABELS integration TIMEOUT 180)
  # A writer of the project's type name and another layout is not matched (issue 13 item 6).
  add_test(NAME security_type_consistency
           COMMAND ${CMAKE_SOURCE_DIR}/tests/netns/run_in_netns.sh
                   ${CMAKE_CURRENT_SOURCE_DIR}/type_consistency_test.sh ${CMAKE_BINARY_DIR}/bin)
  set_tests_properties(security_type_consistency PROPERTIES LABELS integration TIMEOUT 60)
endif()
