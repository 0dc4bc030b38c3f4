#include "cascade/guidance_core.hpp"

#include "cascade/input_checks.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>

namespace kite::cascade {

std::string GuidanceCore::configure(const mpc::MpcSettings& mpc, const CascadeSettings& cascade,
                                    int max_path_points) {
  cascade_ = cascade;
  l_r_ = mpc.l_r;
  l_m_ = mpc.l_m;
  return mpc_.configure(mpc, mpc::kMaxDelaySteps, max_path_points);
}

guard::RejectCounts GuidanceCore::input_counts() const noexcept {
  guard::RejectCounts c = state_guard_.counts();
  c += path_guard_.counts();
  c += limits_guard_.counts();
  c += params_guard_.counts();
  return c;
}

std::string GuidanceCore::admit(guard::InputGuard& g, const Header& h, bool bypass,
                                const std::string& fields, bool finite, std::uint64_t rx_ns) {
  if (!bypass) {
    const guard::Verdict v = g.check(h.stamp_ns, h.seq, rx_ns);
    if (!guard::accepted(v)) {
      return v == guard::Verdict::kFuture  ? "stamp ahead of the stream"
             : v == guard::Verdict::kStale ? "stale stamp"
                                           : "sequence jump";
    }
  }
  if (!fields.empty()) {
    const auto r = finite ? guard::Reason::kOutOfRange : guard::Reason::kNonFinite;
    if (bypass) {
      g.count(r);
    } else {
      g.reject_last(r);
    }
  }
  return fields;
}

std::string GuidanceCore::set_path(const ReferencePathMsg& path, std::uint64_t rx_ns) {
  if (auto e = admit(path_guard_, path.header, path.header.stamp_ns == 0, "", true, rx_ns);
      !e.empty()) {
    return e;
  }
  std::string e = mpc_.set_reference(path.path, path.path_id);
  if (e.empty()) {
    have_path_ = true;
    path_version_ = path.version;
  }
  return e;
}

std::string GuidanceCore::set_limits(const TrackingLimitsMsg& limits, std::uint64_t rx_ns) {
  const bool finite =
      std::isfinite(limits.c0) && std::isfinite(limits.l_r) && std::isfinite(limits.l_m);
  if (auto e = admit(limits_guard_, limits.header, limits.header.stamp_ns == 0,
                     limits_error(limits), finite, rx_ns);
      !e.empty()) {
    return e;
  }
  if (!limits.valid) return "limits not valid";
  std::string e = mpc_.set_limits(limits.l_r, limits.l_m);
  if (e.empty()) {
    l_r_ = limits.l_r;
    l_m_ = limits.l_m;
  }
  return e;
}

std::string GuidanceCore::set_params(const ModelParametersMsg& params, std::uint64_t rx_ns) {
  const model::ModelParams& p = params.params;
  const bool finite =
      std::isfinite(p.K) && std::isfinite(p.t_d) && std::isfinite(p.v) && std::isfinite(p.r);
  const bool initial = params.update_count == 0 && params.header.stamp_ns == 0;
  if (auto e = admit(params_guard_, params.header, initial, model_params_error(p), finite, rx_ns);
      !e.empty()) {
    return e;
  }
  return mpc_.set_params(params.params);
}

void GuidanceCore::tracking_report(const SteeringCommandMsg& steering) noexcept {
  if (!started_) return;  // the history is the fresh one of the first solve
  if (steering.mode == kSteeringNormal) {
    // The tracking loop followed our command (or its plan): our own history is the
    // reference, whichever steering sample arrived first. The first such report of a state
    // we solved arms the fallback reports; those of earlier states are start-up, dropped.
    if (!armed_ && steering.header.seq >= first_seq_) {
      armed_ = true;
      arm_seq_ = steering.header.seq;
      int keep = 0;
      for (int r = 0; r < n_reports_; ++r) {
        if (reports_[r].seq > arm_seq_) {
          reports_[keep++] = reports_[r];
        } else {
          ++reports_dropped_;
        }
      }
      n_reports_ = keep;
    }
    return;
  }
  if (!std::isfinite(steering.gamma_cmd) || (armed_ && steering.header.seq < arm_seq_)) {
    ++reports_dropped_;
    return;
  }
  if (n_reports_ == kMaxReports) {
    for (int i = 1; i < kMaxReports; ++i) reports_[i - 1] = reports_[i];
    --n_reports_;
    ++reports_dropped_;
  }
  reports_[n_reports_++] =
      Report{steering.header.seq, steering.header.stamp_ns, steering.gamma_cmd};
}

void GuidanceCore::owner_command(const Header& header, double gamma_cmd) noexcept {
  SteeringCommandMsg s;
  s.header = header;
  s.gamma_cmd = gamma_cmd;
  s.mode = kSteeringFallback;  // "not this instance's command": replace the history entry
  tracking_report(s);
}

void GuidanceCore::apply_reports(std::uint64_t stamp_ns) noexcept {
  if (n_reports_ == 0 || !armed_) return;  // armed implies a first step
  if (stamp_ns < step_stamp_ns_) {         // time went back: the reports belong to another run
    reports_dropped_ += static_cast<std::uint64_t>(n_reports_);
    n_reports_ = 0;
    return;
  }
  // Elapsed steps since the last MPC step, rounded as the MPC does.
  const double ts = mpc_.settings().ts;
  const double steps =
      (static_cast<double>(stamp_ns) * 1e-9 - static_cast<double>(step_stamp_ns_) * 1e-9) / ts;
  if (!(steps < 1e6)) {
    reports_dropped_ += static_cast<std::uint64_t>(n_reports_);
    n_reports_ = 0;
    return;
  }
  const auto n = static_cast<std::int64_t>(std::lround(steps));
  if (n < 1) return;  // a redo of the last stamp: keep the reports for the next step
  // The history of this step, oldest to newest, is the entries of the states
  // seq_p + j, j = n - kHistoryLen .. n - 1 (p = last step; j > 0 are the missed cycles the
  // MPC would fill by repeating gamma_cmd_p).
  const auto ts_ns = static_cast<std::int64_t>(std::llround(ts * 1e9));
  const std::int64_t j_oldest = n - kHistoryLen;
  bool any = false;
  int keep = 0;
  for (int r = 0; r < n_reports_; ++r) {
    const Report& rep = reports_[r];
    const std::int64_t j =
        static_cast<std::int64_t>(rep.seq) - static_cast<std::int64_t>(step_seq_);
    if (j >= n) {  // a state at or after this one: its entry does not exist yet
      reports_[keep++] = rep;
      continue;
    }
    const std::int64_t expect = static_cast<std::int64_t>(step_stamp_ns_) + j * ts_ns;
    const std::int64_t off = static_cast<std::int64_t>(rep.stamp_ns) - expect;
    if (j < j_oldest || off > ts_ns / 2 || off < -ts_ns / 2) {
      ++reports_dropped_;
      continue;
    }
    if (!any) {
      for (int idx = 0; idx < kHistoryLen; ++idx) {
        const std::int64_t jj = j_oldest + idx;
        hist_buf_[static_cast<std::size_t>(idx)] =
            mpc_.history(jj <= 0 ? static_cast<int>(-jj) : 0);
      }
      any = true;
    }
    hist_buf_[static_cast<std::size_t>(j - j_oldest)] = rep.gamma_cmd;
    ++reports_applied_;
  }
  n_reports_ = keep;
  if (any) {
    (void)mpc_.set_history(hist_buf_.data(), kHistoryLen);  // finite by tracking_report()
    prev_cmd_ = model::wrap_pi(hist_buf_[kHistoryLen - 1]);
  }
}

const HeadingCommandMsg& GuidanceCore::step(const KiteStateMsg& state,
                                            std::uint64_t rx_ns) noexcept {
  // Input trust: stamp and sequence, then the fields (state_error allocates only on an error).
  state_rejected_ = true;
  const guard::Verdict v = state_guard_.check(state.header.stamp_ns, state.header.seq, rx_ns);
  if (!guard::accepted(v)) return out_;
  const bool finite = std::isfinite(state.theta) && std::isfinite(state.phi) &&
                      std::isfinite(state.gamma) && std::isfinite(state.r) &&
                      std::isfinite(state.v_theta_phi) && std::isfinite(state.theta_dot) &&
                      std::isfinite(state.phi_dot) && std::isfinite(state.r_dot) &&
                      std::isfinite(state.quality);
  if (!finite) {
    state_guard_.reject_last(guard::Reason::kNonFinite);
    return out_;
  }
  if (!state_error(state).empty()) {
    state_guard_.reject_last(guard::Reason::kOutOfRange);
    return out_;
  }
  state_rejected_ = false;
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
    first_seq_ = state.header.seq;
  }
  apply_reports(state.header.stamp_ns);
  const double stamp = static_cast<double>(state.header.stamp_ns) * 1e-9;
  const mpc::GuidanceOutput& g = mpc_.step(stamp, model::Vec2(state.theta, state.phi));
  step_seq_ = state.header.seq;
  step_stamp_ns_ = state.header.stamp_ns;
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
