// A small recording written with a hand-written IDL schema and hand-serialized XCDR1
// payloads (no generated types, no DDS), plus the expectations an independent reader
// must find in it. Used by the Node ecosystem check and as fuzzer seeds.
#pragma once

#include <cstdint>
#include <string>

#include "../../common/mcap/test/test_util.hpp"
#include "mcap/cdr.hpp"
#include "mcap/writer.hpp"

namespace kite::mcap::sample {

inline const char* kSampleIdl = R"idl(// Hand-written test types (not the project's idl/).
module sample {
  struct Header {
    unsigned long long stamp_ns;  // [ns]
    unsigned long long seq;       // [-]
  };
  enum Status { STATUS_INIT, STATUS_OK, STATUS_DEGRADED };
  struct State {
    Header header;
    double theta;      // [rad]
    double phi;        // [rad]
    float quality;     // [-]
    Status status;
    boolean valid;
    octet flags;
    short temperature; // [degC]
    double p_GK_G[3];  // [m]
  };
  struct Point {
    double theta;  // [rad]
    double phi;    // [rad]
  };
  struct Path {
    Header header;
    string<64> name;
    sequence<Point, 128> points;
    sequence<double> weights;
    long long offset;
  };
};
)idl";

constexpr uint64_t kT0 = 1'765'000'000'000'000'000ULL;  // [ns]

inline Json state_value(uint32_t i) {
  Json d;
  d["header"] = {{"stamp_ns", std::to_string(kT0 + i * 10'000'000ULL)}, {"seq", std::to_string(i)}};
  d["theta"] = 0.5 + 0.001 * i;
  d["phi"] = -0.25 * (i % 7);
  d["quality"] = 0.25 * (i % 5);  // exact in float32
  d["status"] = {
      {"enum", i % 3 == 0 ? "STATUS_INIT" : (i % 3 == 1 ? "STATUS_OK" : "STATUS_DEGRADED")},
      {"value", i % 3}};
  d["valid"] = i % 2 == 0;
  d["flags"] = i % 256;
  d["temperature"] = static_cast<int>(i % 40) - 20;
  d["p_GK_G"] = {1.0 * i, 2.0, -3.5};
  return d;
}

inline std::vector<uint8_t> state_cdr(uint32_t i, bool little) {
  test::CdrBuilder b(little);
  b.u64(kT0 + i * 10'000'000ULL).u64(i);
  b.f64(0.5 + 0.001 * i).f64(-0.25 * (i % 7));
  b.f32(0.25f * static_cast<float>(i % 5));
  b.u32(i % 3);
  b.u8(i % 2 == 0 ? 1 : 0).u8(static_cast<uint8_t>(i % 256));
  b.i16(static_cast<int16_t>(static_cast<int>(i % 40) - 20));
  b.f64(1.0 * i).f64(2.0).f64(-3.5);
  return b.bytes();
}

inline Json path_value(uint32_t i) {
  Json d;
  d["header"] = {{"stamp_ns", std::to_string(kT0 + i * 100'000'000ULL)},
                 {"seq", std::to_string(i * 10)}};
  d["name"] = "figure-eight-" + std::to_string(i);
  Json pts = Json::array();
  for (uint32_t k = 0; k < i % 6; ++k) pts.push_back({{"theta", 0.1 * k}, {"phi", -0.1 * k}});
  d["points"] = pts;
  Json w = Json::array();
  for (uint32_t k = 0; k < i % 4; ++k) w.push_back(0.5 * k);
  d["weights"] = w;
  d["offset"] = std::to_string(-static_cast<int64_t>(i) * 1'000'000'000'000LL);
  return d;
}

