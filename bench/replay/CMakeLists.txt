# Recorder cost / replay timing figures: replay_bench_traffic + bench.sh (docs/replay.md).
if(TARGET kite-recorder)
  add_executable(replay_bench_traffic bench_traffic.cpp)
  target_link_libraries(replay_bench_traffic PRIVATE kite_stats kite_dds kite_warnings)
endif()
