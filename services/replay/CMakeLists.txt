# kite-replay (docs/replay.md) and kite_replay_io: type-erased serialized-sample readers
# and writers for every topic of the registry, shared with kite-recorder.
kite_library(NAME kite_replay_io SOURCES topic_io.cpp DEPS kite_dds kite_msgs kite_sample_header)
target_include_directories(kite_replay_io PUBLIC ${CMAKE_SOURCE_DIR}/services)

if(TARGET kite_mcap)
  add_executable(kite-replay main.cpp dds_port.cpp options.cpp)
  target_link_libraries(kite-replay PRIVATE kite_stats kite_recording kite_replay_io kite_replay_core kite_service kite_svc kite_mcap
                        kite_dds spdlog::spdlog CLI11::CLI11 kite_warnings)
endif()
