# DDS tests: type round trips (unit) and the two-process deadline/latency/socket test
# (integration, inside a fresh network namespace through tests/netns/run_in_netns.sh).
kite_test(NAME dds_roundtrip_test SOURCES roundtrip_test.cpp DEPS kite_dds LABELS unit TIMEOUT 30)

foreach(_p dds_test_writer dds_test_reader)
  add_executable(${_p} ${_p}.cpp)
  target_link_libraries(${_p} PRIVATE kite_dds kite_stats kite_warnings)
endforeach()

if(KITE_BUILD_TESTS)
  add_executable(dds_two_process_test two_process_test.cpp)
  set_target_properties(dds_two_process_test PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  target_link_libraries(dds_two_process_test PRIVATE GTest::gtest GTest::gtest_main kite_warnings)
  target_compile_definitions(dds_two_process_test PRIVATE KITE_BINARY_DIR="${CMAKE_BINARY_DIR}")
  add_dependencies(dds_two_process_test dds_test_writer dds_test_reader)
  add_test(NAME dds_two_process
           COMMAND ${CMAKE_SOURCE_DIR}/tests/netns/run_in_netns.sh $<TARGET_FILE:dds_two_process_test>)
  set_tests_properties(dds_two_process PROPERTIES LABELS integration TIMEOUT 60)
endif()

# Several participants in one process (listener-mode reader, DataWaiter, late joiners,
# sockets), also inside its own network namespace.
if(KITE_BUILD_TESTS)
  add_executable(dds_inprocess_test inprocess_test.cpp)
  set_target_properties(dds_inprocess_test PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  target_link_libraries(dds_inprocess_test PRIVATE kite_dds GTest::gtest GTest::gtest_main kite_warnings)
  add_test(NAME dds_inprocess
           COMMAND ${CMAKE_SOURCE_DIR}/tests/netns/run_in_netns.sh $<TARGET_FILE:dds_inprocess_test>)
  set_tests_properties(dds_inprocess PROPERTIES LABELS integration TIMEOUT 60)
  add_test(NAME dds_inprocess_secured
           COMMAND ${CMAKE_SOURCE_DIR}/tests/netns/run_in_netns.sh
                   ${CMAKE_SOURCE_DIR}/tests/security/with_keystore.sh ${CMAKE_SOURCE_DIR}
                   ${CMAKE_BINARY_DIR}/bin $<TARGET_FILE:dds_inprocess_test>)
  set_tests_properties(dds_inprocess_secured PROPERTIES LABELS integration TIMEOUT 120)
endif()

# Discovery-server client mode against `fastdds discovery` with the project server profile.
find_program(FASTDDS_CLI fastdds)
if(KITE_BUILD_TESTS AND FASTDDS_CLI)
  add_test(NAME dds_discovery_server
           COMMAND ${CMAKE_SOURCE_DIR}/tests/netns/run_in_netns.sh
                   ${CMAKE_CURRENT_SOURCE_DIR}/discovery_server_test.sh ${CMAKE_BINARY_DIR}/bin
                   ${CMAKE_SOURCE_DIR})
  set_tests_properties(dds_discovery_server PROPERTIES LABELS integration TIMEOUT 60)
endif()

# A SIGKILLed participant must not take the others down (kill_survival_test.sh): a victim
# writer killed 100 times beside a reader and a steady writer, default DDS settings.
if(KITE_BUILD_TESTS)
  add_test(NAME dds_kill_survival
           COMMAND ${CMAKE_SOURCE_DIR}/tests/netns/run_in_netns.sh
                   ${CMAKE_CURRENT_SOURCE_DIR}/kill_survival_test.sh ${CMAKE_BINARY_DIR}/bin 100)
  set_tests_properties(dds_kill_survival PROPERTIES LABELS integration TIMEOUT 120)
endif()
