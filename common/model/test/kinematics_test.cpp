#include "model/kinematics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace kite::model {
namespace {

constexpr double kTs = 0.01;

TEST(Kinematics, PositionEq1) {
  const Vec3 p = position(M_PI / 6, M_PI / 4, 100.0);
  EXPECT_NEAR(p.norm(), 100.0, 1e-12);
  EXPECT_NEAR(p.z(), 50.0, 1e-12);
  EXPECT_NEAR(p.x(), p.y(), 1e-12);
}

TEST(Kinematics, HeadingAllFourQuadrants) {
  const double th = 0.5;
  const double c = std::cos(th);
  // Up (local north), right (+phi), down, left.
  EXPECT_NEAR(heading(th, 1.0, 0.0), 0.0, 1e-15);
  EXPECT_NEAR(heading(th, 0.0, 1.0 / c), M_PI / 2, 1e-15);
  EXPECT_NEAR(std::abs(heading(th, -1.0, 0.0)), M_PI, 1e-15);
  EXPECT_NEAR(heading(th, 0.0, -1.0 / c), -M_PI / 2, 1e-15);
  EXPECT_NEAR(heading(th, 1.0, 1.0 / c), M_PI / 4, 1e-15);
  EXPECT_NEAR(heading(th, -1.0, 1.0 / c), 3 * M_PI / 4, 1e-15);
  EXPECT_NEAR(heading(th, -1.0, -1.0 / c), -3 * M_PI / 4, 1e-15);
  EXPECT_NEAR(heading(th, 1.0, -1.0 / c), -M_PI / 4, 1e-15);
}

TEST(Kinematics, HeadingFallbackAtRest) {
  EXPECT_EQ(heading(0.5, 0.0, 0.0, 1.25), 1.25);
  EXPECT_EQ(heading(0.5, std::numeric_limits<double>::quiet_NaN(), 0.1, -0.5), -0.5);
}

TEST(Kinematics, HeadingInvertsRates) {
  ModelParams p;
  for (double g = -3.1; g < 3.1; g += 0.1) {
    const Vec2 xi(0.6, 0.2);
    const Vec2 d = rates(xi, g, p);
    EXPECT_NEAR(heading(xi(0), d(0), d(1)), g, 1e-12);
  }
}

TEST(Kinematics, JacobiansMatchCentralDifferences) {
  ModelParams p;
  p.v = 30.0;
  p.r = 120.0;
  const double h = 1e-6;
  for (double th : {0.2, 0.6, 1.1}) {
    for (double ph : {-0.5, 0.0, 0.4}) {
      for (double g : {-2.5, -0.7, 0.0, 1.3, 3.0}) {
        const Vec2 xi(th, ph);
        const Mat2 a = jacobian_xi(xi, g, p, kTs);
        const Vec2 b = jacobian_gamma(xi, g, p, kTs);
        for (int j = 0; j < 2; ++j) {
          Vec2 e = Vec2::Zero();
          e(j) = h;
          const Vec2 fd = (f_d(xi + e, g, p, kTs) - f_d(xi - e, g, p, kTs)) / (2 * h);
          EXPECT_NEAR(a(0, j), fd(0), 1e-8);
          EXPECT_NEAR(a(1, j), fd(1), 1e-8);
        }
        const Vec2 fg = (f_d(xi, g + h, p, kTs) - f_d(xi, g - h, p, kTs)) / (2 * h);
        EXPECT_NEAR(b(0), fg(0), 1e-8);
        EXPECT_NEAR(b(1), fg(1), 1e-8);
      }
    }
  }
}

TEST(Kinematics, WrapPi) {
  EXPECT_NEAR(wrap_pi(3 * M_PI), M_PI, 1e-12);
  EXPECT_NEAR(wrap_pi(-M_PI), M_PI, 1e-12);
  EXPECT_NEAR(wrap_pi(0.3 - 4 * M_PI), 0.3, 1e-12);
}

}  // namespace
}  // namespace kite::model
