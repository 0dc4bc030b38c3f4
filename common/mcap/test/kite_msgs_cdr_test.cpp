// The generic decoder on real project samples: kite_msgs classes serialized by their
// generated PubSubTypes (Fast DDS), decoded with the IDL text bundled from idl/.
#include <fastdds/rtps/common/SerializedPayload.h>
#include <gtest/gtest.h>

#include "kite_msgs/healthPubSubTypes.h"
#include "kite_msgs/kite_statePubSubTypes.h"
#include "kite_msgs/measurementPubSubTypes.h"
#include "mcap/cdr.hpp"
#include "mcap/idl.hpp"

namespace kite::mcap {
namespace {

template <typename PubSub, typename T>
std::vector<uint8_t> serialize(T& msg) {
  PubSub type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&msg)());
  EXPECT_TRUE(type.serialize(&msg, &payload));
  return std::vector<uint8_t>(payload.data, payload.data + payload.length);
}

Json decode(const std::string& idl_file, const std::string& type,
            const std::vector<uint8_t>& bytes) {
  const std::string dir = std::string(KITE_SOURCE_DIR) + "/idl";
  std::string text;
  Status s = idl::bundle_idl(dir + "/" + idl_file, {dir}, text);
  EXPECT_TRUE(s.ok()) << s.message;
  Schema sc;
  sc.name = type;
  sc.encoding = "omgidl";
  sc.data.assign(text.begin(), text.end());
  ChannelDecoder d;
  s = d.init(sc, "cdr");
  EXPECT_TRUE(s.ok()) << s.message;
  Json j;
  s = d.decode(bytes.data(), bytes.size(), j);
  EXPECT_TRUE(s.ok()) << s.message;
  return j;
}

TEST(KiteMsgsCdr, MeasurementDecodesFieldForField) {
  kite_msgs::Measurement m;
  m.header().stamp_ns(1'765'000'000'123'456'789ULL);
  m.header().seq(77);
  m.frame_seq(4'000'000'000u);
  m.theta(0.61);
  m.phi(-0.2);
  m.r(150.5);
  m.line_force(3210.0);
  m.theta_valid(true);
  m.r_valid(true);
  Json j = decode("measurement.idl", "kite_msgs::Measurement",
                  serialize<kite_msgs::MeasurementPubSubType>(m));
  EXPECT_EQ(j["header"]["stamp_ns"].get<uint64_t>(), 1'765'000'000'123'456'789ULL);
  EXPECT_EQ(j["header"]["seq"], 77);
  EXPECT_EQ(j["frame_seq"].get<uint64_t>(), 4'000'000'000u);
  EXPECT_EQ(j["theta"], 0.61);
  EXPECT_EQ(j["phi"], -0.2);
  EXPECT_EQ(j["r"], 150.5);
  EXPECT_EQ(j["line_force"], 3210.0);
  EXPECT_EQ(j["theta_valid"], true);
  EXPECT_EQ(j["phi_valid"], false);
  EXPECT_EQ(j["r_valid"], true);
}

TEST(KiteMsgsCdr, KiteStateDecodesFieldForField) {
  kite_msgs::KiteState m;
  m.header().seq(5);
  m.theta(0.5);
  m.gamma(-3.1);
  m.v_theta_phi(25.25);
  m.quality(0.75f);
  m.status(2);
  Json j = decode("kite_state.idl", "kite_msgs::KiteState",
                  serialize<kite_msgs::KiteStatePubSubType>(m));
  EXPECT_EQ(j["header"]["seq"], 5);
  EXPECT_EQ(j["theta"], 0.5);
  EXPECT_EQ(j["gamma"], -3.1);
  EXPECT_EQ(j["v_theta_phi"], 25.25);
  EXPECT_EQ(j["quality"], 0.75);
  EXPECT_EQ(j["status"], 2);
}

TEST(KiteMsgsCdr, HealthWithStringsSequencesAndEnumDecodes) {
  kite_msgs::Health h;
  h.service("estimator");
  h.state(kite_msgs::SERVICE_DEGRADED);
  std::vector<kite_msgs::TopicDeadlineCount> dl(2);
  dl[0].topic("kite/measurement");
  dl[0].missed_deadlines(3);
  dl[1].topic("model/parameters");
  dl[1].missed_deadlines(1ULL << 40);
  h.deadlines(dl);
  h.cycle_time_max_us(1234);
  h.text("no input for 30 ms");
  Json j = decode("health.idl", "kite_msgs::Health", serialize<kite_msgs::HealthPubSubType>(h));
  EXPECT_EQ(j["service"], "estimator");
  EXPECT_EQ(j["state"], "SERVICE_DEGRADED");
  ASSERT_EQ(j["deadlines"].size(), 2u);
  EXPECT_EQ(j["deadlines"][1]["topic"], "model/parameters");
  EXPECT_EQ(j["deadlines"][1]["missed_deadlines"].get<uint64_t>(), 1ULL << 40);
  EXPECT_EQ(j["cycle_time_max_us"], 1234);
  EXPECT_EQ(j["text"], "no input for 30 ms");
}

}  // namespace
}  // namespace kite::mcap
