# kite-viewer (README.md): operator page + Foxglove WebSocket over Boost.Beast.
find_package(Boost 1.74 QUIET)
if(TARGET kite_recording AND Boost_FOUND)
  add_executable(kite-viewer main.cpp server.cpp)
  target_include_directories(kite-viewer PRIVATE ${CMAKE_SOURCE_DIR}/services)
  target_link_libraries(kite-viewer PRIVATE kite_viewer kite_recording kite_replay_io kite_mcap
                        kite_service kite_svc kite_dds Boost::boost spdlog::spdlog CLI11::CLI11
                        nlohmann_json::nlohmann_json Threads::Threads kite_warnings)
  target_compile_definitions(kite-viewer PRIVATE
                             KITE_VIEWER_WWW_DIR="${CMAKE_CURRENT_SOURCE_DIR}/www")
  # GCC 12 flags Asio's own scheduler (inlined here, -O3) with -Wnull-dereference: a false
  # positive in /usr/include/boost/asio/detail/impl/scheduler.ipp, not in our code.
  set_source_files_properties(server.cpp PROPERTIES COMPILE_OPTIONS -Wno-null-dereference)
  install(DIRECTORY www/ DESTINATION share/kite_guidance/viewer/www)
elseif(NOT Boost_FOUND)
  message(WARNING "kite-viewer not built: Boost (libboost-dev) not found; run deploy/setup.sh")
endif()
