# Recorder / replay tests against small test publishers over DDS, inside a fresh network
# namespace (tests/netns/run_in_netns.sh): record everything, killed recorder + recover,
# timed replay with remap / start / end, lockstep reproduction and a deliberate change.
if(TARGET kite-recorder AND TARGET kite-replay)
  add_executable(replay_test_publisher test_publisher.cpp)
  add_executable(replay_test_echo test_echo.cpp)
  foreach(_p replay_test_publisher replay_test_echo)
    target_link_libraries(${_p} PRIVATE kite_dds kite_warnings)
    set_target_properties(${_p} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  endforeach()
  if(KITE_BUILD_TESTS)
    add_executable(replay_process_test replay_test.cpp)
    set_target_properties(replay_process_test PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
    target_link_libraries(replay_process_test PRIVATE kite_replay_io kite_mcap kite_dds
                          GTest::gtest GTest::gtest_main kite_warnings)
    target_compile_definitions(replay_process_test PRIVATE KITE_BINARY_DIR="${CMAKE_BINARY_DIR}")
    add_dependencies(replay_process_test replay_test_publisher replay_test_echo kite-recorder
                     kite-replay kite-mcap)
    add_test(NAME replay_process
             COMMAND ${CMAKE_SOURCE_DIR}/tests/netns/run_in_netns.sh $<TARGET_FILE:replay_process_test>)
    set_tests_properties(replay_process PROPERTIES LABELS integration TIMEOUT 180)
    # The same, secured: a fresh keystore, the in-process participants, the test
    # publishers and kite-recorder / kite-replay all with DDS Security (docs/security.md).
    add_test(NAME replay_process_secured
             COMMAND ${CMAKE_SOURCE_DIR}/tests/netns/run_in_netns.sh
                     ${CMAKE_SOURCE_DIR}/tests/security/with_keystore.sh ${CMAKE_SOURCE_DIR}
                     ${CMAKE_BINARY_DIR}/bin $<TARGET_FILE:replay_process_test>)
    set_tests_properties(replay_process_secured PROPERTIES LABELS integration TIMEOUT 240)
  endif()
endif()

# kite-recorder and kite-replay under a multi-host `dds` config (two network namespaces
# joined by a veth, tests/multihost/netns_pair.sh): replay on A, recorder on B.
find_program(KITE_REPLAY_IP_TOOL ip PATHS /usr/sbin /sbin)
if(KITE_BUILD_TESTS AND TARGET kite-recorder AND TARGET kite-replay AND KITE_REPLAY_IP_TOOL)
  add_test(NAME replay_two_hosts
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/two_hosts_record.sh ${CMAKE_BINARY_DIR}/bin ${CMAKE_SOURCE_DIR})
  set_tests_properties(replay_two_hosts PROPERTIES LABELS integration TIMEOUT 110 SKIP_RETURN_CODE 77)
endif()
