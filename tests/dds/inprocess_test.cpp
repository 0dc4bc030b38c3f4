// One process, several participants, inside a fresh network namespace
// (run_in_netns.sh): the listener-mode reader with its LatestBox, the DataWaiter
// (data, timeout, wake), transient-local config topics for late joiners, the type/topic
// guard, and the UDP sockets of live participants.
#include "dds/data_waiter.hpp"
#include "dds/messages.hpp"
#include "dds/socket_check.hpp"
#include "net_args.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

namespace kite::dds {
namespace {

// Secured when KITE_DDS_KEYSTORE names a keystore (tests/dds/net_args.hpp; CTest
// dds_inprocess_secured through tests/security/with_keystore.sh).
DdsSettings settings(uint32_t domain) {
  DdsSettings s;
  s.domain_id = domain;
  kite::testprog::apply_keystore(s);
  return s;
}

template <class Pred>
bool eventually(Pred p, int timeout_ms = 5000) {
  for (int i = 0; i < timeout_ms; ++i) {
    if (p()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return p();
}

TEST(InProcess, LatestBoxReaderGetsTheNewestSample) {
  auto pw = Participant::create(settings(21), "w");
  auto pr = Participant::create(settings(21), "r");
  ASSERT_TRUE(pw) << pw.error();
  ASSERT_TRUE(pr) << pr.error();
  auto w = KiteStateWriter::create(**pw, kKiteState);
  auto r = KiteStateReader::create(**pr, kKiteState);
  ASSERT_TRUE(w && r);
  ASSERT_TRUE(
      eventually([&] { return (*w)->matched_readers() > 0 && (*r)->matched_writers() > 0; }));
  EXPECT_EQ((*r)->latest(), nullptr);
  kite_msgs::KiteState s;
  s.status(kite_msgs::ESTIMATE_OK);
  s.header().seq(41);
  s.theta(0.3);
  ASSERT_TRUE((*w)->write(s));
  ASSERT_TRUE(eventually([&] { return (*r)->received() >= 1; }));
  bool fresh = false;
  const kite_msgs::KiteState* got = (*r)->latest(&fresh);
  ASSERT_NE(got, nullptr);
  EXPECT_TRUE(fresh);
  EXPECT_EQ(got->header().seq(), 41u);
  EXPECT_DOUBLE_EQ(got->theta(), 0.3);
  EXPECT_GT(got->header().publish_stamp_ns(), 0u);  // write() stamped it
  (*r)->latest(&fresh);
  EXPECT_FALSE(fresh);  // nothing new since
  EXPECT_EQ((*w)->written(), 1u);
  // Every UDP socket of this process, with two live participants, is on 127.0.0.1.
  EXPECT_EQ(check_udp_sockets({"127.0.0.1"}), "");
  auto socks = udp_sockets_of_this_process();
  ASSERT_TRUE(socks);
  EXPECT_GE(socks->size(), 4u);
  for (const auto& u : *socks) EXPECT_EQ(u.local_address, "127.0.0.1") << u.local_port;
}

TEST(InProcess, DataWaiterReportsDataTimeoutAndWake) {
  auto pw = Participant::create(settings(22), "w");
  auto pr = Participant::create(settings(22), "r");
  ASSERT_TRUE(pw && pr);
  auto w = SteeringCommandWriter::create(**pw, kSteeringCommand);
  auto r = SteeringCommandReader::create(**pr, kSteeringCommand, ReaderMode::kWait);
  auto boxed = SteeringCommandReader::create(**pr, kSteeringCommand);  // same topic, listener mode
  ASSERT_TRUE(w && r && boxed);
  DataWaiter waiter;
  EXPECT_NE(waiter.add(**boxed), "");  // listener-mode readers are refused
  ASSERT_EQ(waiter.add(**r), "");
  // Best effort: both sides must have matched before the sample is sent.
  ASSERT_TRUE(eventually([&] {
    return (*w)->matched_readers() >= 2 && (*r)->matched_writers() > 0 &&
           (*boxed)->matched_writers() > 0;
  }));
  EXPECT_EQ(waiter.wait(std::chrono::milliseconds(20)), WaitResult::kTimeout);
  kite_msgs::SteeringCommand c;
  c.delta(0.05);
  c.mode(kite_msgs::STEERING_FALLBACK);
  ASSERT_TRUE((*w)->write(c));
  EXPECT_EQ(waiter.wait(std::chrono::seconds(5)), WaitResult::kData);
  kite_msgs::SteeringCommand got;
  EXPECT_EQ((*r)->take_latest(got), 1);
  EXPECT_EQ(got.mode(), kite_msgs::STEERING_FALLBACK);
  EXPECT_EQ((*r)->take_latest(got), 0);
  std::thread t([&] { waiter.wake(); });
  t.join();
  EXPECT_EQ(waiter.wait(std::chrono::seconds(5)), WaitResult::kWoken);
  EXPECT_EQ(waiter.wait(std::chrono::milliseconds(5)), WaitResult::kTimeout);  // consumed
}

TEST(InProcess, ConfigTopicsReachLateJoiners) {
  auto pw = Participant::create(settings(23), "planner");
  ASSERT_TRUE(pw);
  auto w = ReferencePathWriter::create(**pw, kReferencePath);
  ASSERT_TRUE(w);
  kite_msgs::ReferencePath path;
  path.version(7);
  path.points().resize(kMaxPathPoints);  // the full bound: fragmented over UDP / SHM
  path.points()[4095].gamma(1.5);
  ASSERT_TRUE((*w)->write(path));
  // The reader joins afterwards and still gets the path (reliable, transient-local).
  auto pr = Participant::create(settings(23), "mpc");
  ASSERT_TRUE(pr);
  auto r = ReferencePathReader::create(
      **pr, kReferencePath, ReaderMode::kLatestBox,
      [](kite_msgs::ReferencePath& p) { p.points().reserve(kMaxPathPoints); });
  ASSERT_TRUE(r);
  ASSERT_TRUE(eventually([&] { return (*r)->received() >= 1; }, 10000));
  const auto* got = (*r)->latest();
  ASSERT_NE(got, nullptr);
  EXPECT_EQ(got->version(), 7u);
  ASSERT_EQ(got->points().size(), kMaxPathPoints);
  EXPECT_DOUBLE_EQ(got->points()[4095].gamma(), 1.5);
}

TEST(InProcess, WrongTypeForATopicIsRefused) {
  auto p = Participant::create(settings(24), "x");
  ASSERT_TRUE(p);
  auto w = MeasurementWriter::create(**p, kKiteState);
  ASSERT_FALSE(w);
  EXPECT_NE(w.error().find("kite/state"), std::string::npos) << w.error();
}

}  // namespace
}  // namespace kite::dds
