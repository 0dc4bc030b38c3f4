// A recording of real project types: samples built with the generated kite_msgs classes,
// serialized by their PubSubTypes (exactly what a DDS reader hands a recorder), stored
// with the IDL text bundled from idl/. Lets the Node check and our decoder prove that
// the on-wire layout of Fast DDS matches what independent IDL-driven decoders expect.
#include <fastdds/rtps/common/SerializedPayload.h>

#include <string>

#include "kite_msgs/healthPubSubTypes.h"
#include "kite_msgs/kite_statePubSubTypes.h"
#include "mcap/idl.hpp"
#include "sample_recording.hpp"

namespace kite::mcap {

namespace {
template <typename PubSub, typename T>
std::vector<uint8_t> serialize(T& msg) {
  PubSub type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&msg)());
  if (!type.serialize(&msg, &payload)) return {};
  return std::vector<uint8_t>(payload.data, payload.data + payload.length);
}
}  // namespace

Status write_kite_msgs_recording(const std::string& path, const std::string& idl_dir,
                                 Json& expect) {
  std::string state_idl, health_idl;
  Status s = idl::bundle_idl(idl_dir + "/kite_state.idl", {idl_dir}, state_idl);
  if (s.ok()) s = idl::bundle_idl(idl_dir + "/health.idl", {idl_dir}, health_idl);
  if (!s.ok()) return s;
  McapWriter w;
  WriterOptions o;
  o.compression = Compression::kZstd;
  s = w.open(path, o);
  if (!s.ok()) return s;
  const uint16_t ss = w.add_schema("kite_msgs::KiteState", "omgidl", state_idl);
  const uint16_t sh = w.add_schema("kite_msgs::Health", "omgidl", health_idl);
  const KeyValueMap ms = {{"qos.reliability", "best_effort"},
                          {"type_name", "kite_msgs::KiteState"}};
  const KeyValueMap mh = {{"qos.reliability", "reliable"}, {"type_name", "kite_msgs::Health"}};
  const uint16_t cs = w.add_channel("kite/state", ss, "cdr", ms);
  const uint16_t ch = w.add_channel("system/health", sh, "cdr", mh);
  const uint32_t n_state = 150, n_health = 15;
  expect = Json::object();
  expect["library"] = o.library;
  expect["profile"] = o.profile;
  expect["message_count"] = n_state + n_health;
  expect["channels"]["kite/state"] = {{"schema", "kite_msgs::KiteState"},
                                      {"schema_encoding", "omgidl"},
                                      {"message_encoding", "cdr"},
                                      {"count", n_state},
                                      {"metadata", ms},
                                      {"samples", Json::array()}};
  expect["channels"]["system/health"] = {{"schema", "kite_msgs::Health"},
                                         {"schema_encoding", "omgidl"},
                                         {"message_encoding", "cdr"},
                                         {"count", n_health},
                                         {"metadata", mh},
                                         {"samples", Json::array()}};
  const char* svc[] = {"SERVICE_STARTING", "SERVICE_RUNNING", "SERVICE_DEGRADED", "SERVICE_FAULT",
                       "SERVICE_STOPPING"};
  for (uint32_t i = 0; i < n_state; ++i) {
    const uint64_t stamp = sample::kT0 + i * 10'000'000ULL;
    kite_msgs::KiteState m;
    m.header().stamp_ns(stamp);
    m.header().seq(i);
    m.header().publish_stamp_ns(stamp + 200'000);
    m.theta(0.4 + 1e-3 * i);
    m.phi(-0.3 + 2e-3 * i);
    m.r(124.0 + 0.1 * i);
    m.gamma(-3.0 + 0.04 * i);
    m.quality(0.25f * static_cast<float>(i % 5));
    m.status(static_cast<uint8_t>(i % 4));  // octet ESTIMATE_* constants
    s = w.write(cs, i, stamp + 300'000, stamp + 200'000,
                serialize<kite_msgs::KiteStatePubSubType>(m));
    if (!s.ok()) return s;
    if (i < 2 || i % 37 == 0) {
      Json d = {{"header",
                 {{"stamp_ns", std::to_string(stamp)},
                  {"seq", std::to_string(i)},
                  {"publish_stamp_ns", std::to_string(stamp + 200'000)}}},
                {"theta", 0.4 + 1e-3 * i},
                {"phi", -0.3 + 2e-3 * i},
                {"r", 124.0 + 0.1 * i},
                {"gamma", -3.0 + 0.04 * i},
                {"theta_dot", 0.0},
                {"quality", 0.25 * (i % 5)},
                {"status", i % 4}};
      expect["channels"]["kite/state"]["samples"].push_back(
          {{"index", i},
           {"sequence", i},
           {"log_time", std::to_string(stamp + 300'000)},
           {"publish_time", std::to_string(stamp + 200'000)},
           {"data", d}});
    }
    if (i % 10 == 5) {
      const uint32_t k = i / 10;
      kite_msgs::Health h;
      h.header().stamp_ns(stamp);
      h.header().seq(i);
      h.service("mpc_guidance");
      h.state(static_cast<kite_msgs::ServiceState>(k % 5));
      std::vector<kite_msgs::TopicDeadlineCount> dl(k % 3);
      for (size_t j = 0; j < dl.size(); ++j) {
        dl[j].topic(j == 0 ? "kite/state" : "guidance/limits");
        dl[j].missed_deadlines(k * 1000 + j);
      }
      h.deadlines(dl);
      h.cycles(1'000'000'000'000ULL + k);
      h.cycle_time_p99_us(900 + k);
      h.text(k % 2 == 0 ? "" : "late input, \"quoted\"");
      s = w.write(ch, k, stamp + 400'000, stamp + 350'000,
                  serialize<kite_msgs::HealthPubSubType>(h));
      if (!s.ok()) return s;
      Json dls = Json::array();
      for (size_t j = 0; j < dl.size(); ++j) {
        dls.push_back({{"topic", j == 0 ? "kite/state" : "guidance/limits"},
                       {"missed_deadlines", std::to_string(k * 1000 + j)}});
      }
      Json d = {{"header", {{"stamp_ns", std::to_string(stamp)}, {"seq", std::to_string(i)}}},
                {"service", "mpc_guidance"},
                {"state", {{"enum", svc[k % 5]}, {"value", k % 5}}},
                {"deadlines", dls},
                {"cycles", std::to_string(1'000'000'000'000ULL + k)},
                {"cycle_time_p99_us", 900 + k},
                {"text", k % 2 == 0 ? "" : "late input, \"quoted\""}};
      expect["channels"]["system/health"]["samples"].push_back(
          {{"index", k},
           {"sequence", k},
           {"log_time", std::to_string(stamp + 400'000)},
           {"publish_time", std::to_string(stamp + 350'000)},
           {"data", d}});
    }
  }
  return w.close();
}

}  // namespace kite::mcap
