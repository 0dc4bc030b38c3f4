# qp_bench: Google Benchmark of RiccatiIpm<2,1> at H = 30, plus `--figures` driver that
# prints p50/p99/max solve time and iteration counts as JSON.
if(KITE_BUILD_BENCH)
  add_executable(qp_bench qp_bench.cpp)
  target_link_libraries(qp_bench PRIVATE kite_stats kite_qp benchmark::benchmark kite_warnings)
endif()
