#include "stats/percentile.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace kite::stats {
namespace {

TEST(Percentile, NearestRankIndex) {
  // Hand-computed nearest ranks: ceil(p n) - 1.
  EXPECT_EQ(percentile_index(0, 0.5), 0u);
  EXPECT_EQ(percentile_index(1, 0.99), 0u);
  EXPECT_EQ(percentile_index(10, 0.5), 4u);   // 5th of 10
  EXPECT_EQ(percentile_index(11, 0.5), 5u);   // 6th of 11 (the median)
  EXPECT_EQ(percentile_index(10, 0.9), 8u);   // 9th of 10
  EXPECT_EQ(percentile_index(10, 0.91), 9u);  // ceil(9.1) = 10th
  EXPECT_EQ(percentile_index(100, 0.99), 98u);
  EXPECT_EQ(percentile_index(1000, 0.999), 998u);
  EXPECT_EQ(percentile_index(7, 1.0), 6u);
  EXPECT_EQ(percentile_index(7, 2.0), 6u);
  EXPECT_EQ(percentile_index(7, 0.0), 0u);
  EXPECT_EQ(percentile_index(7, -1.0), 0u);
  EXPECT_EQ(percentile_index(7, std::numeric_limits<double>::quiet_NaN()), 0u);
  static_assert(percentile_index(4, 0.5) == 1, "constexpr");
}

TEST(Percentile, ValuesAndContainers) {
  const std::vector<double> v{5, 1, 4, 2, 3};
  EXPECT_EQ(percentile(v, 0.5), 3.0);
  EXPECT_EQ(percentile(v, 1.0), 5.0);
  EXPECT_EQ(percentile(v, 0.0), 1.0);
  EXPECT_EQ(percentile(v, 0.2), 1.0);  // ceil(1.0) = 1st
  EXPECT_EQ(percentile(v, 0.21), 2.0);
  EXPECT_EQ(percentile(std::vector<double>{}, 0.5, -1.0), -1.0);
  std::vector<std::int64_t> w{30, 10, 20};
  EXPECT_EQ(percentile_in_place(w.begin(), w.end(), 0.5), 20);
  EXPECT_EQ(percentile_of_sorted(std::vector<int>{1, 2, 3, 4}, 0.75), 3);
}

// The Python twin answers the same questions with the same samples.
TEST(Percentile, PythonTwinAgrees) {
  if (std::system("python3 -c 'import math' >/dev/null 2>&1") != 0) {
    GTEST_SKIP() << "python3 missing";
  }
  std::mt19937_64 rng(17);
  std::uniform_int_distribution<int> len(1, 400);
  std::normal_distribution<double> val(0.0, 1e3);
  const double ps[] = {0.0, 0.01, 0.1, 0.25, 1.0 / 3.0, 0.5, 0.9, 0.95, 0.99, 0.999, 1.0};
  const std::string in = testing::TempDir() + "percentile_in.txt";
  const std::string out = testing::TempDir() + "percentile_out.txt";
  std::vector<double> expected;
  {
    FILE* f = std::fopen(in.c_str(), "w");
    ASSERT_NE(f, nullptr);
    for (int c = 0; c < 300; ++c) {
      const double p = ps[static_cast<std::size_t>(c) % std::size(ps)];
      std::vector<double> v(static_cast<std::size_t>(len(rng)));
      for (double& x : v) x = std::round(val(rng) * 1e3) / 1e3;
      std::fprintf(f, "%.17g", p);
      for (double x : v) std::fprintf(f, " %.17g", x);
      std::fprintf(f, "\n");
      expected.push_back(percentile(v, p));
    }
    std::fclose(f);
  }
  const std::string cmd =
      "python3 " KITE_SOURCE_DIR "/common/stats/percentile.py < " + in + " > " + out;
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  FILE* f = std::fopen(out.c_str(), "r");
  ASSERT_NE(f, nullptr);
  std::size_t k = 0;
  double got = 0.0;
  while (std::fscanf(f, "%lf", &got) == 1) {
    ASSERT_LT(k, expected.size());
    EXPECT_EQ(got, expected[k]) << "case " << k;
    ++k;
  }
  std::fclose(f);
  EXPECT_EQ(k, expected.size());
}

}  // namespace
}  // namespace kite::stats
