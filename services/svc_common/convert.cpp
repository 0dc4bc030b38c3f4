#include "svc_common/convert.hpp"

#include <algorithm>

namespace kite::svc {

// The cascade's enumerations are the IDL's constants, value for value.
static_assert(cascade::kEstimateInitializing == kite_msgs::ESTIMATE_INITIALIZING);
static_assert(cascade::kEstimateOk == kite_msgs::ESTIMATE_OK);
static_assert(cascade::kEstimateDegraded == kite_msgs::ESTIMATE_DEGRADED);
static_assert(cascade::kEstimateInvalid == kite_msgs::ESTIMATE_INVALID);
static_assert(cascade::kSolverOptimal == kite_msgs::SOLVER_OPTIMAL);
static_assert(cascade::kSolverMaxIterations == kite_msgs::SOLVER_MAX_ITERATIONS);
static_assert(cascade::kSolverInfeasible == kite_msgs::SOLVER_INFEASIBLE);
static_assert(cascade::kSolverNumericalError == kite_msgs::SOLVER_NUMERICAL_ERROR);
static_assert(cascade::kSolverNotRun == kite_msgs::SOLVER_NOT_RUN);
static_assert(cascade::kSteeringNormal == kite_msgs::STEERING_NORMAL);
static_assert(cascade::kSteeringFallback == kite_msgs::STEERING_FALLBACK);
static_assert(cascade::kSteeringFault == kite_msgs::STEERING_FAULT);
static_assert(cascade::kSteeringStarting == kite_msgs::STEERING_STARTING);
// Every capacity of a cascade message fits its IDL sequence (dds/messages.hpp bounds, which
// dds_roundtrip_test checks against idl/*.idl): nothing is cut in to_idl().
static_assert(mpc::kMaxDelaySteps + 1 <= static_cast<int>(dds::kMaxDelayPrediction));
static_assert(mpc::kMaxHorizon + 1 <= static_cast<int>(dds::kMaxPredictedTrajectory));
static_assert(mpc::kMaxHorizon <= static_cast<int>(dds::kMaxHorizon));
static_assert(static_cast<std::size_t>(tracking::kHoldPlanPoints) <= dds::kMaxHoldPlanPoints);

void reserve_bounds(kite_msgs::HeadingCommand& m) {
  m.delay_prediction().reserve(dds::kMaxDelayPrediction);
  m.predicted_trajectory().reserve(dds::kMaxPredictedTrajectory);
  m.u_opt().reserve(dds::kMaxHorizon);
  m.du_opt().reserve(dds::kMaxHorizon);
}
void reserve_bounds(kite_msgs::ReferencePath& m) { m.points().reserve(dds::kMaxPathPoints); }
void reserve_bounds(kite_msgs::HoldPlan& m) { m.delta().reserve(dds::kMaxHoldPlanPoints); }

void to_msg(const kite_msgs::Header& in, cascade::Header* out) {
  out->stamp_ns = in.stamp_ns();
  out->seq = in.seq();
}
void to_idl(const cascade::Header& in, kite_msgs::Header* out) {
  out->stamp_ns(in.stamp_ns);
  out->seq(in.seq);
}

void to_msg(const kite_msgs::Measurement& in, cascade::MeasurementMsg* out) {
  to_msg(in.header(), &out->header);
  out->frame_seq = in.frame_seq();
  out->theta = in.theta();
  out->phi = in.phi();
  out->r = in.r();
  out->line_force = in.line_force();
  out->reel_speed = in.reel_speed();
  out->theta_valid = in.theta_valid();
  out->phi_valid = in.phi_valid();
  out->r_valid = in.r_valid();
  out->line_force_valid = in.line_force_valid();
  out->reel_speed_valid = in.reel_speed_valid();
}
void to_idl(const cascade::MeasurementMsg& in, kite_msgs::Measurement* out) {
  to_idl(in.header, &out->header());
  out->frame_seq(in.frame_seq);
  out->theta(in.theta);
  out->phi(in.phi);
  out->r(in.r);
  out->line_force(in.line_force);
  out->reel_speed(in.reel_speed);
  out->theta_valid(in.theta_valid);
  out->phi_valid(in.phi_valid);
  out->r_valid(in.r_valid);
  out->line_force_valid(in.line_force_valid);
  out->reel_speed_valid(in.reel_speed_valid);
}

void to_msg(const kite_msgs::KiteState& in, cascade::KiteStateMsg* out) {
  to_msg(in.header(), &out->header);
  out->theta = in.theta();
  out->phi = in.phi();
  out->r = in.r();
  out->theta_dot = in.theta_dot();
  out->phi_dot = in.phi_dot();
  out->r_dot = in.r_dot();
  out->gamma = in.gamma();
  out->v_theta_phi = in.v_theta_phi();
  out->quality = in.quality();
  out->status = in.status();
}
void to_idl(const cascade::KiteStateMsg& in, kite_msgs::KiteState* out) {
  to_idl(in.header, &out->header());
  out->theta(in.theta);
  out->phi(in.phi);
  out->r(in.r);
  out->theta_dot(in.theta_dot);
  out->phi_dot(in.phi_dot);
  out->r_dot(in.r_dot);
  out->gamma(in.gamma);
  out->v_theta_phi(in.v_theta_phi);
  out->quality(in.quality);
  out->status(in.status);
}

void to_msg(const kite_msgs::ModelParameters& in, cascade::ModelParametersMsg* out) {
  to_msg(in.header(), &out->header);
  out->params.K = in.params().K();
  out->params.t_d = in.params().t_d();
  out->params.v = in.params().v();
  out->params.r = in.params().r();
  out->quality = in.quality();
  out->update_count = in.update_count();
  out->valid = in.valid();
}
void to_idl(const cascade::ModelParametersMsg& in, kite_msgs::ModelParameters* out) {
  to_idl(in.header, &out->header());
  out->params().K(in.params.K);
  out->params().t_d(in.params.t_d);
  out->params().v(in.params.v);
  out->params().r(in.params.r);
  out->quality(in.quality);
  out->update_count(in.update_count);
  out->valid(in.valid);
}

void to_msg(const kite_msgs::TrackingLimits& in, cascade::TrackingLimitsMsg* out) {
  to_msg(in.header(), &out->header);
  out->c0 = in.c0();
  out->l_r = in.l_r();
  out->l_m = in.l_m();
  out->b_e = in.b_e();
  out->delta_k_rel = in.delta_k_rel();
  out->delta_t_d_rel = in.delta_t_d_rel();
  out->robust_stability_margin = in.robust_stability_margin();
  out->robust_performance_margin = in.robust_performance_margin();
  out->l_r_robust = in.l_r();
  out->valid = in.valid();
}
void to_idl(const cascade::TrackingLimitsMsg& in, kite_msgs::TrackingLimits* out) {
  to_idl(in.header, &out->header());
  out->c0(in.c0);
  out->l_r(in.l_r);
  out->l_m(in.l_m);
  out->b_e(in.b_e);
  out->delta_k_rel(in.delta_k_rel);
  out->delta_t_d_rel(in.delta_t_d_rel);
  out->robust_stability_margin(in.robust_stability_margin);
  out->robust_performance_margin(in.robust_performance_margin);
  out->valid(in.valid);
}

void to_msg(const kite_msgs::ReferencePath& in, cascade::ReferencePathMsg* out) {
  to_msg(in.header(), &out->header);
  out->path_id = in.path_id();
  out->version = in.version();
  out->path.ts = in.ts();
  out->path.omega = in.omega();
  out->path.params.K = in.params().K();
  out->path.params.t_d = in.params().t_d();
  out->path.params.v = in.params().v();
  out->path.params.r = in.params().r();
  out->path.xi.resize(in.points().size());
  out->path.gamma.resize(in.points().size());
  for (std::size_t i = 0; i < in.points().size(); ++i) {
    const auto& p = in.points()[i];
    out->path.xi[i] = model::Vec2(p.theta(), p.phi());
    out->path.gamma[i] = p.gamma();
  }
}
void to_idl(const cascade::ReferencePathMsg& in, kite_msgs::ReferencePath* out) {
  to_idl(in.header, &out->header());
  out->path_id(in.path_id);
  out->version(in.version);
  out->ts(in.path.ts);
  out->omega(in.path.omega);
  out->params().K(in.path.params.K);
  out->params().t_d(in.path.params.t_d);
  out->params().v(in.path.params.v);
  out->params().r(in.path.params.r);
  const std::size_t n = std::min<std::size_t>(in.path.xi.size(), dds::kMaxPathPoints);
  out->points().resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    auto& p = out->points()[i];
    p.theta(in.path.xi[i].x());
    p.phi(in.path.xi[i].y());
    p.gamma(in.path.gamma[i]);
  }
}

