// The hold plan on the control model (eq. 3a discrete with the delay): from headings around
// the circle, in the middle of a turn, the plan followed open loop brings the heading to the
// safe heading and holds it, within l_m and the rate bound; deterministic.
#include "tracking/hold_plan.hpp"

#include "model/kinematics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <deque>

namespace kite::tracking {
namespace {

constexpr double kTs = 0.01;
constexpr double kK = -2.3;
constexpr double kTd = 0.55;

// gamma_{k+1} = gamma_k + K Ts delta_{k-d} + g_c sin(gamma_k) Ts.
class ModelPlant {
 public:
  ModelPlant(int d, double gamma0, double g_c)
      : pipe_(static_cast<std::size_t>(d), 0.0), gamma_(gamma0), g_c_(g_c) {}
  double gamma() const { return gamma_; }
  void apply(double delta) {
    pipe_.push_back(delta);
    const double acting = pipe_.front();
    pipe_.pop_front();
    gamma_ = model::wrap_pi(gamma_ + kK * kTs * acting + g_c_ * std::sin(gamma_) * kTs);
  }

 private:
  std::deque<double> pipe_;
  double gamma_;
  double g_c_;
};

SmithSettings settings() {
  SmithSettings s;
  s.ts = kTs;
  s.delta_max = 1.0;
  s.delta_rate_max = 3.0;
  return s;
}

// Linear interpolation of the plan at t [s] after its stamp, the last point held.
double plan_at(const HoldPlan& p, double t) {
  const double x = t / p.period_s;
  const int i = static_cast<int>(std::floor(x));
  if (i >= p.points - 1) return p.delta[static_cast<std::size_t>(p.points - 1)];
  const double f = x - i;
  return (1.0 - f) * p.delta[static_cast<std::size_t>(i)] +
         f * p.delta[static_cast<std::size_t>(i + 1)];
}

struct Outcome {
  double end_error = 0.0;   // [rad] |heading - safe| at the end of the plan
  double held_error = 0.0;  // [rad] max |heading - safe| over hold_steps after it
  HoldPlan plan;
};

// Tracks `gamma_cmd` for 1 s from gamma_cmd - 0.6 (a turn in progress: pending inputs), then
// follows the plan computed after the last step, open loop.
Outcome fly(double gamma_cmd, double g_c, int hold_steps = 300) {
  const SmithParams params{kK, kTd, -0.83};
  SmithPredictor smith(settings(), params);
  const int d = static_cast<int>(std::lround(kTd / kTs));
  ModelPlant plant(d, model::wrap_pi(gamma_cmd - 0.6), g_c);
  for (int k = 0; k < 100; ++k) plant.apply(smith.step(gamma_cmd, plant.gamma()));
  HoldPlanStart start;
  start.gamma = plant.gamma();
  start.gravity_turn = g_c;
  Outcome o;
  EXPECT_TRUE(compute_hold_plan(smith, start, &o.plan));
  EXPECT_EQ(o.plan.points, kHoldPlanPoints);
  EXPECT_EQ(o.plan.delta[0], smith.last_delta());
  // The last step's input went to the plant already: follow the plan from the next one.
  const double plan_s = (o.plan.points - 1) * o.plan.period_s;
  const int n = static_cast<int>(std::lround(plan_s / kTs));
  for (int m = 1; m <= n; ++m) plant.apply(plan_at(o.plan, m * kTs));
  o.end_error = std::fabs(model::wrap_pi(plant.gamma()));
  for (int m = 1; m <= hold_steps; ++m) {
    plant.apply(plan_at(o.plan, plan_s + m * kTs));
    o.held_error = std::max(o.held_error, std::fabs(model::wrap_pi(plant.gamma())));
  }
  return o;
}

TEST(HoldPlan, BringsTheHeadingToTheZenithFromAroundTheCircleAndHoldsIt) {
  for (int i = -12; i <= 12; ++i) {
    const double gamma_cmd = i * 0.25;
    const Outcome o = fly(gamma_cmd, 0.0);
    EXPECT_LT(o.end_error, 0.05) << "from gamma_cmd " << gamma_cmd;
    EXPECT_LT(o.held_error, 0.05) << "from gamma_cmd " << gamma_cmd;
  }
}

TEST(HoldPlan, WithTheFittedGravityTurnOnAPlantThatHasIt) {
  // Under gravity the zenith is an unstable equilibrium of the open loop: held 1 s beyond
  // the plan (5 s in all, more than state_fault_s).
  for (int i = -12; i <= 12; ++i) {
    const double gamma_cmd = i * 0.25;
    const Outcome o = fly(gamma_cmd, 0.3, 100);
    EXPECT_LT(o.end_error, 0.05) << "from gamma_cmd " << gamma_cmd;
    EXPECT_LT(o.held_error, 0.05) << "from gamma_cmd " << gamma_cmd;
  }
}

TEST(HoldPlan, WithinLmAndTheRateBound) {
  const SmithSettings s = settings();
  for (int i = -12; i <= 12; ++i) {
    const Outcome o = fly(i * 0.25, 0.0);
    for (int j = 0; j < o.plan.points; ++j) {
      EXPECT_LE(std::fabs(o.plan.delta[static_cast<std::size_t>(j)]), s.delta_max);
      if (j > 0) {
        const double step = std::fabs(o.plan.delta[static_cast<std::size_t>(j)] -
                                      o.plan.delta[static_cast<std::size_t>(j - 1)]);
        EXPECT_LE(step, s.delta_rate_max * o.plan.period_s + 1e-12) << "point " << j;
      }
    }
  }
}

TEST(HoldPlan, TheModelHeadingAtTheEndIsTheOneTheModelPlantReaches) {
  // The plant gets the plan interpolated; the plan's own simulation the exact inputs: they
  // agree closely, and gamma_end is not a constant.
  const Outcome o = fly(2.0, 0.0);
  EXPECT_LT(std::fabs(o.plan.gamma_end), 0.05);
  EXPECT_NE(o.plan.gamma_start, o.plan.gamma_end);
}

TEST(HoldPlan, Deterministic) {
  const Outcome a = fly(1.3, 0.2);
  const Outcome b = fly(1.3, 0.2);
  EXPECT_EQ(0, std::memcmp(a.plan.delta.data(), b.plan.delta.data(),
                           sizeof(double) * a.plan.delta.size()));
}

TEST(HoldPlan, BadInputGivesNoPlan) {
  SmithPredictor smith(settings(), SmithParams{kK, kTd, -0.83});
  HoldPlanStart start;
  start.gamma = std::nan("");
  HoldPlan p;
  EXPECT_FALSE(compute_hold_plan(smith, start, &p));
  EXPECT_EQ(p.points, 0);
}

}  // namespace
}  // namespace kite::tracking
