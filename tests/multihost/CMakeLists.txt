# Multi-host tests: two "hosts" = two network namespaces joined by a veth pair, both
# inside one outer `unshare -n` namespace the test creates (tests/multihost/two_hosts.sh),
# so no packet can reach the real network. Writer/reader: the tests/dds programs
# (dds_test_writer, dds_test_reader) with their network options (--allowed,
# --discovery-server ADDR:PORT; tests/dds/net_args.hpp).

find_program(KITE_IP_TOOL ip PATHS /usr/sbin /sbin)
find_program(KITE_UNSHARE unshare)
if(KITE_BUILD_TESTS AND KITE_IP_TOOL AND KITE_UNSHARE)
  set(_mh ${CMAKE_CURRENT_SOURCE_DIR})
  foreach(_case initial_peers initial_peers_loopback excluded_whitelist link_failover discovery_server)
    add_test(NAME multihost_${_case}
             COMMAND ${_mh}/two_hosts.sh ${_case} ${CMAKE_BINARY_DIR}/bin ${CMAKE_SOURCE_DIR})
    set_tests_properties(multihost_${_case} PROPERTIES LABELS integration TIMEOUT 60)
  endforeach()
  # The DDS test programs secured (--keystore): the keystore is made first.
  add_test(NAME multihost_initial_peers_secured
           COMMAND ${_mh}/two_hosts.sh initial_peers_secured ${CMAKE_BINARY_DIR}/bin ${CMAKE_SOURCE_DIR})
  set_tests_properties(multihost_initial_peers_secured PROPERTIES LABELS integration TIMEOUT 110)
  # The real services across the two hosts (system_map.yaml), 20 s of flight; skipped
  # (77) until the kite-* executables are built and bind the `dds` config section.
  add_test(NAME multihost_system
           COMMAND ${_mh}/two_hosts_system.sh ${CMAKE_BINARY_DIR}/bin ${CMAKE_SOURCE_DIR} 20)
  # Secured (docs/security.md). Until 2026-12-21 it ran with KITE_MH_INSECURE=1: the DDS
  # Security handshakes and encrypted discovery at start overflowed the OS-default receive
  # buffers of the discovery (metatraffic) sockets; dds.socket_receive_buffer_bytes (4 MiB)
  # fixed that (docs/security.md, "Start-up burst").
  set_tests_properties(multihost_system PROPERTIES LABELS integration TIMEOUT 90 SKIP_RETURN_CODE 77)
  # Issue 14: a hot standby of the MPC on host A takes over when host B (the owner's) loses
  # its link (two_hosts_system.sh MODE standby, 30 s, secured: the standby's own identity).
  add_test(NAME multihost_standby
           COMMAND ${_mh}/two_hosts_system.sh ${CMAKE_BINARY_DIR}/bin ${CMAKE_SOURCE_DIR} 30 standby)
  set_tests_properties(multihost_standby PROPERTIES LABELS "integration;standby" TIMEOUT 120
                       SKIP_RETURN_CODE 77)
endif()

# Host maps and systemd units: render every host of every shipped map, verify the units.
find_package(Python3 COMPONENTS Interpreter)
if(KITE_BUILD_TESTS AND Python3_Interpreter_FOUND)
  add_test(NAME deploy_hosts_render
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/render_test.py ${CMAKE_SOURCE_DIR}
                   ${CMAKE_BINARY_DIR}/bin)
  set_tests_properties(deploy_hosts_render PROPERTIES LABELS unit TIMEOUT 30)
  add_test(NAME deploy_systemd_verify
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/systemd_verify.sh ${CMAKE_SOURCE_DIR})
  set_tests_properties(deploy_systemd_verify PROPERTIES LABELS unit TIMEOUT 30)
endif()
