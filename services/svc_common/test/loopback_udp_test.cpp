// The hardware-link socket pair on 127.0.0.1 (run in a network namespace: CTest
// loopback_udp): datagrams arrive whole and in order, an empty receiver does not block,
// a port taken is refused naming it.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>

#include "svc_common/loopback_udp.hpp"

namespace kite::svc {
namespace {

constexpr int kPort = 47931;

TEST(LoopbackUdp, DatagramsArriveWholeAndInOrderAndAnEmptyReceiverDoesNotBlock) {
  LoopbackUdpReceiver rx;
  ASSERT_EQ(rx.open(kPort), "");
  std::array<uint8_t, 64> buf{};
  EXPECT_EQ(rx.receive(buf.data(), buf.size()), -1);  // nothing yet, no block
  EXPECT_FALSE(rx.wait(10));
  LoopbackUdpSender tx;
  ASSERT_EQ(tx.open(kPort), "");
  const uint8_t a[3] = {1, 2, 3}, b[5] = {9, 8, 7, 6, 5};
  tx.send(a, sizeof a);
  tx.send(b, sizeof b);
  ASSERT_TRUE(rx.wait(1000));
  ASSERT_EQ(rx.receive(buf.data(), buf.size()), 3);
  EXPECT_EQ(buf[2], 3);
  ASSERT_TRUE(rx.wait(1000));
  ASSERT_EQ(rx.receive(buf.data(), buf.size()), 5);
  EXPECT_EQ(buf[0], 9);
  EXPECT_EQ(rx.receive(buf.data(), buf.size()), -1);
}

TEST(LoopbackUdp, APortTakenIsRefusedNamingIt) {
  LoopbackUdpReceiver first, second;
  ASSERT_EQ(first.open(kPort + 1), "");
  const std::string e = second.open(kPort + 1);
  EXPECT_EQ(e.rfind("cannot bind 127.0.0.1:47932: ", 0), 0u) << e;
}

}  // namespace
}  // namespace kite::svc
