// fuzz-make-seeds OUT_DIR: writes the seed inputs of the committed corpora
// (tests/fuzz/corpus/hwlink, tests/fuzz/corpus/mcap) with the project's own encoders, so
// that the fuzzers start from valid input: a clean 100 Hz frame stream, a stream with a
// sender restart, a corrupted one; small MCAP files in each compression, with and without
// a summary, with an omgidl schema the CDR decoder can walk.
#include "hwlink/frame.hpp"
#include "mcap/writer.hpp"

#include <cstdio>
#include <string>
#include <vector>

namespace {

void write_file(const std::string& path, const std::vector<std::uint8_t>& b) {
  FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) return;
  std::fwrite(b.data(), 1, b.size(), f);
  std::fclose(f);
}

// One harness record (tests/fuzz/hwlink_fuzz.cpp): ctl, rx step (x 100 us), length, bytes.
void add_frame(std::vector<std::uint8_t>* out, const kite::hwlink::Frame& fr, unsigned step,
               bool fix_crc) {
  const kite::hwlink::Bytes b = kite::hwlink::encode(fr);
  out->push_back(fix_crc ? 1 : 0);
  out->push_back(static_cast<std::uint8_t>(step & 0xFF));
  out->push_back(static_cast<std::uint8_t>(step >> 8));
  out->push_back(static_cast<std::uint8_t>(b.size()));
  out->insert(out->end(), b.begin(), b.end());
}

kite::hwlink::Frame frame(std::uint32_t seq, std::uint64_t stamp_ns) {
  kite::hwlink::Frame f;
  f.seq = seq;
  f.stamp_ns = stamp_ns;
  f.elevation_counts = kite::hwlink::angle_to_counts(0.6 + 1e-3 * seq);
  f.azimuth_counts = kite::hwlink::angle_to_counts(-0.3 + 2e-3 * seq);
  f.line_length_m = 100.0F;
  f.line_force_n = 2500.0F;
  f.reel_speed_mps = 1.5F;
  return f;
}

void hwlink_seeds(const std::string& dir) {
  std::vector<std::uint8_t> clean, restart, damaged;
  for (std::uint32_t k = 0; k < 12; ++k) add_frame(&clean, frame(k, 10'000'000ULL * k), 100, false);
  for (std::uint32_t k = 0; k < 6; ++k)
    add_frame(&restart, frame(500 + k, 10'000'000ULL * k), 100, false);
  for (std::uint32_t k = 0; k < 6; ++k) {
    add_frame(&restart, frame(k, 60'000'000ULL + 10'000'000ULL * k), 100, false);
  }
  for (std::uint32_t k = 0; k < 8; ++k) {
    kite::hwlink::Frame f = frame(k, 10'000'000ULL * k);
    if (k == 3) f.line_length_m = -5.0F;  // out of range, CRC fixed by the harness
    if (k == 5) f.seq = 2;                // reordered
    add_frame(&damaged, f, k == 6 ? 9000 : 100, k == 3);
  }
  damaged.push_back(0);
  damaged.push_back(100);
  damaged.push_back(0);
  damaged.push_back(7);  // a short datagram
  damaged.insert(damaged.end(), {0x46, 0x4B, 1, 0, 0, 0, 0});
  write_file(dir + "/hwlink/clean_stream", clean);
  write_file(dir + "/hwlink/sender_restart", restart);
  write_file(dir + "/hwlink/damaged_stream", damaged);
}

void mcap_seed(const std::string& path, kite::mcap::Compression c, bool summary, int messages) {
  kite::mcap::WriterOptions o;
  o.compression = c;
  o.chunk_size = kite::mcap::WriterOptions::kMinChunkSize;
  o.chunk_duration_ns = 20'000'000;
  if (!summary) o.chunk_duration_ns = 0;
  kite::mcap::McapWriter w;
  if (!w.open(path, o).ok()) return;
  const std::uint16_t s = w.add_schema(
      "t::A", "omgidl",
      std::string("module t { struct P { double x; double y; }; struct A { unsigned long long "
                  "stamp; sequence<P, 4> p; string<8> s; octet o; }; };"));
  const std::uint16_t ch = w.add_channel("t/a", s, "cdr");
  const std::uint16_t raw = w.add_channel("t/raw", 0, "cdr");
  // CDR (little-endian encapsulation) of A{stamp, p = {(1, 2)}, s = "ok", o = 3}.
  std::vector<std::uint8_t> a = {0, 1, 0, 0};
  auto put = [&a](const void* p, std::size_t n) {
    while ((a.size() - 4) % n != 0) a.push_back(0);
    const auto* b = static_cast<const std::uint8_t*>(p);
    a.insert(a.end(), b, b + n);
  };
  for (int i = 0; i < messages; ++i) {
    a.resize(4);
    const std::uint64_t stamp = 10'000'000ULL * static_cast<unsigned>(i);
    const std::uint32_t len = 1, slen = 3;
    const double x = 1.0, y = 2.0;
    put(&stamp, 8);
    put(&len, 4);
    put(&x, 8);
    put(&y, 8);
    put(&slen, 4);
    a.insert(a.end(), {'o', 'k', 0});
    a.push_back(3);
    (void)w.write(ch, static_cast<std::uint32_t>(i), stamp, stamp, a);
    if (i % 3 == 0) (void)w.write(raw, static_cast<std::uint32_t>(i), stamp + 1, stamp + 1, a);
  }
  if (summary) {
    (void)w.write_metadata("run", {{"k", "v"}});
  }
  (void)w.close();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: fuzz-make-seeds OUT_DIR (with hwlink/ and mcap/ in it)\n");
    return 2;
  }
  const std::string dir = argv[1];
  hwlink_seeds(dir);
  using kite::mcap::Compression;
  mcap_seed(dir + "/mcap/none_summary.mcap", Compression::kNone, true, 6);
  mcap_seed(dir + "/mcap/zstd_summary.mcap", Compression::kZstd, true, 6);
  mcap_seed(dir + "/mcap/lz4_summary.mcap", Compression::kLz4, true, 6);
  mcap_seed(dir + "/mcap/none_one_chunk.mcap", Compression::kNone, false, 3);
  mcap_seed(dir + "/mcap/empty.mcap", Compression::kNone, true, 0);
  return 0;
}
