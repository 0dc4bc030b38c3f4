#include "standby/owner_change.hpp"

#include <gtest/gtest.h>

namespace kite::standby {
namespace {

WriterId id(std::uint8_t b) {
  WriterId w{};
  w[15] = b;
  return w;
}

TEST(OwnerChangeTracker, FirstSampleIsNoChange) {
  OwnerChangeTracker t;
  EXPECT_FALSE(t.sample(id(1), 100).has_value());
  EXPECT_TRUE(t.has_owner());
  EXPECT_EQ(t.changes(), 0u);
}

TEST(OwnerChangeTracker, SameWriterIsNoChange) {
  OwnerChangeTracker t;
  for (std::uint64_t k = 0; k < 10; ++k) EXPECT_FALSE(t.sample(id(1), k * 10).has_value());
  EXPECT_EQ(t.changes(), 0u);
}

TEST(OwnerChangeTracker, ChangeCarriesTheGapSinceTheLastSampleOfTheOldOwner) {
  OwnerChangeTracker t;
  t.sample(id(1), 1000);
  t.sample(id(1), 2000);
  const auto c = t.sample(id(2), 14500);
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->from, id(1));
  EXPECT_EQ(c->to, id(2));
  EXPECT_EQ(c->gap_ns, 12500u);
  EXPECT_EQ(c->last_old_ns, 2000u);
  EXPECT_EQ(c->first_new_ns, 14500u);
  EXPECT_EQ(c->index, 1u);
  EXPECT_EQ(t.owner(), id(2));
  const auto back = t.sample(id(1), 15000);
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->index, 2u);
  EXPECT_EQ(back->gap_ns, 500u);
  EXPECT_EQ(t.max_gap_ns(), 12500u);
}

TEST(OwnerChangeTracker, TimeGoingBackwardsGivesNoNegativeGap) {
  OwnerChangeTracker t;
  t.sample(id(1), 5000);
  const auto c = t.sample(id(2), 4000);
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->gap_ns, 0u);
}

TEST(ModeWindow, CountsModesInTheWindowOnly) {
  ModeWindow w;
  for (std::uint64_t k = 0; k < 100; ++k) {
    w.add(k * 10, static_cast<std::uint8_t>(k >= 40 && k < 45 ? 1 : 0));  // 5 FALLBACK
  }
  const auto all = w.count(0, 10000);
  EXPECT_EQ(all.total, 100u);
  EXPECT_EQ(all.by_mode[1], 5u);
  const auto part = w.count(420, 600);  // samples 42..60
  EXPECT_EQ(part.total, 19u);
  EXPECT_EQ(part.by_mode[1], 3u);
  EXPECT_EQ(part.by_mode[0], 16u);
}

TEST(ModeWindow, UnknownModeCountsAsFaultAndOldSamplesFallOut) {
  ModeWindow w;
  w.add(5, 200);
  EXPECT_EQ(w.count(0, 10).by_mode[2], 1u);
  for (std::uint64_t k = 0; k < ModeWindow::kCapacity; ++k) w.add(100 + k, 0);
  EXPECT_EQ(w.count(0, 10).total, 0u);
  EXPECT_EQ(w.oldest_ns(), 100u);
}

}  // namespace
}  // namespace kite::standby
