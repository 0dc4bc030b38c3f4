#include "cascade/estimator_core.hpp"

#include <cmath>

namespace kite::cascade {

KiteStateMsg to_state_msg(const estimation::KiteStateEstimate& e) {
  KiteStateMsg s;
  s.header.stamp_ns = e.stamp_ns;
  s.header.seq = e.seq;
  s.theta = e.theta;
  s.phi = e.phi;
  s.r = e.r;
  s.theta_dot = e.theta_dot;
  s.phi_dot = e.phi_dot;
  s.r_dot = e.r_dot;
  s.gamma = e.gamma;
  s.v_theta_phi = e.v_theta_phi;
  s.quality = e.quality;
  switch (e.status) {
    case estimation::EstimateStatus::kInitializing:
      s.status = kEstimateInitializing;
      break;
    case estimation::EstimateStatus::kOk:
      s.status = kEstimateOk;
      break;
    case estimation::EstimateStatus::kDegraded:
      s.status = kEstimateDegraded;
      break;
    case estimation::EstimateStatus::kInvalid:
      s.status = kEstimateInvalid;
      break;
  }
  return s;
}

namespace {
estimation::IdentifierSettings with_initial(estimation::IdentifierSettings s,
                                            const CascadeSettings& c) {
  s.initial = start_parameters(c);
  s.ts = c.ts;
  return s;
}
}  // namespace

EstimatorCore::EstimatorCore(const estimation::EstimatorSettings& est,
                             const estimation::IdentifierSettings& id,
                             const CascadeSettings& cascade)
    : cascade_(cascade), est_(est), id_(with_initial(id, cascade)), guard_(measurement_guard()) {
  out_.params = initial_parameters();
  est_.set_steering_model(out_.params.params.K, out_.params.params.t_d);
}

guard::GuardSettings EstimatorCore::measurement_guard() { return guard::GuardSettings{}; }

ModelParametersMsg EstimatorCore::initial_parameters() const noexcept {
  ModelParametersMsg p;
  p.params = start_parameters(cascade_);
  p.quality = 0.0F;
  p.update_count = 0;
  p.valid = false;
  return p;
}

const EstimatorOutput& EstimatorCore::step(const MeasurementMsg& m, double delta_applied,
                                           std::uint64_t rx_ns) noexcept {
  out_.params_updated = false;
  out_.state_published = false;
  out_.event = estimation::IdentifierEvent::kNone;
  const guard::Verdict v = guard_.check(m.header.stamp_ns, m.header.seq, rx_ns);
  if (!guard::accepted(v)) return out_;
  if (v == guard::Verdict::kNewEpoch) {
    // The sender restarted (or its clock jumped): a new time line.
    est_.reset();
    id_.reset();
    have_prev_ = false;
  }
  estimation::MeasurementSample s;
  s.stamp_ns = m.header.stamp_ns;
  s.seq = m.header.seq;
  s.theta = m.theta;
  s.phi = m.phi;
  s.r = m.r;
  s.theta_valid = m.theta_valid;
  s.phi_valid = m.phi_valid;
  s.r_valid = m.r_valid;
  const double d = std::isfinite(delta_applied) ? delta_applied : 0.0;
  const estimation::EstimatorCounters before = est_.estimate().counters;
  const estimation::KiteStateEstimate& e = est_.update(s, d);
  const auto& c = e.counters;
  if (c.rejected_nan > before.rejected_nan || c.rejected_range > before.rejected_range ||
      c.rejected_stamp > before.rejected_stamp ||
      e.status == estimation::EstimateStatus::kInvalid) {
    // Not fused and not on the filter's time line (NaN, flagged, out of range, stale for the
    // filter): no state for this sample, and the guard's reference goes back.
    guard_.reject_last(c.rejected_nan > before.rejected_nan       ? guard::Reason::kNonFinite
                       : c.rejected_range > before.rejected_range ? guard::Reason::kOutOfRange
                                                                  : guard::Reason::kStale);
    return out_;
  }
  // Complete the previous sample with the input applied since then, and identify.
  if (have_prev_) {
    out_.event = id_.update(estimation::make_identifier_sample(prev_, d));
    if (out_.event != estimation::IdentifierEvent::kNone && cascade_.adapt) {
      const auto& pe = id_.parameters();
      const auto& st = pe.last;
      if (out_.event == estimation::IdentifierEvent::kUpdated && pe.valid &&
          pe.quality >= cascade_.min_quality) {
        // K, t_d (and v, r) of the accepted fit.
        out_.params.params = pe.p;
        out_.params.quality = static_cast<float>(pe.quality);
        out_.params.valid = true;
        out_.params.header.stamp_ns = pe.stamp_ns;
        out_.params.header.seq = pe.seq;
        ++out_.params.update_count;
        out_.params_updated = true;
        est_.set_steering_model(pe.p.K, pe.p.t_d);
      } else if (st.rows > 0 && st.mean_v >= id_.settings().min_speed && st.mean_r > 0.0) {
        // The delay was not identifiable this half cycle (smooth tracking steers little),
        // but v and r of eq. (3b, 3c) are plain averages of the estimates: keep K, t_d of
        // the last accepted fit and update v, r so that the path follows the line length.
        out_.params.params.v = st.mean_v;
        out_.params.params.r = st.mean_r;
        out_.params.header.stamp_ns = prev_.stamp_ns;
        out_.params.header.seq = prev_.seq;
        ++out_.params.update_count;
        out_.params_updated = true;
      }
    }
  }
  prev_ = e;
  have_prev_ = true;
  out_.state = to_state_msg(prev_);
  out_.state_published = true;
  return out_;
}

}  // namespace kite::cascade
