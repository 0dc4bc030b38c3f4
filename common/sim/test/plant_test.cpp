// Tests of the kite plant: physics sanity (falling, energy, zero-steering flight to the
// zenith region, turn rate ~ K_eff delta), actuator dead time, winch, sensors,
// determinism for a seed and the convergence order of the integration.
#include "sim/kite_plant.hpp"
#include "sim/test/figure_eight_pilot.hpp"
#include "sim/test/scenario_yaml.hpp"
#include "sim/wind.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

namespace kite::sim {
namespace {

// Quiet settings for physics checks: no noise, no winch, no gusts.
SimSettings quiet() {
  SimSettings s;
  s.sensors.noise_enabled = false;
  s.winch.enabled = false;
  s.initial.r_m = 150.0;
  return s;
}

TEST(SimSettings, DefaultsAreValid) { EXPECT_EQ(SimSettings{}.validate(), ""); }

TEST(SimSettings, ErrorNamesTheField) {
  SimSettings s;
  s.kite.area_m2 = -1.0;
  EXPECT_NE(s.validate().find("sim.kite.area_m2"), std::string::npos) << s.validate();
  s = SimSettings{};
  s.wind.shear.model = "cubic";
  EXPECT_NE(s.validate().find("sim.wind.shear.model"), std::string::npos);
  s = SimSettings{};
  s.step_s = 0.02;  // not well below the 10 ms control period
  EXPECT_NE(s.validate().find("sim.step_s"), std::string::npos);
  s = SimSettings{};
  s.initial.r_m = std::nan("");
  EXPECT_NE(s.validate().find("sim.initial.r_m"), std::string::npos);
}

TEST(KitePlant, CreateRejectsInvalidSettings) {
  SimSettings s;
  s.actuator.lag_time_constant_s = 0.0;
  std::string err;
  EXPECT_FALSE(KitePlant::create(s, &err).has_value());
  EXPECT_NE(err.find("sim.actuator.lag_time_constant_s"), std::string::npos) << err;
  EXPECT_TRUE(KitePlant::create(SimSettings{}, &err).has_value());
}

TEST(KitePlant, FallsWithoutWind) {
  SimSettings s = quiet();
  s.wind.speed_mps = 0.0;
  s.initial.theta_rad = 0.6;
  s.initial.speed_mps = 0.0;
  KitePlant plant(s);
  double prev = plant.truth().theta_rad;
  int steps = 0;
  while (!plant.crashed() && steps < 3000) {
    plant.step(0.01);
    const double th = plant.truth().theta_rad;
    EXPECT_LE(th, prev + 1e-12) << "at t = " << plant.time_s();
    prev = th;
    ++steps;
  }
  EXPECT_TRUE(plant.crashed());
  EXPECT_EQ(plant.truth().theta_rad, 0.0);
  EXPECT_TRUE(plant.truth().crashed);
  // Time continues, the kite stays on the ground.
  plant.step(1.0);
  EXPECT_EQ(plant.truth().theta_rad, 0.0);
}

TEST(KitePlant, OverTheZenithIsReportedAndNothingNonFinite) {
  SimSettings s = quiet();
  s.wind.speed_mps = 0.0;
  s.initial.theta_rad = 1.35;
  s.initial.heading_rad = 0.0;
  s.initial.speed_mps = 80.0;  // coasts (almost no drag) over the pole of the coordinates
  s.kite.lift_coefficient = 0.0;
  s.kite.drag_coefficient = 1e-3;
  s.tether.drag_coefficient = 0.0;
  KitePlant plant(s);
  plant.step(3.0);
  EXPECT_TRUE(plant.crashed());
  const Truth tr = plant.truth();
  EXPECT_TRUE(std::isfinite(tr.theta_rad) && std::isfinite(tr.tether_force_n) &&
              std::isfinite(tr.gamma_rad) && tr.p_GK_G.allFinite());
  const SensorSample m = plant.sample();
  EXPECT_TRUE(std::isfinite(m.theta_rad) && std::isfinite(m.force_n));
}

TEST(KitePlant, EnergyDoesNotIncreaseWithoutWind) {
  SimSettings s = quiet();
  s.wind.speed_mps = 0.0;
  s.initial.theta_rad = 0.5;
  s.initial.heading_rad = M_PI / 2;  // crosswind: lift and drag act, nothing drives
  s.initial.speed_mps = 25.0;
  KitePlant plant(s);
  const double e0 = plant.truth().energy_j;
  double prev = e0;
  for (int k = 0; k < 2000 && !plant.crashed(); ++k) {
    plant.step(0.01);
    const double e = plant.truth().energy_j;
    ASSERT_LE(e, prev + 1e-9 * e0) << "energy grew at t = " << plant.time_s();
    prev = e;
  }
  EXPECT_LT(prev, 0.9 * e0);  // drag dissipates
}

TEST(KitePlant, ZeroSteeringFliesStraightToTheZenithRegion) {
  SimSettings s = quiet();
  s.initial.theta_rad = 0.3;
  s.initial.phi_rad = 0.0;
  s.initial.heading_rad = 0.0;  // straight up the middle of the wind window
  s.initial.speed_mps = 20.0;
  KitePlant plant(s);
  for (int k = 0; k < 3000; ++k) {
    plant.step(0.01);
    const Truth tr = plant.truth();
    ASSERT_FALSE(tr.crashed);
    if (tr.v_theta_phi > 1.0) {
      EXPECT_NEAR(tr.gamma_rad, 0.0, 1e-9);  // flies straight: heading constant
      EXPECT_NEAR(tr.gamma_dot, 0.0, 1e-9);
    }
  }
  const Truth end = plant.truth();
  // It parks at the upper edge of the wind window, where lift/drag and weight balance the
  // wind: atan(L/D) above the wind direction without weight, a little lower with it.
  const double l_over_d = s.kite.lift_coefficient / s.kite.drag_coefficient;
  EXPECT_LT(end.theta_rad, std::atan(l_over_d) + 0.02);
  EXPECT_GT(end.theta_rad, std::atan(l_over_d) - 0.25);
  EXPECT_LT(end.v_theta_phi, 0.2);
  EXPECT_NEAR(end.phi_rad, 0.0, 1e-9);
  EXPECT_GT(end.tether_force_n, 0.0);
}

TEST(KitePlant, ZeroSteeringFromTheSideFliesStraightWhileFast) {
  // Off the symmetry line the zenith equilibrium is unstable along the window edge for a
  // point mass (docs/kite-model.md); what must hold is straight flight while the kite is
  // fast, and the climb towards the edge of the wind window.
  SimSettings s = quiet();
  s.initial.theta_rad = 0.4;
  s.initial.phi_rad = 0.4;
  s.initial.heading_rad = 0.0;
  s.initial.speed_mps = 25.0;
  KitePlant plant(s);
  plant.step(0.3);  // initial speed/force transient
  const double gamma0 = plant.truth().gamma_rad;
  double max_turn = 0.0, max_theta = 0.0;
  for (int k = 0; k < 700; ++k) {
    plant.step(0.01);
    const Truth tr = plant.truth();
    ASSERT_FALSE(tr.crashed);
    max_theta = std::max(max_theta, tr.theta_rad);
    if (plant.time_s() < 2.5) {
      max_turn = std::max(max_turn, std::abs(tr.gamma_dot));
      EXPECT_NEAR(tr.gamma_rad, gamma0, 0.15);
    }
  }
  // Well below what a modest steering input produces (K delta ~ 0.5 rad/s at 0.2 m).
  EXPECT_LT(max_turn, 0.1) << "rad/s";
  EXPECT_GT(max_theta, 1.0);
}

TEST(KitePlant, ConstantSteeringTurnsAtKeffTimesDelta) {
  for (const double delta : {0.1, 0.25, -0.25}) {
    SimSettings s = quiet();
    s.initial.theta_rad = 0.5;
    s.initial.heading_rad = 0.0;
    s.initial.speed_mps = 30.0;
    s.initial.delta_m = delta;  // already applied: no actuator transient
    KitePlant plant(s);
    plant.set_command(delta);
    plant.step(0.1);  // speed settles
    const Truth a = plant.truth();
    double k_mean = 0.0;
    int n = 0;
    for (int k = 0; k < 30; ++k) {
      plant.step(0.01);
      k_mean += plant.truth().K_eff;
      ++n;
    }
    k_mean /= n;
    const Truth b = plant.truth();
    const double rate = model::wrap_pi(b.gamma_rad - a.gamma_rad) / (b.t_s() - a.t_s());
    EXPECT_LT(k_mean, 0.0);  // sign convention: delta > 0 turns towards -phi
    EXPECT_LT(rate * delta, 0.0);
    EXPECT_NEAR(rate / (k_mean * delta), 1.0, 0.15) << "delta " << delta;
    // The magnitude the controller is designed for (paper: C0 = -0.83 m).
    EXPECT_GT(-k_mean, 1.0);
    EXPECT_LT(-k_mean, 4.0);
    // Point-mass estimate: lateral lift L delta / lever over m v.
    const double q = 0.5 * s.environment.air_density_kgpm3 * b.v_apparent * b.v_apparent;
    const double m = s.kite.mass_kg + s.tether.inertia_mass_fraction * s.tether.lines *
                                          s.tether.density_kgpm3 * M_PI * s.tether.diameter_m *
                                          s.tether.diameter_m / 4 * b.r_m;
    const double k_est = -q * s.kite.area_m2 * s.kite.lift_coefficient /
                         (s.kite.steering_lever_m * m * b.v_theta_phi);
    EXPECT_NEAR(b.K_eff / k_est, 1.0, 0.3);
  }
}

TEST(KitePlant, DeadTimeThenLag) {
  for (const double r : {124.0, 216.0}) {
    SimSettings s = quiet();
    s.initial.r_m = r;
    s.actuator.max_rate_mps = 100.0;  // let the step through the motor almost unchanged
    KitePlant plant(s);
    plant.step(0.5);
    const double t_cmd = plant.time_s();
    plant.set_command(0.4);
    const double dead = plant.dead_time_at(r);
    double t_seen = -1.0, t_63 = -1.0;
    while (plant.time_s() < t_cmd + 2.0) {
      plant.step(0.001);
      const Truth tr = plant.truth();
      if (t_seen < 0 && tr.delta_delayed_m > 0.2) t_seen = plant.time_s() - t_cmd;
      if (t_63 < 0 && tr.delta_applied_m > 0.4 * (1 - std::exp(-1.0))) {
        t_63 = plant.time_s() - t_cmd;
      }
    }
    EXPECT_NEAR(t_seen, dead, 0.003) << "r = " << r;
    EXPECT_NEAR(t_63, dead + s.actuator.lag_time_constant_s, 0.01) << "r = " << r;
    EXPECT_NEAR(plant.truth().t_d_eff, dead + s.actuator.lag_time_constant_s, 1e-12);
  }
  // The delay grows with the line length over the paper's range.
  KitePlant p(SimSettings{});
  EXPECT_GT(p.dead_time_at(216.0), p.dead_time_at(124.0) + 0.1);
}

TEST(KitePlant, SteeringSaturationAndRateLimit) {
  SimSettings s = quiet();
  KitePlant plant(s);
  plant.set_command(5.0);
  plant.step(0.1);
  EXPECT_NEAR(plant.truth().delta_motor_m, s.actuator.max_rate_mps * 0.1, 1e-9);
  plant.step(1.0);
  EXPECT_DOUBLE_EQ(plant.truth().delta_motor_m, s.actuator.max_delta_m);
  EXPECT_FALSE(plant.set_command(std::nan("")));
  EXPECT_EQ(plant.stats().rejected_commands, 1);
  EXPECT_DOUBLE_EQ(plant.truth().delta_cmd_m, 5.0);
}

TEST(KitePlant, WinchReelsOutUnderLoadAndHoldsWhenDisabled) {
  SimSettings on;
  on.sensors.noise_enabled = false;
  on.initial.r_m = 124.0;
  SimSettings off = on;
  off.winch.enabled = false;
  KitePlant a(on), b(off);
  testing::FigureEightPilot pa, pb;
  for (int k = 0; k < 1000; ++k) {
    const Truth ta = a.truth(), tb = b.truth();
    a.set_command(pa.command(ta.theta_rad, ta.phi_rad, ta.gamma_rad));
    b.set_command(pb.command(tb.theta_rad, tb.phi_rad, tb.gamma_rad));
    a.step(0.01);
    b.step(0.01);
  }
  ASSERT_FALSE(a.crashed());
  ASSERT_FALSE(b.crashed());
  EXPECT_GT(a.truth().r_m, 124.0 + 1.0);
  EXPECT_GT(a.truth().r_dot, 0.0);
  EXPECT_EQ(b.truth().r_m, 124.0);
  EXPECT_EQ(b.truth().r_dot, 0.0);
}

TEST(KitePlant, SensorSampleQuantisedStampedAndNoisy) {
  SimSettings s = quiet();
  KitePlant plant(s);
  plant.step(0.25);
  SensorSample m = plant.sample();
  const Truth tr = plant.truth();
  const double lsb = 2 * M_PI / s.sensors.angle_counts_per_rev;
  EXPECT_EQ(m.stamp_ns, 250000000);
  EXPECT_EQ(m.sequence, 0u);
  EXPECT_NEAR(m.theta_rad, tr.theta_rad, 0.5 * lsb + 1e-15);
  EXPECT_NEAR(m.phi_rad, tr.phi_rad, 0.5 * lsb + 1e-15);
  EXPECT_NEAR(m.r_m, tr.r_m, 0.5 * s.sensors.line_length_lsb_m + 1e-12);
  EXPECT_NEAR(m.force_n, tr.tether_force_n, 0.5 * s.sensors.force_lsb_n + 1e-9);
  EXPECT_EQ(m.theta_rad, m.counts.theta * lsb);
  EXPECT_EQ(m.r_m, m.counts.line_length * s.sensors.line_length_lsb_m);
  EXPECT_EQ(plant.sample().sequence, 1u);

  s.sensors.noise_enabled = true;
  KitePlant noisy(s);
  double sum2 = 0.0;
  const int n = 4000;
  for (int k = 0; k < n; ++k) {
    noisy.step(0.001);
    const double e = noisy.sample().theta_rad - noisy.truth().theta_rad;
    sum2 += e * e;
  }
  EXPECT_NEAR(std::sqrt(sum2 / n), s.sensors.theta_noise_rad, 0.15 * s.sensors.theta_noise_rad);
}

// Runs the pilot for `seconds` and returns every sample and truth.
struct FlightLog {
  std::vector<SensorSample> samples;
  std::vector<Truth> truths;
};
FlightLog fly(const SimSettings& s, double seconds) {
  KitePlant plant(s);
  testing::FigureEightPilot pilot;
  FlightLog run;
  for (int k = 0; k < static_cast<int>(seconds * 100); ++k) {
    const Truth tr = plant.truth();
    run.truths.push_back(tr);
    run.samples.push_back(plant.sample());
    plant.set_command(pilot.command(tr.theta_rad, tr.phi_rad, tr.gamma_rad));
    plant.step(0.01);
  }
  return run;
}

bool same_sample(const SensorSample& a, const SensorSample& b) {
  return a.stamp_ns == b.stamp_ns && a.theta_rad == b.theta_rad && a.phi_rad == b.phi_rad &&
         a.r_m == b.r_m && a.force_n == b.force_n && a.reel_speed_mps == b.reel_speed_mps &&
         std::memcmp(&a.counts, &b.counts, sizeof(a.counts)) == 0;
}

TEST(KitePlant, DeterministicForASeed) {
  SimSettings s;
  s.wind.gusts.enabled = true;
  s.wind.gusts.mean_interval_s = 3.0;
  s.wind.turbulence.enabled = true;
  s.wind.shear.model = "power";
  const FlightLog a = fly(s, 20.0), b = fly(s, 20.0);
  ASSERT_EQ(a.samples.size(), b.samples.size());
  for (size_t i = 0; i < a.samples.size(); ++i) {
    ASSERT_TRUE(same_sample(a.samples[i], b.samples[i])) << i;
    ASSERT_EQ(a.truths[i].theta_rad, b.truths[i].theta_rad) << i;
    ASSERT_EQ(a.truths[i].phi_rad, b.truths[i].phi_rad) << i;
    ASSERT_EQ(a.truths[i].r_m, b.truths[i].r_m) << i;
    ASSERT_EQ(a.truths[i].tether_force_n, b.truths[i].tether_force_n) << i;
    ASSERT_EQ(a.truths[i].K_eff, b.truths[i].K_eff) << i;
  }
  s.seed = 2;
  const FlightLog c = fly(s, 20.0);
  int differ = 0, wind_differ = 0;
  for (size_t i = 0; i < a.samples.size(); ++i) {
    differ += same_sample(a.samples[i], c.samples[i]) ? 0 : 1;
    wind_differ += a.truths[i].v_w_G == c.truths[i].v_w_G ? 0 : 1;
  }
  EXPECT_GT(differ, static_cast<int>(a.samples.size()) * 9 / 10);
  EXPECT_GT(wind_differ, static_cast<int>(a.samples.size()) * 9 / 10);
}

TEST(KitePlant, StepSizeConvergenceIsHighOrder) {
  // From the side of the window with a slight constant steering and the winch on: the
  // kite climbs, turns across the window and dives, 10 s, sub-steps 4, 2 and 1 ms.
  auto final_state = [](double h) {
    SimSettings s;
    s.sensors.noise_enabled = false;
    s.step_s = h;
    s.initial.theta_rad = 0.4;
    s.initial.phi_rad = 0.4;
    s.initial.r_m = 150.0;
    s.initial.delta_m = 0.05;
    KitePlant plant(s);
    plant.set_command(0.05);
    plant.step(10.0);
    const Truth tr = plant.truth();
    EXPECT_FALSE(tr.crashed);
    return std::vector<double>{tr.theta_rad * tr.r_m, tr.phi_rad * tr.r_m, tr.r_m};
  };
  const auto x4 = final_state(0.004), x2 = final_state(0.002), x1 = final_state(0.001);
  double e42 = 0.0, e21 = 0.0;
  for (int i = 0; i < 3; ++i) {
    e42 = std::max(e42, std::abs(x4[i] - x2[i]));
    e21 = std::max(e21, std::abs(x2[i] - x1[i]));
  }
  // RK4 gives a ratio of 16; the actuator and winch are smooth here. Ask for > 8 (order 3).
  EXPECT_GT(e42, 0.0);
  EXPECT_GT(e42 / e21, 8.0) << "e(4,2 ms) = " << e42 << " m, e(2,1 ms) = " << e21 << " m";
  EXPECT_LT(e21, 1e-3);  // [m] after 10 s at the default 1 ms step
  std::printf("convergence: e(4,2 ms) = %.3g m, e(2,1 ms) = %.3g m, ratio %.1f\n", e42, e21,
              e42 / e21);
}

TEST(KitePlant, FlyableFigureEightsWithATestPilot) {
  SimSettings s;
  s.winch.enabled = false;
  s.initial.r_m = 150.0;
  const FlightLog run = fly(s, 60.0);
  double phi_min = 0, phi_max = 0, th_min = 10;
  int crossings = 0;
  for (size_t i = 1; i < run.truths.size(); ++i) {
    const Truth& t = run.truths[i];
    ASSERT_FALSE(t.crashed) << "at " << t.t_s();
    phi_min = std::min(phi_min, t.phi_rad);
    phi_max = std::max(phi_max, t.phi_rad);
    th_min = std::min(th_min, t.theta_rad);
    if ((run.truths[i - 1].phi_rad < 0) != (t.phi_rad < 0)) ++crossings;
  }
  EXPECT_LT(phi_min, -0.35);
  EXPECT_GT(phi_max, 0.35);
  EXPECT_GT(th_min, 0.1);
  EXPECT_GE(crossings, 6);  // >= 3 figure-eight cycles in 60 s
}

TEST(KitePlant, EquationThreeAFitOnFigureEightsSeesKeffAndTheDelay) {
  // What an identifier of eq. (3a) sees: least squares of the true turn rate on the
  // commanded steering over candidate delays, 50 s of figure-eights at r = 150 m.
  SimSettings s = quiet();
  const FlightLog run = fly(s, 60.0);
  std::vector<double> cmd;
  for (size_t k = 1; k < run.truths.size(); ++k) cmd.push_back(run.truths[k].delta_cmd_m);
  double best = 1e300, k_best = 0.0, d_best = 0.0, k_true = 0.0;
  for (int d = 20; d <= 100; ++d) {
    double sxy = 0.0, sxx = 0.0, syy = 0.0;
    for (size_t k = 1000; k < cmd.size(); ++k) {
      // truths[k] is at t_k; cmd[j] was set at t_j and held for 10 ms.
      const double x = cmd[k - static_cast<size_t>(d)], y = run.truths[k].gamma_dot;
      sxy += x * y;
      sxx += x * x;
      syy += y * y;
    }
    const double res = syy - sxy * sxy / sxx;
    if (res < best) {
      best = res;
      k_best = sxy / sxx;
      d_best = 0.01 * d;
    }
  }
  for (size_t k = 1000; k < run.truths.size(); ++k) k_true += run.truths[k].K_eff;
  k_true /= static_cast<double>(run.truths.size() - 1000);
  const double td = run.truths.back().t_d_eff;
  EXPECT_NEAR(k_best / k_true, 1.0, 0.05) << k_best << " vs " << k_true;
  // The turn-rate terms that (3a) lacks (gravity, apparent-wind direction) correlate with
  // the steering and lengthen the fitted delay by up to ~0.1 s (docs/kite-model.md).
  EXPECT_GE(d_best, td - 0.02);
  EXPECT_LE(d_best, td + 0.15);
  std::printf("eq. (3a) fit: K %.3f (mean K_eff %.3f), t_d %.2f s (t_d_eff %.3f s)\n", k_best,
              k_true, d_best, td);
}

TEST(WindField, ShearGustsTurbulence) {
  WindSettings w;
  w.shear.model = "power";
  WindField f(w, 7);
  EXPECT_NEAR(f.shear_factor(w.shear.reference_height_m), 1.0, 1e-12);
  EXPECT_NEAR(f.shear_factor(2 * w.shear.reference_height_m), std::pow(2.0, w.shear.exponent),
              1e-12);
  w.shear.model = "log";
  WindField g(w, 7);
  EXPECT_NEAR(g.shear_factor(w.shear.reference_height_m), 1.0, 1e-12);
  EXPECT_GT(g.shear_factor(100.0), 1.2);

  w.shear.model = "none";
  w.gusts.enabled = true;
  w.gusts.mean_interval_s = 5.0;
  WindField h(w, 3);
  double max_dev = 0.0;
  for (int k = 0; k < 120000; ++k) {
    const double t = k * 1e-3;
    h.advance_to(t, 1e-3);
    max_dev = std::max(max_dev, std::abs(h.at(t, 50.0).x() - w.speed_mps));
  }
  EXPECT_GT(max_dev, 0.5 * w.gusts.amplitude_mps * 0.5);
  EXPECT_LE(max_dev, w.gusts.amplitude_mps + 1e-12);
}

std::string scenario(const char* name) {
  return std::string(KITE_SOURCE_DIR) + "/config/scenarios/" + name;
}

TEST(Scenarios, EveryFileBindsOneToOneAndValidates) {
  for (const char* name : {"paper_reelout.yaml", "constant_line.yaml", "gusty.yaml"}) {
    SimSettings s;
    int keys = 0;
    EXPECT_EQ(testing::load_scenario(scenario(name), &s, &keys), "") << name;
    EXPECT_EQ(s.validate(), "") << name;
    EXPECT_GT(keys, 10) << name;
  }
  SimSettings bad;
  const std::string path = std::string(KITE_BINARY_DIR) + "/sim_bad_scenario.yaml";
  {
    std::FILE* f = std::fopen(path.c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fputs("sim:\n  wind:\n    speed_mps: 10\n    sped_mps: 3\n", f);
    std::fclose(f);
  }
  EXPECT_NE(testing::load_scenario(path, &bad).find("sim.wind.sped_mps"), std::string::npos);
}

TEST(Scenarios, PaperScenarioIsTheDefaultsWrittenOut) {
  SimSettings s;
  int keys = 0;
  ASSERT_EQ(testing::load_scenario(scenario("paper_reelout.yaml"), &s, &keys), "");
  const auto file = testing::to_text(s), defaults = testing::to_text(SimSettings{});
  EXPECT_EQ(keys, static_cast<int>(defaults.size()));  // every key written out
  for (const auto& kv : defaults) EXPECT_EQ(file.at(kv.first), kv.second) << kv.first;
}

TEST(Scenarios, PaperReelOutWithTheTestPilot) {
  // The winch law is tuned so that figure-eight flight reels out 124 m -> ~216 m in 300 s.
  SimSettings s;
  ASSERT_EQ(testing::load_scenario(scenario("paper_reelout.yaml"), &s), "");
  KitePlant plant(s);
  testing::FigureEightPilot pilot;
  for (int k = 0; k < 30000; ++k) {
    const Truth tr = plant.truth();
    ASSERT_FALSE(tr.crashed) << "at " << tr.t_s();
    plant.set_command(pilot.command(tr.theta_rad, tr.phi_rad, tr.gamma_rad));
    plant.step(0.01);
  }
  const Truth end = plant.truth();
  EXPECT_NEAR(end.r_m, 216.0, 15.0);
  EXPECT_NEAR(end.t_d_eff, 0.61, 0.03);
}

}  // namespace
}  // namespace kite::sim
