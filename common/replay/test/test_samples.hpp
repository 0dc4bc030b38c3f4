// The test type of the replay tests (replay_core_test, replay_engine_test): its IDL and its
// CDR samples, serialized little-endian by hand.
#pragma once

#include <cstdint>
#include <cstring>
#include <vector>

namespace kite::replay::test {

// module s { struct Header { unsigned long long stamp_ns; unsigned long long seq;
// unsigned long long publish_stamp_ns; }; struct Solver { double solve_time_us; double
// cost; }; struct Out { Header header; Solver solver; }; }
inline const char* kIdl =
    "module s { struct Header { unsigned long long stamp_ns; unsigned long long seq; "
    "unsigned long long publish_stamp_ns; }; struct Solver { double solve_time_us; "
    "double cost; }; struct Out { Header header; Solver solver; }; };";

inline void put_u64(std::vector<uint8_t>& b, uint64_t v) {
  for (int i = 0; i < 8; ++i) b.push_back(static_cast<uint8_t>(v >> (8 * i)));
}

inline void put_f64(std::vector<uint8_t>& b, double d) {
  uint64_t v = 0;
  std::memcpy(&v, &d, 8);
  put_u64(b, v);
}

// An s::Out sample (CDR little-endian encapsulation): stamp_ns = 1000 + seq.
inline std::vector<uint8_t> sample(uint64_t seq, uint64_t publish, double solve_us = 1.0,
                                   double cost = 2.0) {
  std::vector<uint8_t> b{0x00, 0x01, 0x00, 0x00};
  put_u64(b, 1000 + seq);  // stamp_ns
  put_u64(b, seq);
  put_u64(b, publish);
  put_f64(b, solve_us);
  put_f64(b, cost);
  return b;
}

}  // namespace kite::replay::test
