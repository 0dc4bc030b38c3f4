#include "service/rate_limited_log.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

namespace kite::service {
namespace {

constexpr std::uint64_t kMs = 1000000;

struct Line {
  std::size_t reason;
  std::uint64_t count;
  std::uint64_t total;
};

TEST(RateLimitedCounts, OneLinePerReasonPerIntervalWithCounts) {
  RateLimitedCounts<3> c(1000 * kMs);
  std::vector<Line> lines;
  auto emit = [&](std::size_t r, std::uint64_t n, std::uint64_t total, std::uint64_t) {
    lines.push_back({r, n, total});
  };
  // A flood: 100 events of reason 1 per 10 ms for 10 s, flushed every 10 ms.
  for (int i = 0; i < 1000; ++i) {
    const std::uint64_t now = static_cast<std::uint64_t>(i) * 10 * kMs;
    for (int k = 0; k < 100; ++k) c.note(1);
    if (i % 100 == 50) c.note(2);
    c.flush(now, emit);
  }
  std::uint64_t sum1 = 0;
  int n1 = 0, n2 = 0;
  for (const auto& l : lines) {
    EXPECT_NE(l.reason, 0U);
    if (l.reason == 1) {
      ++n1;
      sum1 += l.count;
    } else {
      ++n2;
    }
  }
  // The first event at once, then one line per second: 10 lines in 10 s, not 100000.
  EXPECT_EQ(n1, 10);
  EXPECT_EQ(n2, 10);
  EXPECT_EQ(lines.front().count, 100U);
  // Nothing is lost: the counts of the lines plus what is pending add up to the total.
  EXPECT_EQ(sum1 + c.pending(1), 100000U);
  EXPECT_EQ(c.total(1), 100000U);
}

TEST(RateLimitedCounts, QuietReasonIsReportedAtOnceAfterTheInterval) {
  RateLimitedCounts<2> c(1000 * kMs);
  std::vector<std::uint64_t> at;
  auto emit = [&](std::size_t, std::uint64_t, std::uint64_t, std::uint64_t) {};
  c.note(0);
  c.flush(0, emit);
  c.note(0);
  int lines = 0;
  c.flush(500 * kMs, [&](std::size_t, std::uint64_t n, std::uint64_t, std::uint64_t) {
    ++lines;
    EXPECT_EQ(n, 1U);
  });
  EXPECT_EQ(lines, 0) << "within the interval: held";
  c.flush(1000 * kMs, [&](std::size_t, std::uint64_t n, std::uint64_t total, std::uint64_t span) {
    ++lines;
    EXPECT_EQ(n, 1U);
    EXPECT_EQ(total, 2U);
    EXPECT_EQ(span, 1000 * kMs);
  });
  EXPECT_EQ(lines, 1);
  (void)at;
}

}  // namespace
}  // namespace kite::service
