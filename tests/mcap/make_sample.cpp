// mcap_make_sample OUT.mcap EXPECT.json [none|lz4|zstd]: writes the hand-made sample
// recording (tests/mcap/sample_recording.hpp) and its expectations file.
#include <cstdio>
#include <fstream>

#include "sample_recording.hpp"

int main(int argc, char** argv) {
  using namespace kite::mcap;
  if (argc < 3) {
    std::fprintf(stderr, "usage: mcap_make_sample OUT.mcap EXPECT.json [none|lz4|zstd]\n");
    return 2;
  }
  Compression c = Compression::kZstd;
  if (argc > 3 && !parse_compression(argv[3], c)) {
    std::fprintf(stderr, "mcap_make_sample: unknown compression '%s'\n", argv[3]);
    return 2;
  }
  Json expect;
  Status s = sample::write_sample_recording(argv[1], c, expect);
  if (!s.ok()) {
    std::fprintf(stderr, "mcap_make_sample: %s\n", s.message.c_str());
    return 1;
  }
  std::ofstream(argv[2]) << expect.dump(2) << "\n";
  return 0;
}
