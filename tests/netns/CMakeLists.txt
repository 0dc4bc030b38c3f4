# The network-namespace wrapper that every process-starting test runs under.
if(KITE_BUILD_TESTS)
  set(_w ${CMAKE_CURRENT_SOURCE_DIR}/run_in_netns.sh)
  add_test(NAME netns_propagates_exit_code
           COMMAND /bin/sh -c "${_w} /bin/sh -c 'exit 3'; test $? -eq 3")
  add_test(NAME netns_only_loopback
           COMMAND ${_w} /bin/sh -c "test \"$(ip -o link show | wc -l)\" -eq 1 && ip -o link show | grep -q ' lo:' && ip -o addr show lo | grep -q 127.0.0.1")
  set_tests_properties(netns_propagates_exit_code netns_only_loopback PROPERTIES LABELS integration TIMEOUT 20)
endif()