namespace {
double reference_heading(const planner::ReferencePath* path, std::uint32_t l, int i) {
  if (path == nullptr || path->size() == 0) return 0.0;
  return path->gamma[static_cast<std::size_t>(path->wrap(static_cast<int>(l) + i))];
}
}  // namespace

void to_idl(const cascade::HeadingCommandMsg& in, const planner::ReferencePath* path,
            kite_msgs::HeadingCommand* out) {
  to_idl(in.header, &out->header());
  out->gamma_cmd(in.gamma_cmd);
  out->reference_index(in.reference_index);
  out->path_version(in.path_version);
  auto& dp = out->delay_prediction();
  dp.resize(static_cast<std::size_t>(in.delay_prediction.size()));
  for (std::size_t i = 0; i < dp.size(); ++i) {
    dp[i].theta(in.delay_prediction[static_cast<int>(i)].x());
    dp[i].phi(in.delay_prediction[static_cast<int>(i)].y());
  }
  auto& pt = out->predicted_trajectory();
  pt.resize(static_cast<std::size_t>(in.predicted_trajectory.size()));
  for (std::size_t i = 0; i < pt.size(); ++i) {
    pt[i].theta(in.predicted_trajectory[static_cast<int>(i)].x());
    pt[i].phi(in.predicted_trajectory[static_cast<int>(i)].y());
  }
  auto& u = out->u_opt();
  u.resize(static_cast<std::size_t>(in.plan.size()));
  for (int i = 0; i < in.plan.size(); ++i) {
    u[static_cast<std::size_t>(i)] = in.plan[i] - reference_heading(path, in.reference_index, i);
  }
  auto& du = out->du_opt();
  du.resize(static_cast<std::size_t>(in.plan_rate.size()));
  const double ts = path != nullptr ? path->ts : 0.01;
  for (int i = 0; i < in.plan_rate.size(); ++i)
    du[static_cast<std::size_t>(i)] = in.plan_rate[i] * ts;
  auto& s = out->solver();
  s.status(in.solver.status);
  s.iterations(in.solver.iterations);
  s.primal_residual(in.solver.primal_residual);
  s.dual_residual(in.solver.dual_residual);
  s.duality_gap(in.solver.duality_gap);
  s.cost(in.solver.cost);
  s.solve_time_us(in.solver.solve_time_us);
}

