# The install layout of /opt/kite against the systemd units (cmake/install.cmake). Label
# integration: it needs every kite-* executable built (the unit-only sanitizer build does not).
if(KITE_BUILD_TESTS)
  add_test(NAME install_layout
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
  set_tests_properties(install_layout PROPERTIES LABELS integration TIMEOUT 120)
endif()
