#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>

#include "viewer/asset_path.hpp"
#include "viewer/client_queue.hpp"
#include "viewer/foxglove.hpp"
#include "viewer/viewer_settings.hpp"

namespace kite::viewer {
namespace {

using Json = nlohmann::json;

TEST(ViewerSettings, DefaultsAreValidAndLoopback) {
  ViewerSettings s;
  EXPECT_EQ(s.validate(), "");
  EXPECT_EQ(s.address, "127.0.0.1");
  EXPECT_EQ(s.port, 8765);
}

TEST(ViewerSettings, RefusesBadValuesNamingTheKey) {
  ViewerSettings s;
  s.address = "0.0.0.0";
  EXPECT_NE(s.validate().find("viewer.address"), std::string::npos);
  s = {};
  s.address = "localhost";
  EXPECT_NE(s.validate().find("viewer.address"), std::string::npos);
  s = {};
  s.address = "239.1.1.1";
  EXPECT_NE(s.validate().find("viewer.address"), std::string::npos);
  s = {};
  s.port = 80;
  EXPECT_NE(s.validate().find("viewer.port"), std::string::npos);
  s = {};
  s.queue_messages = 1;
  EXPECT_NE(s.validate().find("viewer.queue_messages"), std::string::npos);
  s = {};
  s.stall_timeout_s = 0.0;
  EXPECT_NE(s.validate().find("viewer.stall_timeout_s"), std::string::npos);
  s = {};
  s.json_rate_hz = std::nan("");
  EXPECT_NE(s.validate().find("viewer.json_rate_hz"), std::string::npos);
}

TEST(ViewerSettings, LocalAddress) {
  EXPECT_TRUE(is_local_address("127.0.0.1"));
  EXPECT_FALSE(is_local_address("192.0.2.77"));  // TEST-NET-1, never configured here
  EXPECT_FALSE(is_local_address("nonsense"));
}

TEST(Foxglove, ServerInfoAndAdvertiseFollowTheSpec) {
  const Json info = Json::parse(server_info_json("kite-viewer", "42"));
  EXPECT_EQ(info["op"], "serverInfo");
  EXPECT_EQ(info["name"], "kite-viewer");
  EXPECT_TRUE(info["capabilities"].is_array());
  EXPECT_EQ(info["sessionId"], "42");
  Channel c{3, "kite/state", "cdr", "kite_msgs::KiteState", "module kite_msgs {};", "omgidl"};
  const Json adv = Json::parse(advertise_json({c}));
  EXPECT_EQ(adv["op"], "advertise");
  ASSERT_EQ(adv["channels"].size(), 1u);
  const Json& ch = adv["channels"][0];
  EXPECT_EQ(ch["id"], 3);
  EXPECT_EQ(ch["topic"], "kite/state");
  EXPECT_EQ(ch["encoding"], "cdr");
  EXPECT_EQ(ch["schemaName"], "kite_msgs::KiteState");
  EXPECT_EQ(ch["schema"], "module kite_msgs {};");
  EXPECT_EQ(ch["schemaEncoding"], "omgidl");
  const Json st = Json::parse(status_json(StatusLevel::kError, "bad"));
  EXPECT_EQ(st["level"], 2);
  EXPECT_EQ(st["message"], "bad");
}

TEST(Foxglove, ParsesSubscribeAndUnsubscribe) {
  ClientRequest r;
  ASSERT_EQ(
      parse_client_text(
          R"({"op":"subscribe","subscriptions":[{"id":0,"channelId":3},{"id":7,"channelId":1}]})",
          &r),
      "");
  EXPECT_EQ(r.op, ClientRequest::Op::kSubscribe);
  ASSERT_EQ(r.subscriptions.size(), 2u);
  EXPECT_EQ(r.subscriptions[1].id, 7u);
  EXPECT_EQ(r.subscriptions[1].channel_id, 1u);
  ASSERT_EQ(parse_client_text(R"({"op":"unsubscribe","subscriptionIds":[0,7]})", &r), "");
  EXPECT_EQ(r.op, ClientRequest::Op::kUnsubscribe);
  ASSERT_EQ(r.unsubscribe_ids.size(), 2u);
  EXPECT_EQ(r.unsubscribe_ids[1], 7u);
}

TEST(Foxglove, RefusesMalformedClientMessages) {
  ClientRequest r;
  EXPECT_NE(parse_client_text("{not json", &r), "");
  EXPECT_NE(parse_client_text("[1,2]", &r), "");
  EXPECT_NE(parse_client_text(R"({"op":5})", &r), "");
  EXPECT_NE(parse_client_text(R"({"op":"subscribe"})", &r), "");
  EXPECT_NE(
      parse_client_text(R"({"op":"subscribe","subscriptions":[{"id":-1,"channelId":1}]})", &r), "");
  EXPECT_NE(parse_client_text(
                R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":4294967296}]})", &r),
            "");
  EXPECT_NE(
      parse_client_text(R"({"op":"subscribe","subscriptions":[{"id":1.5,"channelId":1}]})", &r),
      "");
  EXPECT_NE(parse_client_text(R"({"op":"unsubscribe","subscriptionIds":["a"]})", &r), "");
  EXPECT_NE(parse_client_text(R"({"op":"setParameters","parameters":[]})", &r).find("unsupported"),
            std::string::npos);
  EXPECT_NE(parse_client_text(std::string(100000, '['), &r), "");
}

TEST(Foxglove, MessageDataPrefixIsLittleEndian) {
  uint8_t p[kMessageDataPrefixSize];
  write_message_data_prefix(0x04030201u, 0x0807060504030201ull, p);
  EXPECT_EQ(p[0], 0x01);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(p[1 + i], i + 1);
  for (int i = 0; i < 8; ++i) EXPECT_EQ(p[5 + i], i + 1);
}

Outgoing sample(size_t n, bool droppable, char tag = 'x') {
  Outgoing m;
  m.payload = std::make_shared<const std::string>(n, tag);
  m.binary = true;
  m.droppable = droppable;
  return m;
}

TEST(ClientQueue, DecimatesOldestPeriodicSampleWhenFull) {
  ClientQueue q(3, 1 << 20);
  EXPECT_EQ(q.push(sample(10, true, 'a')), ClientQueue::Push::kQueued);
  EXPECT_EQ(q.push(sample(10, false, 'c')), ClientQueue::Push::kQueued);
  EXPECT_EQ(q.push(sample(10, true, 'b')), ClientQueue::Push::kQueued);
  EXPECT_EQ(q.push(sample(10, true, 'd')), ClientQueue::Push::kEvictedOld);
  EXPECT_EQ(q.size(), 3u);
  EXPECT_EQ(q.dropped(), 1u);
  // 'a' (oldest droppable) went, the config sample 'c' stayed, order kept.
  EXPECT_EQ((*q.pop().payload)[0], 'c');
  EXPECT_EQ((*q.pop().payload)[0], 'b');
  EXPECT_EQ((*q.pop().payload)[0], 'd');
  EXPECT_TRUE(q.empty());
  EXPECT_EQ(q.bytes(), 0u);
}

TEST(ClientQueue, ByteBoundAndOverflowOfUndroppable) {
  ClientQueue q(100, 100);
  EXPECT_EQ(q.push(sample(60, true)), ClientQueue::Push::kQueued);
  EXPECT_EQ(q.push(sample(60, true)), ClientQueue::Push::kEvictedOld);
  EXPECT_LE(q.bytes(), 100u);
  // A droppable sample larger than the bound is dropped, never queued.
  EXPECT_EQ(q.push(sample(200, true)), ClientQueue::Push::kDroppedNew);
  // Undroppable: kept up to twice the bound, then the client is to be dropped.
  ClientQueue u(2, 1 << 20);
  EXPECT_EQ(u.push(sample(1, false)), ClientQueue::Push::kQueued);
  EXPECT_EQ(u.push(sample(1, false)), ClientQueue::Push::kQueued);
  EXPECT_EQ(u.push(sample(1, false)), ClientQueue::Push::kQueued);
  EXPECT_EQ(u.push(sample(1, false)), ClientQueue::Push::kQueued);
  EXPECT_EQ(u.push(sample(1, false)), ClientQueue::Push::kOverflow);
}

TEST(ClientQueue, StallOnlyWithAWriteInFlight) {
  ClientQueue q(8, 1 << 20);
  EXPECT_FALSE(q.stalled(10'000'000'000ull, 1'000'000'000ull));
  q.write_started(1'000'000'000ull);
  EXPECT_FALSE(q.stalled(1'500'000'000ull, 1'000'000'000ull));
  EXPECT_TRUE(q.stalled(2'000'000'001ull, 1'000'000'000ull));
  // A clock reading taken before the write started is not a stall (no unsigned wrap).
  EXPECT_FALSE(q.stalled(999'999'999ull, 1'000'000'000ull));
  q.write_done();
  EXPECT_FALSE(q.stalled(9'000'000'000ull, 1'000'000'000ull));
}

TEST(AssetPath, MapsPageFilesAndRefusesEscapes) {
  std::string rel;
  ASSERT_EQ(resolve_asset("/", &rel), "");
  EXPECT_EQ(rel, "index.html");
  ASSERT_EQ(resolve_asset("/app.js?v=2", &rel), "");
  EXPECT_EQ(rel, "app.js");
  ASSERT_EQ(resolve_asset("/lib/cdr.js", &rel), "");
  EXPECT_EQ(rel, "lib/cdr.js");
  for (const char* bad : {"", "app.js", "/../etc/passwd", "/a/../../x", "/..", "/.hidden", "/a//b",
                          "/%2e%2e/x", "/a\\b", "/a b", "/x/"}) {
    EXPECT_NE(resolve_asset(bad, &rel), "") << bad;
  }
  EXPECT_NE(resolve_asset("/" + std::string(300, 'a'), &rel), "");
  EXPECT_STREQ(content_type("index.html"), "text/html; charset=utf-8");
  EXPECT_STREQ(content_type("app.js"), "text/javascript; charset=utf-8");
  EXPECT_STREQ(content_type("x.bin"), "application/octet-stream");
}

}  // namespace
}  // namespace kite::viewer
