#include "cascade/guidance_core.hpp"

#include <cmath>

namespace kite::cascade {

std::string GuidanceCore::configure(const mpc::MpcSettings& mpc, const CascadeSettings& cascade,
                                    int max_path_points) {
  cascade_ = cascade;
  l_r_ = mpc.l_r;
  l_m_ = mpc.l_m;
  return mpc_.configure(mpc, mpc::kMaxDelaySteps, max_path_points);
}

std::string GuidanceCore::set_path(const ReferencePathMsg& path) {
  std::string e = mpc_.set_reference(path.path, path.path_id);
  if (e.empty()) {
    have_path_ = true;
    path_version_ = path.version;
  }
  return e;
}

std::string GuidanceCore::set_limits(const TrackingLimitsMsg& limits) {
  if (!limits.valid) return "limits not valid";
  std::string e = mpc_.set_limits(limits.l_r, limits.l_m);
  if (e.empty()) {
    l_r_ = limits.l_r;
    l_m_ = limits.l_m;
  }
  return e;
}

std::string GuidanceCore::set_params(const ModelParametersMsg& params) {
  return mpc_.set_params(params.params);
}

void GuidanceCore::applied_command(double gamma_cmd) noexcept {
  if (started_ && std::isfinite(gamma_cmd)) mpc_.replace_last_command(gamma_cmd);
}

const HeadingCommandMsg& GuidanceCore::step(const KiteStateMsg& state) noexcept {
  out_.header = state.header;
  out_.valid = false;
  out_.solver = SolverStatsMsg{};
  out_.delay_prediction.clear();
  out_.predicted_trajectory.clear();
  out_.plan.clear();
  out_.plan_rate.clear();
  if (!state.usable() || !have_path_ || !mpc_.configured()) {
    have_prev_ = false;
    // Hold: the tracking loop treats an invalid command as missing guidance.
    out_.gamma_cmd = started_ ? out_.gamma_cmd : state.gamma;
    return out_;
  }
  if (!started_) {
    mpc_.reset_history(state.gamma);
    started_ = true;
  }
  const double stamp = static_cast<double>(state.header.stamp_ns) * 1e-9;
  const mpc::GuidanceOutput& g = mpc_.step(stamp, model::Vec2(state.theta, state.phi));
  out_.gamma_cmd = g.gamma_cmd;
  const double ts = mpc_.settings().ts;
  const std::uint64_t ts_ns = static_cast<std::uint64_t>(std::llround(ts * 1e9));
  const bool consecutive = have_prev_ && state.header.stamp_ns > prev_stamp_ns_ &&
                           state.header.stamp_ns - prev_stamp_ns_ <= ts_ns + ts_ns / 2;
  if (consecutive && mpc_.settings().constrained && g.status == mpc::GuidanceStatus::kOk) {
    const double step = l_r_ * ts * (1.0 - 1e-9);
    const double d = model::wrap_pi(out_.gamma_cmd - prev_cmd_);
    if (d > step || d < -step) {
      out_.gamma_cmd = model::wrap_pi(prev_cmd_ + (d > 0.0 ? step : -step));
      mpc_.replace_last_command(out_.gamma_cmd);
    }
  }
  out_.reference_index = static_cast<std::uint32_t>(g.ref_index < 0 ? 0 : g.ref_index);
  out_.path_version = path_version_;
  out_.ref_distance = g.ref_distance;
  out_.delay_steps = g.delay_steps;
  for (const auto& x : g.delay_prediction) out_.delay_prediction.push_back(x);
  for (const auto& x : g.mpc_prediction) out_.predicted_trajectory.push_back(x);
  for (double x : g.gamma_sequence) out_.plan.push_back(x);
  for (double x : g.gamma_rate) out_.plan_rate.push_back(x);
  out_.solver.iterations = static_cast<std::uint32_t>(g.qp.iterations);
  out_.solver.primal_residual = g.qp.primal_residual;
  out_.solver.dual_residual = g.qp.dual_residual;
  out_.solver.duality_gap = g.qp.duality_gap;
  out_.solver.cost = g.qp.objective;
  switch (g.status) {
    case mpc::GuidanceStatus::kOk:
      out_.solver.status =
          g.qp.status == qp::QpStatus::kMaxIterations ? kSolverMaxIterations : kSolverOptimal;
      out_.valid = true;
      break;
    case mpc::GuidanceStatus::kSolverFallback:
      out_.solver.status = kSolverNumericalError;
      out_.valid = true;  // a rate-limited command towards the reference: still guidance
      break;
    default:
      out_.solver.status = kSolverNotRun;
      break;
  }
  if (out_.plan.size() == 0) out_.plan.push_back(out_.gamma_cmd);
  out_.plan[0] = out_.gamma_cmd;
  have_prev_ = out_.valid;
  prev_stamp_ns_ = state.header.stamp_ns;
  prev_cmd_ = out_.gamma_cmd;
  return out_;
}

}  // namespace kite::cascade
