#include "cascade/planner_core.hpp"

#include "cascade/input_checks.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace kite::cascade {

PlannerCore::PlannerCore(const planner::PlannerSettings& planner,
                         const robust::RobustSettings& robust, const robust::GridSettings& grid,
                         const CascadeSettings& cascade)
    : planner_(planner), robust_(robust), grid_(grid), cascade_(cascade) {}

void PlannerCore::update_limits(const model::ModelParams& p, bool cautious) {
  TrackingLimitsMsg lim;
  bool ok = false;
  limits_error_.clear();
  robust::RobustSettings rs = robust_;
  rs.K = p.K;
  rs.t_d = p.t_d;
  if (cautious) {
    // Cautious start: the uncertainty is the whole plausible range around its middle.
    const CautiousModel m = cautious_model(cascade_);
    rs.dK_rel = m.dK_rel;
    rs.dtd_rel = m.dtd_rel;
  }
  lim.l_m = rs.l_m;
  lim.b_e = rs.b_e;
  lim.delta_k_rel = rs.dK_rel;
  lim.delta_t_d_rel = rs.dtd_rel;
  if (cascade_.c0_policy == C0Policy::kMaximiseLr) {
    const robust::GainChoice g = robust::c0_maximising_lr(rs, grid_);
    if (g.ok) {
      rs.C0 = g.C0;
      lim.c0 = g.C0;
      lim.l_r = g.l_r;
      lim.c0_max_robust_stability = g.C0_max_rs;
      ok = true;
    } else {
      limits_error_ = "C0 maximising l_r: " + g.error;
    }
  } else {
    const robust::SearchResult c = robust::c0_max_robust_stability(rs, grid_);
    if (c.ok) {
      rs.C0 = cascade_.c0_margin * c.value;
      const robust::SearchResult l = robust::lr_max_sufficient(rs, grid_);
      if (l.ok) {
        lim.c0 = rs.C0;
        lim.l_r = l.value;
        lim.c0_max_robust_stability = c.value;
        ok = true;
      } else {
        limits_error_ = "l_r of (9): " + l.error;
      }
    } else {
      limits_error_ = "C0 with robust stability: " + c.error;
    }
  }
  if (ok) {
    lim.l_r = std::min(lim.l_r, cascade_.l_r_max);
    lim.robust_stability_margin = 1.0 - robust::peak_robust_stability(rs, grid_).value;
    lim.robust_performance_margin = 1.0 - robust::peak_sufficient(rs, lim.l_r, grid_).value;
    if (!(lim.l_r >= cascade_.l_r_min)) {
      limits_error_ = "l_r below l_r_min";
      ok = false;
    }
  }
  lim.l_r_robust = lim.l_r;
  if (!cascade_.rate_bound && ok) lim.l_r = 1e3;
  lim.valid = ok;
  have_limits_ = true;
  limits_cautious_ = cautious;
  limits_K_ = p.K;
  limits_t_d_ = p.t_d;
  limits_cache_ = lim;
}

const PlannerOutput& PlannerCore::step(const ModelParametersMsg& params, std::uint64_t rx_ns) {
  out_.limits_updated = false;
  out_.path_updated = false;
  out_.error.clear();
  const bool checked = params.update_count != 0 || params.header.stamp_ns != 0;
  if (checked) {
    const guard::Verdict v = guard_.check(params.header.stamp_ns, params.header.seq, rx_ns);
    if (!guard::accepted(v)) {
      out_.error = std::string("model/parameters rejected: ") +
                   (v == guard::Verdict::kFuture  ? "stamp ahead of the stream"
                    : v == guard::Verdict::kStale ? "stale stamp"
                                                  : "sequence jump");
      return out_;
    }
  }
  if (auto e = model_params_error(params.params); !e.empty()) {
    const model::ModelParams& q = params.params;
    const bool finite =
        std::isfinite(q.K) && std::isfinite(q.t_d) && std::isfinite(q.v) && std::isfinite(q.r);
    const auto r = finite ? guard::Reason::kOutOfRange : guard::Reason::kNonFinite;
    if (checked) {
      guard_.reject_last(r);
    } else {
      guard_.count(r);
    }
    out_.error = "model/parameters rejected: " + e;
    return out_;
  }
  const model::ModelParams& p = params.params;

  // 1. Tracking limits (section 2.2): C0 and l_r. They depend on K and t_d only (the rest of
  // the robust settings is fixed): an update that carries the K, t_d of the previous one (a
  // rejected fit still updates v, r) reuses its limits instead of repeating the bisections.
  const bool cautious = cascade_.cautious_start && !params.valid;
  if (!have_limits_ || p.K != limits_K_ || p.t_d != limits_t_d_ || cautious != limits_cautious_) {
    update_limits(p, cautious);
  }
  TrackingLimitsMsg lim = limits_cache_;
  lim.header = params.header;
  out_.error = limits_error_;
  const bool ok = lim.valid;
  if (!ok) return out_;
  out_.limits = lim;
  out_.limits_updated = true;

  // 2. Reference path for the rate bound left to the path (section 2.1).
  const double path_lr = cascade_.rate_bound ? cascade_.path_rate_fraction * lim.l_r
                                             : std::numeric_limits<double>::infinity();
  planner::PlannerSettings ps = planner_;
  const double vr = p.v / p.r;
  if (cascade_.path_width_rad > 0.0) {
    if (have_plan_ && last_width_ > 0.0 && last_vr_ > 0.0) {
      ps.omega = last_omega_ * (vr / last_vr_) * (last_width_ / cascade_.path_width_rad);
    } else {
      const planner::OmegaChoice w =
          planner::omega_for_width(ps, p, cascade_.path_width_rad, &shapes_);
      if (w.ok) ps.omega = w.omega;
    }
  }
  planner::PlanResult plan = planner::plan_adaptive(ps, p, path_lr, &shapes_);
  // A path below planner.theta_min (a large eight: small l_r, as in the cautious start, or a
  // short line) is lifted: theta_c raised by the shortfall plus path_lift_margin_rad, while it
  // still fits under theta_max (a few passes: the shape depends a little on theta_c).
  for (int pass = 0; pass < 3 && !plan.ok && plan.height > 0.0 && plan.theta_low < ps.theta_min;
       ++pass) {
    const double lift = ps.theta_min + cascade_.path_lift_margin_rad - plan.theta_low;
    if (plan.theta_high + lift > ps.theta_max || ps.theta_c + lift >= ps.theta_max) break;
    ps.theta_c += lift;
    plan = planner::plan_adaptive(ps, p, path_lr, &shapes_);
  }
  if (plan.ok) {
    have_plan_ = true;
    last_omega_ = plan.path.omega;
    last_vr_ = vr;
    last_width_ = plan.width;
  }
  if (!plan.ok) {
    out_.error = "path: " + plan.error;
    return out_;
  }
  out_.path.header = params.header;
  out_.path.path_id = next_id_;
  out_.path.version = next_id_;
  ++next_id_;
  out_.path.path = std::move(plan.path);
  out_.path_updated = true;
  return out_;
}

}  // namespace kite::cascade