inline std::vector<uint8_t> path_cdr(uint32_t i, bool little) {
  test::CdrBuilder b(little);
  b.u64(kT0 + i * 100'000'000ULL).u64(i * 10);
  b.str("figure-eight-" + std::to_string(i));
  b.u32(i % 6);
  for (uint32_t k = 0; k < i % 6; ++k) b.f64(0.1 * k).f64(-0.1 * k);
  b.u32(i % 4);
  for (uint32_t k = 0; k < i % 4; ++k) b.f64(0.5 * k);
  b.i64(-static_cast<int64_t>(i) * 1'000'000'000'000LL);
  return b.bytes();
}

// Writes the sample recording; fills `expect` (see tests/node/check_mcap.mjs).
// `big_endian_every` > 0 serializes every n-th message big-endian (CDR_BE).
inline Status write_sample_recording(const std::string& path, Compression c, Json& expect,
                                     uint32_t states = 200, uint32_t paths = 20,
                                     uint32_t big_endian_every = 5) {
  McapWriter w;
  WriterOptions o;
  o.compression = c;
  o.chunk_size = 4096;
  Status s = w.open(path, o);
  if (!s.ok()) return s;
  const uint16_t s_state = w.add_schema("sample::State", "omgidl", std::string(kSampleIdl));
  const uint16_t s_path = w.add_schema("sample::Path", "omgidl", std::string(kSampleIdl));
  const KeyValueMap state_meta = {{"qos.reliability", "best_effort"},
                                  {"qos.durability", "volatile"},
                                  {"qos.deadline_ns", "10000000"},
                                  {"type_name", "sample::State"}};
  const KeyValueMap path_meta = {{"qos.reliability", "reliable"},
                                 {"qos.durability", "transient_local"},
                                 {"qos.deadline_ns", "0"},
                                 {"type_name", "sample::Path"}};
  const uint16_t c_state = w.add_channel("sample/state", s_state, "cdr", state_meta);
  const uint16_t c_path = w.add_channel("sample/path", s_path, "cdr", path_meta);
  expect = Json::object();
  expect["library"] = o.library;
  expect["profile"] = o.profile;
  expect["message_count"] = states + paths;
  auto chan = [&](const std::string& topic, const std::string& schema, const KeyValueMap& meta,
                  uint32_t n) {
    Json& j = expect["channels"][topic];
    j["schema"] = schema;
    j["schema_encoding"] = "omgidl";
    j["message_encoding"] = "cdr";
    j["count"] = n;
    j["metadata"] = meta;
    j["samples"] = Json::array();
  };
  chan("sample/state", "sample::State", state_meta, states);
  chan("sample/path", "sample::Path", path_meta, paths);
  auto sample_wanted = [](uint32_t i, uint32_t n) { return i < 3 || i % 17 == 0 || i + 1 == n; };
  for (uint32_t i = 0; i < states; ++i) {
    const bool little = big_endian_every == 0 || i % big_endian_every != 0;
    const uint64_t pub = kT0 + i * 10'000'000ULL;
    const uint64_t log = pub + 150'000;
    s = w.write(c_state, i, log, pub, state_cdr(i, little));
    if (!s.ok()) return s;
    if (sample_wanted(i, states)) {
      expect["channels"]["sample/state"]["samples"].push_back(
          {{"index", i},
           {"sequence", i},
           {"log_time", std::to_string(log)},
           {"publish_time", std::to_string(pub)},
           {"data", state_value(i)}});
    }
    if (i % 10 == 0 && i / 10 < paths) {
      const uint32_t k = i / 10;
      const uint64_t ppub = kT0 + k * 100'000'000ULL;
      s = w.write(c_path, k, ppub + 90'000, ppub,
                  path_cdr(k, big_endian_every == 0 || k % big_endian_every != 1));
      if (!s.ok()) return s;
      if (sample_wanted(k, paths)) {
        expect["channels"]["sample/path"]["samples"].push_back(
            {{"index", k},
             {"sequence", k},
             {"log_time", std::to_string(ppub + 90'000)},
             {"publish_time", std::to_string(ppub)},
             {"data", path_value(k)}});
      }
    }
  }
  return w.close();
}

}  // namespace kite::mcap::sample
