#include "mpc/delay_predictor.hpp"
#include "mpc/wrap.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

namespace kite::mpc {
namespace {

TEST(CommandHistory, RingOrderAndWrap) {
  CommandHistory h;
  h.configure(4);
  h.reset(0.5);
  EXPECT_EQ(h.size(), 4);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(h.back(i), 0.5);
  for (int i = 1; i <= 6; ++i) h.push(0.1 * i);
  EXPECT_DOUBLE_EQ(h.back(0), 0.6);
  EXPECT_DOUBLE_EQ(h.back(3), 0.3);
  EXPECT_DOUBLE_EQ(h.back(10), 0.3);  // older than stored: oldest
  h.replace_newest(-1.0);
  EXPECT_DOUBLE_EQ(h.back(0), -1.0);
  EXPECT_TRUE(h.pop_newest());
  EXPECT_DOUBLE_EQ(h.back(0), 0.5);
  EXPECT_EQ(h.size(), 3);
}

TEST(DelayPredictor, EqualsDExplicitSteps) {
  const model::ModelParams p{-2.0, 0.6, 25.0, 150.0};
  const double ts = 0.01;
  const int d = 60;
  CommandHistory h;
  h.configure(d + 2);
  h.reset(0.0);
  std::vector<double> cmds;
  for (int i = 0; i < d; ++i) {
    cmds.push_back(2.0 * std::sin(0.07 * i) - 0.3);  // gamma_cmd_{k-d+i}
    h.push(cmds.back());
  }
  const model::Vec2 xi0(0.5, -0.2);
  std::vector<model::Vec2> pts(static_cast<std::size_t>(d + 1));
  const model::Vec2 xi_hat = predict_delay(xi0, h, d, p, ts, pts.data());
  model::Vec2 x = xi0;
  EXPECT_EQ(pts[0], xi0);
  for (int j = 0; j < d; ++j) {
    x = model::f_d(x, cmds[static_cast<std::size_t>(j)], p, ts);
    EXPECT_NEAR((pts[static_cast<std::size_t>(j + 1)] - x).norm(), 0.0, 1e-12) << j;
  }
  EXPECT_NEAR((xi_hat - x).norm(), 0.0, 1e-12);
  // d = 0: no prediction.
  EXPECT_EQ(predict_delay(xi0, h, 0, p, ts, nullptr), xi0);
}

}  // namespace
}  // namespace kite::mpc

// The hot-path wrap must be model::wrap_pi bit for bit (the guidance output must not
// change): dense grid over several turns, the branch edges and non-finite values.
TEST(WrapAngle, BitIdenticalToModelWrapPi) {
  std::vector<double> xs = {0.0,
                            -0.0,
                            M_PI,
                            -M_PI,
                            2 * M_PI,
                            -2 * M_PI,
                            3 * M_PI,
                            1e-300,
                            1e300,
                            std::nextafter(M_PI, 0.0),
                            std::nextafter(-M_PI, 0.0),
                            std::nextafter(M_PI, 4.0),
                            std::nextafter(-M_PI, -4.0)};
  for (int i = -200000; i <= 200000; ++i) xs.push_back(i * 1.2345e-4);
  for (double x : xs) {
    const double a = kite::mpc::wrap_angle(x), b = kite::model::wrap_pi(x);
    EXPECT_EQ(std::memcmp(&a, &b, sizeof a), 0) << x;
  }
  EXPECT_TRUE(std::isnan(kite::mpc::wrap_angle(std::numeric_limits<double>::quiet_NaN())));
  EXPECT_TRUE(std::isnan(kite::mpc::wrap_angle(std::numeric_limits<double>::infinity())));
}
