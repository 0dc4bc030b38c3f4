// Little-endian serialisation helpers for MCAP records (internal to kite_mcap, but
// header-only so the tests and the fuzzer can build records by hand).
//
// Cursor never reads past its end: every getter returns false instead, so a record with
// a bogus length or a truncated field is reported, never read out of bounds.
#pragma once

#include <cstdint>
#include <cstring>
#include <map>
#include <string>
#include <vector>

namespace kite::mcap::bytes {

inline void put_u8(std::vector<uint8_t>& b, uint8_t v) { b.push_back(v); }
inline void put_u16(std::vector<uint8_t>& b, uint16_t v) {
  b.push_back(static_cast<uint8_t>(v));
  b.push_back(static_cast<uint8_t>(v >> 8));
}
inline void put_u32(std::vector<uint8_t>& b, uint32_t v) {
  for (int i = 0; i < 4; ++i) b.push_back(static_cast<uint8_t>(v >> (8 * i)));
}
inline void put_u64(std::vector<uint8_t>& b, uint64_t v) {
  for (int i = 0; i < 8; ++i) b.push_back(static_cast<uint8_t>(v >> (8 * i)));
}
inline void put_raw(std::vector<uint8_t>& b, const void* p, size_t n) {
  const auto* c = static_cast<const uint8_t*>(p);
  b.insert(b.end(), c, c + n);
}
inline void put_string(std::vector<uint8_t>& b, const std::string& s) {
  put_u32(b, static_cast<uint32_t>(s.size()));
  put_raw(b, s.data(), s.size());
}
inline void put_string_map(std::vector<uint8_t>& b, const std::map<std::string, std::string>& m) {
  uint32_t len = 0;
  for (const auto& kv : m) len += static_cast<uint32_t>(8 + kv.first.size() + kv.second.size());
  put_u32(b, len);
  for (const auto& kv : m) {
    put_string(b, kv.first);
    put_string(b, kv.second);
  }
}
inline void put_u16_u64_map(std::vector<uint8_t>& b, const std::map<uint16_t, uint64_t>& m) {
  put_u32(b, static_cast<uint32_t>(m.size() * 10));
  for (const auto& kv : m) {
    put_u16(b, kv.first);
    put_u64(b, kv.second);
  }
}
// Starts a record: writes opcode and a placeholder length; returns the position of the
// length field for end_record().
inline size_t begin_record(std::vector<uint8_t>& b, uint8_t opcode) {
  b.push_back(opcode);
  size_t at = b.size();
  put_u64(b, 0);
  return at;
}
inline void end_record(std::vector<uint8_t>& b, size_t length_at) {
  uint64_t len = b.size() - length_at - 8;
  for (int i = 0; i < 8; ++i) {
    b[length_at + static_cast<size_t>(i)] = static_cast<uint8_t>(len >> (8 * i));
  }
}

inline uint16_t get_u16_at(const uint8_t* p) { return static_cast<uint16_t>(p[0] | (p[1] << 8)); }
inline uint32_t get_u32_at(const uint8_t* p) {
  uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}
inline uint64_t get_u64_at(const uint8_t* p) {
  uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}

// Bounded reader over [data, data + size).
class Cursor {
 public:
  Cursor(const uint8_t* data, uint64_t size) : p_(data), size_(size) {}
  uint64_t pos() const { return pos_; }
  uint64_t remaining() const { return size_ - pos_; }
  const uint8_t* here() const { return p_ + pos_; }

  bool u8(uint8_t& v) {
    if (remaining() < 1) return false;
    v = p_[pos_++];
    return true;
  }
  bool u16(uint16_t& v) {
    if (remaining() < 2) return false;
    v = get_u16_at(p_ + pos_);
    pos_ += 2;
    return true;
  }
  bool u32(uint32_t& v) {
    if (remaining() < 4) return false;
    v = get_u32_at(p_ + pos_);
    pos_ += 4;
    return true;
  }
  bool u64(uint64_t& v) {
    if (remaining() < 8) return false;
    v = get_u64_at(p_ + pos_);
    pos_ += 8;
    return true;
  }
  bool skip(uint64_t n) {
    if (remaining() < n) return false;
    pos_ += n;
    return true;
  }
  bool string(std::string& s) {
    uint32_t n = 0;
    if (!u32(n) || remaining() < n) return false;
    s.assign(reinterpret_cast<const char*>(p_ + pos_), n);
    pos_ += n;
    return true;
  }
  bool bytes32(std::vector<uint8_t>& out) {
    uint32_t n = 0;
    if (!u32(n) || remaining() < n) return false;
    out.assign(p_ + pos_, p_ + pos_ + n);
    pos_ += n;
    return true;
  }
  bool string_map(std::map<std::string, std::string>& m) {
    uint32_t n = 0;
    if (!u32(n) || remaining() < n) return false;
    Cursor sub(p_ + pos_, n);
    while (sub.remaining() > 0) {
      std::string k, v;
      if (!sub.string(k) || !sub.string(v)) return false;
      m[k] = v;
    }
    pos_ += n;
    return true;
  }
  bool u16_u64_map(std::map<uint16_t, uint64_t>& m) {
    uint32_t n = 0;
    if (!u32(n) || remaining() < n || n % 10 != 0) return false;
    Cursor sub(p_ + pos_, n);
    while (sub.remaining() > 0) {
      uint16_t k = 0;
      uint64_t v = 0;
      if (!sub.u16(k) || !sub.u64(v)) return false;
      m[k] = v;
    }
    pos_ += n;
    return true;
  }

 private:
  const uint8_t* p_;
  uint64_t size_;
  uint64_t pos_ = 0;
};

}  // namespace kite::mcap::bytes
