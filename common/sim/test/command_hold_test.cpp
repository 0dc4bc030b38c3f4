// The actuator controller's command hold, at fixed 10 ms ticks: the command while commands
// come, the hold plan (indexed by the time since its stamp) after command_timeout_s of
// silence, the command again when they resume (through the motor's rate limit on the plant).
#include "sim/command_hold.hpp"
#include "sim/kite_plant.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

namespace kite::sim {
namespace {

constexpr std::uint64_t kTick = 10'000'000;  // [ns]

// A plan of n points, 50 ms apart: a + b i.
std::vector<double> ramp_plan(double a, double b, int n) {
  std::vector<double> p(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) p[static_cast<std::size_t>(i)] = a + b * i;
  return p;
}

TEST(CommandHold, FollowsThePlanAfterTheTimeoutAndResumes) {
  ActuatorSettings s;  // command_timeout_s = 0.03
  CommandHold hold(s);
  std::uint64_t plan_stamp = 0;
  for (int k = 0; k <= 100; ++k) {
    const std::uint64_t now = k * kTick;
    const double cmd = 0.3 + 0.001 * k;
    hold.on_command(now, cmd);
    const auto p = ramp_plan(cmd, -0.02, 60);
    ASSERT_TRUE(hold.set_plan(now, 0.05, p.data(), 60));
    plan_stamp = now;
    EXPECT_EQ(hold.output(now), cmd);
    EXPECT_FALSE(hold.holding());
  }
  const double last_cmd = 0.3 + 0.001 * 100;
  // Silent: the last command up to the timeout (3 ticks), then the plan.
  for (int k = 101; k <= 103; ++k) {
    EXPECT_EQ(hold.output(k * kTick), last_cmd) << k;
    EXPECT_FALSE(hold.holding());
  }
  for (int k = 104; k <= 400; ++k) {
    const double t = static_cast<double>(k * kTick - plan_stamp) * 1e-9;
    const double expected = last_cmd - 0.02 * std::min(t / 0.05, 59.0);
    EXPECT_NEAR(hold.output(k * kTick), expected, 1e-12) << k;
    EXPECT_TRUE(hold.holding());
  }
  EXPECT_EQ(hold.stats().holds, 1u);
  EXPECT_EQ(hold.stats().hold_ticks, 297u);
  // Commands again: the command at once.
  hold.on_command(401 * kTick, -0.1);
  EXPECT_EQ(hold.output(401 * kTick), -0.1);
  EXPECT_FALSE(hold.holding());
}

TEST(CommandHold, OnThePlantTheReturnIsARampOfTheMotor) {
  SimSettings s;
  s.sensors.noise_enabled = false;
  KitePlant plant(s);
  CommandHold hold(s.actuator);
  const auto p = ramp_plan(0.0, 0.02, 60);  // to +1.18 m, the motor saturates it at 1 m
  double prev_motor = 0.0;
  double max_step = 0.0;
  for (int k = 0; k < 300; ++k) {
    const std::uint64_t now = k * kTick;
    if (k <= 10) {
      hold.on_command(now, 0.0);
      hold.set_plan(now, 0.05, p.data(), 60);
    }
    if (k >= 200) hold.on_command(now, -0.5);  // commands resume
    plant.set_command(hold.output(now));
    plant.step(0.01);
    const Truth t = plant.truth();
    max_step = std::max(max_step, std::fabs(t.delta_motor_m - prev_motor));
    prev_motor = t.delta_motor_m;
    if (k == 150) {
      EXPECT_NEAR(t.delta_cmd_m, 0.02 * (1.40 / 0.05), 1e-9);  // the plan at 1.4 s
    }
  }
  EXPECT_NEAR(prev_motor, -0.5, 1e-9);  // back on the command
  EXPECT_LE(max_step, s.actuator.max_rate_mps * 0.01 + 1e-9);
  EXPECT_GT(max_step, 0.5 * s.actuator.max_rate_mps * 0.01);  // the return did ramp
}

TEST(CommandHold, WithoutAPlanOrWithTheTimeoutOffTheLastCommandIsHeld) {
  ActuatorSettings s;
  CommandHold no_plan(s);
  no_plan.on_command(0, 0.4);
  EXPECT_EQ(no_plan.output(100 * kTick), 0.4);
  EXPECT_EQ(no_plan.stats().no_plan_ticks, 1u);
  s.command_timeout_s = 0.0;
  CommandHold off(s);
  const auto p = ramp_plan(0.0, 0.1, 10);
  off.on_command(0, 0.4);
  ASSERT_TRUE(off.set_plan(0, 0.05, p.data(), 10));
  EXPECT_EQ(off.output(100 * kTick), 0.4);
  EXPECT_FALSE(off.holding());
}

TEST(CommandHold, BadPlansAreRejectedAndTheGoodOneStays) {
  CommandHold hold(ActuatorSettings{});
  hold.on_command(0, 0.0);
  auto good = ramp_plan(0.2, 0.0, 5);
  ASSERT_TRUE(hold.set_plan(5 * kTick, 0.05, good.data(), 5));
  auto bad = ramp_plan(-0.7, 0.0, 5);
  bad[3] = std::nan("");
  EXPECT_FALSE(hold.set_plan(6 * kTick, 0.05, bad.data(), 5));
  bad[3] = 0.0;
  EXPECT_FALSE(hold.set_plan(4 * kTick, 0.05, bad.data(), 5));    // older than the one in use
  EXPECT_FALSE(hold.set_plan(6 * kTick, 0.0, bad.data(), 5));     // no period
  EXPECT_FALSE(hold.set_plan(6 * kTick, 0.05, bad.data(), 0));    // no point
  EXPECT_FALSE(hold.set_plan(6 * kTick, 0.05, bad.data(), 500));  // too many
  EXPECT_EQ(hold.stats().plans_rejected, 5u);
  EXPECT_EQ(hold.output(50 * kTick), 0.2);
}

TEST(SimSettings, CommandTimeoutIsValidated) {
  SimSettings s;
  s.actuator.command_timeout_s = -0.01;
  EXPECT_NE(s.validate().find("sim.actuator.command_timeout_s"), std::string::npos);
  s.actuator.command_timeout_s = std::nan("");
  EXPECT_NE(s.validate().find("sim.actuator.command_timeout_s"), std::string::npos);
}

}  // namespace
}  // namespace kite::sim
