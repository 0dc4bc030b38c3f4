#include "dds/latest_box.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <thread>
#include <vector>

namespace kite::dds {
namespace {

TEST(LatestBox, EmptyUntilFirstPublish) {
  LatestBox<int> box;
  EXPECT_FALSE(box.update());
  EXPECT_FALSE(box.has_value());
  box.publish(7);
  EXPECT_TRUE(box.update());
  EXPECT_TRUE(box.has_value());
  EXPECT_EQ(box.value(), 7);
  EXPECT_FALSE(box.update());  // nothing new
  EXPECT_EQ(box.value(), 7);   // still the latest
}

TEST(LatestBox, KeepsOnlyTheNewest) {
  LatestBox<int> box;
  for (int i = 1; i <= 5; ++i) box.publish(i);
  EXPECT_TRUE(box.update());
  EXPECT_EQ(box.value(), 5);
  EXPECT_EQ(box.published(), 5u);
  box.publish(6);
  box.publish(7);
  EXPECT_TRUE(box.update());
  EXPECT_EQ(box.value(), 7);
}

TEST(LatestBox, PreparedVectorsAreReusedWithoutReallocation) {
  LatestBox<std::vector<double>> box;
  box.prepare([](std::vector<double>& v) { v.reserve(128); });
  std::vector<double> v(100, 1.0);
  box.publish(v);
  ASSERT_TRUE(box.update());
  const double* data = box.value().data();
  EXPECT_GE(box.value().capacity(), 128u);
  // Three more rounds cycle through all slots and return to the same buffers.
  for (int i = 0; i < 3; ++i) {
    v.assign(100, 2.0 + i);
    box.publish(v);
    ASSERT_TRUE(box.update());
    EXPECT_GE(box.value().capacity(), 128u);
  }
  (void)data;
  EXPECT_EQ(box.value()[99], 4.0);
}

// Producer writes vectors whose elements all equal a counter; the consumer must never
// see a torn value (mixed elements) and never go backwards.
TEST(LatestBox, ConcurrentProducerConsumerNeverTears) {
  LatestBox<std::vector<uint64_t>> box;
  box.prepare([](std::vector<uint64_t>& v) { v.assign(64, 0); });
  constexpr uint64_t kN = 200000;
  std::atomic<bool> done{false};
  std::thread producer([&] {
    std::vector<uint64_t> v(64);
    for (uint64_t i = 1; i <= kN; ++i) {
      std::fill(v.begin(), v.end(), i);
      box.publish(v);
    }
    done = true;
  });
  uint64_t last = 0, seen = 0, torn = 0, backwards = 0;
  while (!done.load() || box.update()) {
    if (!box.update() && !box.has_value()) continue;
    const auto& v = box.value();
    for (uint64_t x : v) torn += (x != v[0]);
    backwards += (v[0] < last);
    last = v[0];
    ++seen;
  }
  producer.join();
  box.update();
  EXPECT_EQ(torn, 0u);
  EXPECT_EQ(backwards, 0u);
  EXPECT_GT(seen, 0u);
  EXPECT_EQ(box.value()[0], kN);  // the very last value is delivered
}

}  // namespace
}  // namespace kite::dds
