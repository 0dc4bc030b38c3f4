// Helpers shared by the kite_mcap tests: temp paths, file bytes, a hand-built CDR writer.
#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

namespace kite::mcap::test {

inline std::string temp_path(const std::string& name) {
  const char* d = std::getenv("TMPDIR");
  return std::string(d != nullptr ? d : "/tmp") + "/kite_mcap_" + std::to_string(::getpid()) + "_" +
         name;
}

inline std::vector<uint8_t> read_file(const std::string& p) {
  std::vector<uint8_t> out;
  std::FILE* f = std::fopen(p.c_str(), "rb");
  if (f == nullptr) return out;
  uint8_t buf[65536];
  for (size_t n; (n = std::fread(buf, 1, sizeof(buf), f)) > 0;) out.insert(out.end(), buf, buf + n);
  std::fclose(f);
  return out;
}

inline void write_file(const std::string& p, const std::vector<uint8_t>& b) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}

// Hand-written XCDR1 serializer (independent of the decoder under test): alignment to
// the value size relative to the first byte after the 4-byte encapsulation header.
class CdrBuilder {
 public:
  explicit CdrBuilder(bool little = true) : little_(little) {
    b_ = {0x00, static_cast<uint8_t>(little ? 0x01 : 0x00), 0x00, 0x00};
  }
  CdrBuilder& u8(uint8_t v) { return put(v, 1); }
  CdrBuilder& i16(int16_t v) { return put(static_cast<uint16_t>(v), 2); }
  CdrBuilder& u16(uint16_t v) { return put(v, 2); }
  CdrBuilder& i32(int32_t v) { return put(static_cast<uint32_t>(v), 4); }
  CdrBuilder& u32(uint32_t v) { return put(v, 4); }
  CdrBuilder& i64(int64_t v) { return put(static_cast<uint64_t>(v), 8); }
  CdrBuilder& u64(uint64_t v) { return put(v, 8); }
  CdrBuilder& f32(float v) {
    uint32_t x;
    std::memcpy(&x, &v, 4);
    return put(x, 4);
  }
  CdrBuilder& f64(double v) {
    uint64_t x;
    std::memcpy(&x, &v, 8);
    return put(x, 8);
  }
  CdrBuilder& str(const std::string& s) {
    u32(static_cast<uint32_t>(s.size() + 1));
    b_.insert(b_.end(), s.begin(), s.end());
    b_.push_back(0);
    return *this;
  }
  const std::vector<uint8_t>& bytes() const { return b_; }

 private:
  CdrBuilder& put(uint64_t v, size_t n) {
    while ((b_.size() - 4) % n != 0) b_.push_back(0);
    for (size_t i = 0; i < n; ++i) {
      b_.push_back(static_cast<uint8_t>(v >> (8 * (little_ ? i : n - 1 - i))));
    }
    return *this;
  }
  bool little_;
  std::vector<uint8_t> b_;
};

}  // namespace kite::mcap::test