void to_msg(const kite_msgs::HeadingCommand& in, const planner::ReferencePath* path, double ts,
            cascade::HeadingCommandMsg* out) {
  to_msg(in.header(), &out->header);
  out->gamma_cmd = in.gamma_cmd();
  out->reference_index = in.reference_index();
  out->path_version = in.path_version();
  out->delay_prediction.clear();
  for (const auto& p : in.delay_prediction())
    out->delay_prediction.push_back(model::Vec2(p.theta(), p.phi()));
  out->predicted_trajectory.clear();
  for (const auto& p : in.predicted_trajectory()) {
    out->predicted_trajectory.push_back(model::Vec2(p.theta(), p.phi()));
  }
  out->plan.clear();
  for (std::size_t i = 0; i < in.u_opt().size(); ++i) {
    out->plan.push_back(in.u_opt()[i] +
                        reference_heading(path, in.reference_index(), static_cast<int>(i)));
  }
  out->plan_rate.clear();
  for (double d : in.du_opt()) out->plan_rate.push_back(d / ts);
  out->solver.status = in.solver().status();
  out->solver.iterations = in.solver().iterations();
  out->solver.primal_residual = in.solver().primal_residual();
  out->solver.dual_residual = in.solver().dual_residual();
  out->solver.duality_gap = in.solver().duality_gap();
  out->solver.cost = in.solver().cost();
  out->solver.solve_time_us = in.solver().solve_time_us();
  out->valid = in.solver().status() != kite_msgs::SOLVER_NOT_RUN;
}

void to_msg(const kite_msgs::SteeringCommand& in, cascade::SteeringCommandMsg* out) {
  to_msg(in.header(), &out->header);
  out->delta = in.delta();
  out->mode = in.mode();
  out->gamma_cmd = in.gamma_cmd();
  out->gamma_predicted = in.gamma_predicted();
}
void to_idl(const cascade::SteeringCommandMsg& in, kite_msgs::SteeringCommand* out) {
  to_idl(in.header, &out->header());
  out->delta(in.delta);
  out->mode(in.mode);
  out->gamma_cmd(in.gamma_cmd);
  out->gamma_predicted(in.gamma_predicted);
}

void to_idl(const tracking::HoldPlan& in, const kite_msgs::Header& header,
            kite_msgs::HoldPlan* out) {
  out->header(header);
  out->period(in.period_s);
  const int n = std::min<int>(in.points, static_cast<int>(dds::kMaxHoldPlanPoints));
  out->delta().assign(in.delta.begin(), in.delta.begin() + std::max(n, 0));
  out->gamma_start(in.gamma_start);
  out->gamma_end(in.gamma_end);
}

void to_idl(const sim::Truth& in, uint64_t stamp_ns, uint64_t seq, kite_msgs::SimTruth* out) {
  out->header().stamp_ns(stamp_ns);
  out->header().seq(seq);
  out->sim_time(in.t_s());
  out->theta(in.theta_rad);
  out->phi(in.phi_rad);
  out->r(in.r_m);
  out->gamma(in.gamma_rad);
  out->v(in.v_theta_phi);
  out->p_GK_G_x(in.p_GK_G.x());
  out->p_GK_G_y(in.p_GK_G.y());
  out->p_GK_G_z(in.p_GK_G.z());
  out->k_effective(in.K_eff);
  out->t_d_effective(in.t_d_eff);
  out->tether_force(in.tether_force_n);
  out->delta_applied(in.delta_applied_m);
}

}  // namespace kite::svc
