# MCAP end-to-end tests: the kite-mcap CLI, and the Node ecosystem check (files written
# by our C++ writer must open and decode in @mcap/core + @foxglove/omgidl-serialization).
if(TARGET kite_mcap)
  kite_test(NAME mcap_node_check_test SOURCES node_check_test.cpp DEPS kite_mcap LABELS integration)
  kite_test(NAME mcap_cli_test SOURCES cli_test.cpp DEPS kite_mcap LABELS integration)
  if(TARGET mcap_cli_test AND TARGET kite-mcap)
    add_dependencies(mcap_cli_test kite-mcap)
  endif()
  if(TARGET kite_msgs AND TARGET mcap_node_check_test)
    # Also record real project types (generated PubSubTypes' serialize()).
    target_sources(mcap_node_check_test PRIVATE kite_msgs_sample.cpp)
    target_link_libraries(mcap_node_check_test PRIVATE kite_msgs)
    target_compile_definitions(mcap_node_check_test PRIVATE KITE_HAVE_KITE_MSGS=1)
  endif()
  # Sample writer for manual use and fuzzer seeds: mcap_make_sample OUT.mcap EXPECT.json [none|lz4|zstd]
  add_executable(mcap_make_sample make_sample.cpp)
  target_link_libraries(mcap_make_sample PRIVATE kite_mcap kite_warnings)
  set_target_properties(mcap_make_sample PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
endif()
if(TARGET kite_mcap)
  # CPU cost of recording the project's traffic: mcap_writer_cost [SECONDS] [DIR]
  add_executable(mcap_writer_cost writer_cost.cpp)
  target_link_libraries(mcap_writer_cost PRIVATE kite_mcap kite_warnings)
  set_target_properties(mcap_writer_cost PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
endif()
