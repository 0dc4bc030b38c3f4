#include "param/param.hpp"

#include <gtest/gtest.h>

#include <array>
#include <string>

namespace kite::param {
namespace {

enum class Mode { kA, kB };

struct Demo {
  double ts = 0.01;
  int horizon = 30;
  bool warm = true;
  std::array<double, 2> q{1.0, 2.0};
  Mode mode = Mode::kA;
};

template <class F>
void for_each_param(Demo& s, F&& f) {
  f(open_closed("ts", 0.0, 1.0, "s"), s.ts);
  f(closed("horizon", 1, 128, "steps"), s.horizon);
  f(flag("warm"), s.warm);
  f(positive("q"), s.q);
  f(Names<Mode, 2>{flag("mode"), {{"a", Mode::kA}, {"b", Mode::kB}}}, s.mode);
}

TEST(Param, DescribeNamesRangeAndUnit) {
  EXPECT_EQ(describe(open_closed("ts", 0.0, 1.0, "s")), "(0, 1] s");
  EXPECT_EQ(describe(closed("h", 1, 128, "steps")), "[1, 128] steps");
  EXPECT_EQ(describe(positive("r")), "> 0");
  EXPECT_EQ(describe(non_negative("r", "m")), ">= 0 m");
  EXPECT_EQ(describe(any("x", "rad")), "any finite number rad");
}

TEST(Param, ContainsHonoursOpenEndsAndRejectsNonFinite) {
  const Spec s = open_closed("ts", 0.0, 1.0, "s");
  EXPECT_FALSE(contains(s, 0.0));
  EXPECT_TRUE(contains(s, 1.0));
  EXPECT_FALSE(contains(s, 1.0000001));
  EXPECT_FALSE(contains(any("x"), HUGE_VAL));
  EXPECT_FALSE(contains(any("x"), NAN));
}

TEST(Param, CheckDerivesFromTheDeclaration) {
  Demo d;
  EXPECT_EQ(check(d), "");
  d.horizon = 0;
  EXPECT_EQ(check(d, "mpc"), "mpc.horizon = 0: must be [1, 128] steps");
  d.horizon = 30;
  d.q[1] = -1.0;
  EXPECT_EQ(check(d), "q[1] = -1: must be > 0");
  d.q[1] = 2.0;
  d.ts = NAN;
  EXPECT_NE(check(d).find("ts = nan"), std::string::npos);
}

TEST(Param, RangeErrorIsTheOneFormat) {
  EXPECT_EQ(range_error("smith.t_d_max", 0.0, "> 0 s"), "smith.t_d_max = 0: must be > 0 s");
  EXPECT_EQ(format_number(0.1), "0.1");
  EXPECT_EQ(format_number(1e5), "1e+05");
}

}  // namespace
}  // namespace kite::param
