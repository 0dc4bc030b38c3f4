# kite_svc: what every service shell shares (DDS <-> cascade message conversion, health
# reporting with cycle-time statistics, the hardware-link loopback UDP socket pair,
# real-time and DDS command-line options, the core settings taken from the system
# config). Never linked by a core library.
add_library(kite_svc STATIC convert.cpp health.cpp runtime.cpp core_settings.cpp loopback_udp.cpp ownership.cpp)
target_include_directories(kite_svc PUBLIC ${CMAKE_SOURCE_DIR}/services)
target_link_libraries(kite_svc PUBLIC kite_dds kite_cascade kite_service kite_system_config kite_sim
                      kite_hwlink kite_hwlink_convert kite_standby spdlog::spdlog CLI11::CLI11 PRIVATE kite_stats kite_warnings)

# svc_common_test: the sim/truth conversion (unit); loopback_udp_test: the hardware-link
# socket pair, in a network namespace (it binds sockets).
# Round trip of every IDL <-> cascade conversion (issue 17).
kite_test(NAME svc_convert_test SOURCES test/convert_test.cpp DEPS kite_svc LABELS unit)
kite_test(NAME svc_common_test SOURCES test/svc_common_test.cpp DEPS kite_svc LABELS unit)
if(KITE_BUILD_TESTS)
  add_executable(loopback_udp_test test/loopback_udp_test.cpp)
  set_target_properties(loopback_udp_test PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  target_link_libraries(loopback_udp_test PRIVATE kite_svc GTest::gtest GTest::gtest_main kite_warnings)
  add_test(NAME loopback_udp
           COMMAND ${CMAKE_SOURCE_DIR}/tests/netns/run_in_netns.sh $<TARGET_FILE:loopback_udp_test>)
  set_tests_properties(loopback_udp PROPERTIES LABELS integration TIMEOUT 30)
endif()
