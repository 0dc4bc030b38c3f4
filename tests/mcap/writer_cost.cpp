// mcap_writer_cost [SECONDS=300] [DIR=/tmp]: CPU cost of recording the project's traffic
// with McapWriter: 9 topics at 100 Hz (8 small samples of ~150 B, one MPC command of
// ~1.6 KB), `SECONDS` of simulated flight, for each compression. Prints the CPU time per
// second of recording as a percentage of one core (includes payload generation, ~0).
#include <time.h>

#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "mcap/writer.hpp"

namespace {
double cpu_seconds() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}
}  // namespace

int main(int argc, char** argv) {
  using namespace kite::mcap;
  const int seconds = argc > 1 ? std::atoi(argv[1]) : 300;
  const std::string dir = argc > 2 ? argv[2] : "/tmp";
  const size_t sizes[9] = {120, 150, 200, 96, 1600, 88, 160, 300, 140};
  std::mt19937 rng(1);
  std::vector<std::vector<uint8_t>> payloads(9);
  for (int c = 0; c < 9; ++c) {
    payloads[c].resize(sizes[c]);
    // Doubles that change slowly: compressible like real telemetry, not like zeros.
    for (size_t k = 0; k < sizes[c]; ++k) {
      payloads[c][k] = static_cast<uint8_t>(k % 8 < 5 ? 0x3F : rng());
    }
  }
  for (Compression comp : {Compression::kNone, Compression::kLz4, Compression::kZstd}) {
    const std::string path = dir + "/mcap_writer_cost.mcap";
    McapWriter w;
    WriterOptions o;
    o.compression = comp;
    if (!w.open(path, o).ok()) return 1;
    uint16_t s =
        w.add_schema("x::T", "omgidl", std::string("module x { struct T { double a; }; };"));
    uint16_t ch[9];
    for (int c = 0; c < 9; ++c) {
      ch[c] =
          w.add_channel("topic/" + std::to_string(c), s, "cdr", {{"qos.reliability", "reliable"}});
    }
    const double t0 = cpu_seconds();
    uint64_t t = 1'765'000'000'000'000'000ULL;
    for (int step = 0; step < seconds * 100; ++step) {
      t += 10'000'000;
      for (int c = 0; c < 9; ++c) {
        payloads[c][8] = static_cast<uint8_t>(step);  // a changing field
        if (!w.write(ch[c], static_cast<uint32_t>(step), t + 50'000 * static_cast<uint64_t>(c), t,
                     payloads[c])
                 .ok()) {
          return 1;
        }
      }
    }
    if (!w.close().ok()) return 1;
    const double cpu = cpu_seconds() - t0;
    std::printf("%-5s: %d s recorded, %d messages, %.1f MiB, CPU %.3f s -> %.3f %% of one core\n",
                comp == Compression::kNone ? "none" : compression_name(comp), seconds,
                seconds * 900, static_cast<double>(w.bytes_written()) / (1024.0 * 1024.0), cpu,
                100.0 * cpu / seconds);
    std::remove(path.c_str());
  }
  return 0;
}
