// Every IDL <-> cascade conversion of svc_common/convert.hpp round-trips: cascade message ->
// kite_msgs -> cascade message gives back every field the IDL carries, including sequences
// at the cascade's full capacity (the delay prediction of a 2 s dead time: 201 points).
#include "svc_common/convert.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace kite::svc {
namespace {

cascade::Header header(std::uint64_t k) { return {1765700000123456789ull + k, 4000000000ull + k}; }

void expect_header(const cascade::Header& a, const cascade::Header& b) {
  EXPECT_EQ(a.stamp_ns, b.stamp_ns);
  EXPECT_EQ(a.seq, b.seq);
}

TEST(Convert, Measurement) {
  cascade::MeasurementMsg in;
  in.header = header(1);
  in.frame_seq = 77;
  in.theta = 0.61;
  in.phi = -0.33;
  in.r = 101.5;
  in.line_force = 2500.25;
  in.reel_speed = -1.25;
  in.phi_valid = false;
  in.reel_speed_valid = false;
  kite_msgs::Measurement idl;
  to_idl(in, &idl);
  cascade::MeasurementMsg out;
  to_msg(idl, &out);
  expect_header(in.header, out.header);
  EXPECT_EQ(out.frame_seq, in.frame_seq);
  EXPECT_EQ(out.theta, in.theta);
  EXPECT_EQ(out.phi, in.phi);
  EXPECT_EQ(out.r, in.r);
  EXPECT_EQ(out.line_force, in.line_force);
  EXPECT_EQ(out.reel_speed, in.reel_speed);
  EXPECT_EQ(out.theta_valid, true);
  EXPECT_EQ(out.phi_valid, false);
  EXPECT_EQ(out.r_valid, true);
  EXPECT_EQ(out.line_force_valid, true);
  EXPECT_EQ(out.reel_speed_valid, false);
}

TEST(Convert, KiteState) {
  cascade::KiteStateMsg in;
  in.header = header(2);
  in.theta = 0.5;
  in.phi = 0.25;
  in.r = 120.0;
  in.theta_dot = 0.125;
  in.phi_dot = -0.5;
  in.r_dot = 1.5;
  in.gamma = -2.75;
  in.v_theta_phi = 30.5;
  in.quality = 0.75F;
  in.status = cascade::kEstimateDegraded;
  kite_msgs::KiteState idl;
  to_idl(in, &idl);
  cascade::KiteStateMsg out;
  to_msg(idl, &out);
  expect_header(in.header, out.header);
  EXPECT_EQ(out.theta, in.theta);
  EXPECT_EQ(out.phi, in.phi);
  EXPECT_EQ(out.r, in.r);
  EXPECT_EQ(out.theta_dot, in.theta_dot);
  EXPECT_EQ(out.phi_dot, in.phi_dot);
  EXPECT_EQ(out.r_dot, in.r_dot);
  EXPECT_EQ(out.gamma, in.gamma);
  EXPECT_EQ(out.v_theta_phi, in.v_theta_phi);
  EXPECT_EQ(out.quality, in.quality);
  EXPECT_EQ(out.status, in.status);
}

TEST(Convert, ModelParametersAndTrackingLimits) {
  cascade::ModelParametersMsg in;
  in.header = header(3);
  in.params.K = 0.2;
  in.params.t_d = 1.25;
  in.params.v = 25.5;
  in.params.r = 150.0;
  in.quality = 0.5F;
  in.update_count = 9;
  in.valid = true;
  kite_msgs::ModelParameters idl;
  to_idl(in, &idl);
  cascade::ModelParametersMsg out;
  to_msg(idl, &out);
  expect_header(in.header, out.header);
  EXPECT_EQ(out.params.K, in.params.K);
  EXPECT_EQ(out.params.t_d, in.params.t_d);
  EXPECT_EQ(out.params.v, in.params.v);
  EXPECT_EQ(out.params.r, in.params.r);
  EXPECT_EQ(out.quality, in.quality);
  EXPECT_EQ(out.update_count, in.update_count);
  EXPECT_EQ(out.valid, in.valid);

  cascade::TrackingLimitsMsg li;
  li.header = header(4);
  li.c0 = 0.375;
  li.l_r = 1.5;
  li.l_m = 1.25;
  li.b_e = 0.0625;
  li.delta_k_rel = 0.3;
  li.delta_t_d_rel = 0.2;
  li.robust_stability_margin = 0.125;
  li.robust_performance_margin = 0.0625;
  li.l_r_robust = 1.5;  // the IDL carries l_r only: l_r_robust comes back as l_r
  li.valid = true;
  kite_msgs::TrackingLimits lidl;
  to_idl(li, &lidl);
  cascade::TrackingLimitsMsg lo;
  to_msg(lidl, &lo);
  expect_header(li.header, lo.header);
  EXPECT_EQ(lo.c0, li.c0);
  EXPECT_EQ(lo.l_r, li.l_r);
  EXPECT_EQ(lo.l_m, li.l_m);
  EXPECT_EQ(lo.b_e, li.b_e);
  EXPECT_EQ(lo.delta_k_rel, li.delta_k_rel);
  EXPECT_EQ(lo.delta_t_d_rel, li.delta_t_d_rel);
  EXPECT_EQ(lo.robust_stability_margin, li.robust_stability_margin);
  EXPECT_EQ(lo.robust_performance_margin, li.robust_performance_margin);
  EXPECT_EQ(lo.l_r_robust, li.l_r_robust);
  EXPECT_EQ(lo.valid, li.valid);
}

planner::ReferencePath path(int n) {
  planner::ReferencePath p;
  p.ts = 0.02;
  p.omega = 2.0 * M_PI / (n * p.ts);
  p.params = {0.2, 1.0, 25.0, 150.0};
  for (int i = 0; i < n; ++i) {
    p.xi.emplace_back(0.5 + 0.001 * i, -0.4 + 0.002 * i);
    p.gamma.push_back(-1.0 + 0.01 * i);
  }
  return p;
}

TEST(Convert, ReferencePath) {
  cascade::ReferencePathMsg in;
  in.header = header(5);
  in.path_id = 3;
  in.version = 4;
  in.path = path(static_cast<int>(dds::kMaxPathPoints));
  kite_msgs::ReferencePath idl;
  to_idl(in, &idl);
  cascade::ReferencePathMsg out;
  to_msg(idl, &out);
  expect_header(in.header, out.header);
  EXPECT_EQ(out.path_id, in.path_id);
  EXPECT_EQ(out.version, in.version);
  EXPECT_EQ(out.path.ts, in.path.ts);
  EXPECT_EQ(out.path.omega, in.path.omega);
  EXPECT_EQ(out.path.params.K, in.path.params.K);
  EXPECT_EQ(out.path.params.t_d, in.path.params.t_d);
  EXPECT_EQ(out.path.params.v, in.path.params.v);
  EXPECT_EQ(out.path.params.r, in.path.params.r);
  ASSERT_EQ(out.path.xi.size(), in.path.xi.size());
  for (std::size_t i = 0; i < in.path.xi.size(); ++i) {
    EXPECT_EQ(out.path.xi[i], in.path.xi[i]);
    EXPECT_EQ(out.path.gamma[i], in.path.gamma[i]);
  }
}

// The whole capacity of every sequence: 2 s of dead time at 10 ms (201 points, more than
// the 128 the IDL allowed before issue 17) and the horizon's H + 1 points at H = 128.
TEST(Convert, HeadingCommandAtFullCapacity) {
  const planner::ReferencePath p = path(300);
  cascade::HeadingCommandMsg in;
  in.header = header(6);
  in.gamma_cmd = 0.75;
  in.reference_index = 290;  // the plan wraps around the path's end
  in.path_version = 8;
  for (int i = 0; i < in.delay_prediction.capacity(); ++i) {
    in.delay_prediction.push_back(model::Vec2(0.3 + 1e-3 * i, -0.2 + 1e-3 * i));
  }
  for (int i = 0; i < in.predicted_trajectory.capacity(); ++i) {
    in.predicted_trajectory.push_back(model::Vec2(0.4 - 1e-3 * i, 0.1 + 1e-3 * i));
  }
  for (int i = 0; i < in.plan.capacity(); ++i) {
    in.plan.push_back(0.5 - 0.01 * i);
    in.plan_rate.push_back(0.25 + 0.5 * i);
  }
  in.solver.status = cascade::kSolverMaxIterations;
  in.solver.iterations = 12;
  in.solver.primal_residual = 1e-7;
  in.solver.dual_residual = 2e-7;
  in.solver.duality_gap = 3e-9;
  in.solver.cost = 4.5;
  in.solver.solve_time_us = 321;
  in.valid = true;
  kite_msgs::HeadingCommand idl;
  reserve_bounds(idl);
  to_idl(in, &p, &idl);
  cascade::HeadingCommandMsg out;
  to_msg(idl, &p, p.ts, &out);
  expect_header(in.header, out.header);
  EXPECT_EQ(out.gamma_cmd, in.gamma_cmd);
  EXPECT_EQ(out.reference_index, in.reference_index);
  EXPECT_EQ(out.path_version, in.path_version);
  ASSERT_EQ(out.delay_prediction.size(), in.delay_prediction.size());
  for (int i = 0; i < in.delay_prediction.size(); ++i) {
    EXPECT_EQ(out.delay_prediction[i], in.delay_prediction[i]) << i;
  }
  ASSERT_EQ(out.predicted_trajectory.size(), in.predicted_trajectory.size());
  for (int i = 0; i < in.predicted_trajectory.size(); ++i) {
    EXPECT_EQ(out.predicted_trajectory[i], in.predicted_trajectory[i]) << i;
  }
  ASSERT_EQ(out.plan.size(), in.plan.size());
  for (int i = 0; i < in.plan.size(); ++i) {
    EXPECT_NEAR(out.plan[i], in.plan[i], 1e-15) << i;            // minus, then plus gamma*_{l+i}
    EXPECT_NEAR(out.plan_rate[i], in.plan_rate[i], 1e-12) << i;  // x Ts, then / Ts
  }
  EXPECT_EQ(out.solver.status, in.solver.status);
  EXPECT_EQ(out.solver.iterations, in.solver.iterations);
  EXPECT_EQ(out.solver.primal_residual, in.solver.primal_residual);
  EXPECT_EQ(out.solver.dual_residual, in.solver.dual_residual);
  EXPECT_EQ(out.solver.duality_gap, in.solver.duality_gap);
  EXPECT_EQ(out.solver.cost, in.solver.cost);
  EXPECT_EQ(out.solver.solve_time_us, in.solver.solve_time_us);
  EXPECT_TRUE(out.valid);
}

TEST(Convert, SteeringCommandAndHoldPlan) {
  cascade::SteeringCommandMsg in;
  in.header = header(7);
  in.delta = -0.0625;
  in.mode = cascade::kSteeringFallback;
  in.gamma_cmd = 0.5;
  in.gamma_predicted = 0.4375;
  kite_msgs::SteeringCommand idl;
  to_idl(in, &idl);
  cascade::SteeringCommandMsg out;
  to_msg(idl, &out);
  expect_header(in.header, out.header);
  EXPECT_EQ(out.delta, in.delta);
  EXPECT_EQ(out.mode, in.mode);
  EXPECT_EQ(out.gamma_cmd, in.gamma_cmd);
  EXPECT_EQ(out.gamma_predicted, in.gamma_predicted);

  tracking::HoldPlan hp;
  hp.points = tracking::kHoldPlanPoints;
  for (int i = 0; i < hp.points; ++i) hp.delta[static_cast<std::size_t>(i)] = 0.001 * i;
  hp.gamma_start = 0.25;
  hp.gamma_end = -0.5;
  kite_msgs::Header h;
  h.stamp_ns(123);
  h.seq(456);
  kite_msgs::HoldPlan hidl;
  reserve_bounds(hidl);
  to_idl(hp, h, &hidl);
  EXPECT_EQ(hidl.header().stamp_ns(), 123u);
  EXPECT_EQ(hidl.period(), hp.period_s);
  ASSERT_EQ(hidl.delta().size(), static_cast<std::size_t>(hp.points));
  for (int i = 0; i < hp.points; ++i) {
    EXPECT_EQ(hidl.delta()[static_cast<std::size_t>(i)], hp.delta[static_cast<std::size_t>(i)]);
  }
  EXPECT_EQ(hidl.gamma_start(), hp.gamma_start);
  EXPECT_EQ(hidl.gamma_end(), hp.gamma_end);
}

}  // namespace
}  // namespace kite::svc
