#include "flight.hpp"

#include "stats/percentile.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>

namespace kite::fly {

const char* const kWallClockKeys[6] = {"wall_s",         "realtime_factor",
                                       "cpu_s",          "realtime_factor_cpu",
                                       "qp_time_us_p99", "qp_time_us_max"};

const char* to_string(Ablation a) {
  switch (a) {
    case Ablation::kFull:
      return "full";
    case Ablation::kNoDelayCompensation:
      return "no_delay_compensation";
    case Ablation::kNoRateBound:
      return "no_rate_bound";
    case Ablation::kFrozenParameters:
      return "frozen_parameters";
    case Ablation::kUnconstrained:
      return "unconstrained";
    case Ablation::kC0MaximisingLr:
      return "c0_maximising_lr";
  }
  return "?";
}

const char* describe(Ablation a) {
  switch (a) {
    case Ablation::kFull:
      return "(a) full method";
    case Ablation::kNoDelayCompensation:
      return "(b) no delay compensation";
    case Ablation::kNoRateBound:
      return "(c) no rate bound (l_r = inf)";
    case Ablation::kFrozenParameters:
      return "(d) parameters frozen at the initial guess";
    case Ablation::kUnconstrained:
      return "(e) unconstrained predecessor guidance";
    case Ablation::kC0MaximisingLr:
      return "(f) C0 maximising l_r";
  }
  return "?";
}

std::vector<Ablation> all_ablations() {
  return {Ablation::kFull,          Ablation::kNoDelayCompensation,
          Ablation::kNoRateBound,   Ablation::kFrozenParameters,
          Ablation::kUnconstrained, Ablation::kC0MaximisingLr};
}

void apply(Ablation a, config::SystemConfig* c, mpc::MpcSettings* m) {
  switch (a) {
    case Ablation::kFull:
      break;
    case Ablation::kNoDelayCompensation:
      m->delay_compensation = false;
      break;
    case Ablation::kNoRateBound:
      c->cascade.rate_bound = false;
      break;
    case Ablation::kFrozenParameters:
      c->cascade.adapt = false;
      break;
    case Ablation::kUnconstrained:
      m->constrained = false;
      break;
    case Ablation::kC0MaximisingLr:
      c->cascade.c0_policy = cascade::C0Policy::kMaximiseLr;
      break;
  }
}

namespace {

Eigen::Vector3d unit(double theta, double phi) {
  const double ct = std::cos(theta);
  return {ct * std::cos(phi), ct * std::sin(phi), std::sin(theta)};
}

}  // namespace

std::string Flight::setup(const config::SystemConfig& config, const FlightOptions& options) {
  config_ = config;
  options_ = options;
  mpc::MpcSettings mpc = config_.mpc_settings();
  apply(options.ablation, &config_, &mpc);
  ts_ = config_.timing.ts_s;
  duration_ = options.duration_s > 0.0 ? options.duration_s : config_.sim.duration_s;
  n_cycles_ = std::lround(duration_ / ts_);

  std::string err;
  auto plant = sim::KitePlant::create(config_.sim, &err);
  if (!plant) return err;
  plant_ = std::make_unique<sim::KitePlant>(std::move(*plant));
  const cascade::CascadeSettings cs = config_.cascade_settings();
  if (!(err = cs.validate()).empty()) return "cascade." + err;
  if (!(err = mpc.validate()).empty()) return "mpc: " + err;
  estimator_ = std::make_unique<cascade::EstimatorCore>(config_.estimator,
                                                        config_.identifier_settings(), cs);
  planner_ = std::make_unique<cascade::PlannerCore>(
      config_.planner_settings(), config_.robust_settings(), robust::GridSettings{}, cs);
  tracking_ = std::make_unique<cascade::TrackingCore>(config_.smith_settings(), cs);
  if (!(err = guidance_.configure(mpc, cs, config_.planner.max_points)).empty()) return err;

  // The initial model (config) gives the first limits and path before the kite is steered.
  params_ = estimator_->initial_parameters();
  apply_params(params_);
  if (paths_.empty()) return "no initial path: " + planner_->output().error;

  if (options_.record) records_.reserve(static_cast<std::size_t>(n_cycles_));
  k_eff_hist_.assign(static_cast<std::size_t>(n_cycles_) + 1, 0.0);
  td_eff_hist_.assign(static_cast<std::size_t>(n_cycles_) + 1, 0.0);
  qp_times_.reserve(static_cast<std::size_t>(n_cycles_));
  std::sort(options_.snapshot_times.begin(), options_.snapshot_times.end());
  summary_.r_start_m = plant_->truth().r_m;
  summary_.l_r_min = summary_.l_r_max = limits_.l_r_robust;
  return {};
}

void Flight::apply_params(const cascade::ModelParametersMsg& p) {
  guidance_.set_params(p);
  tracking_->set_params(p);
  const cascade::PlannerOutput& out = planner_->step(p);
  if (out.limits_updated) {
    limits_ = out.limits;
    guidance_.set_limits(limits_);
    tracking_->set_limits(limits_);
    summary_.l_r_min = std::min(summary_.l_r_min, limits_.l_r_robust);
    summary_.l_r_max = std::max(summary_.l_r_max, limits_.l_r_robust);
  }
  if (out.path_updated && guidance_.set_path(out.path).empty()) {
    ++summary_.path_updates;
    const auto& path = out.path.path;
    path_xi_ = path.xi;
    path_u_.resize(path.xi.size());
    for (std::size_t i = 0; i < path.xi.size(); ++i) {
      path_u_[i] = unit(path.xi[i](0), path.xi[i](1));
    }
    near_index_ = -1;
    PathRecord rec;
    rec.t = time_s();
    rec.path_id = out.path.path_id;
    rec.omega = path.omega;
    rec.l_r = limits_.l_r_robust;
    rec.c0 = limits_.c0;
    rec.params = p.params;
    rec.xi = path.xi;
    paths_.push_back(std::move(rec));
  }
}

double Flight::nearest_on_path(double theta, double phi, int* index) {
  const Eigen::Vector3d u = unit(theta, phi);
  const int n = static_cast<int>(path_u_.size());
  double best = -2.0;
  int best_i = 0;
  auto scan = [&](int j) {  // j in [0, n)
    const double c = u.dot(path_u_[static_cast<std::size_t>(j)]);
    if (c > best) {
      best = c;
      best_i = j;
    }
  };
  if (near_index_ < 0 || full_search_countdown_ <= 0) {
    for (int i = 0; i < n; ++i) scan(i);
    full_search_countdown_ = 100;
  } else {
    // The nearest point moves by about one point per cycle; a window of +-200 points
    // (2 s of path) with a full search every second keeps this exact in practice and cheap.
    // Same order of points as i = near - 200 .. near + 200 taken modulo n, without the modulo.
    constexpr int kWindow = 200;
    int j = ((near_index_ - kWindow) % n + n) % n;
    for (int k = 0; k <= 2 * kWindow; ++k) {
      scan(j);
      if (++j == n) j = 0;
    }
    --full_search_countdown_;
  }
  near_index_ = best_i;
  *index = best_i;
  return std::acos(std::clamp(best, -1.0, 1.0));
}

void Flight::take_snapshot(const cascade::HeadingCommandMsg& cmd, const sim::Truth& tr,
                           const cascade::KiteStateMsg& st) {
  Snapshot s;
  s.t = time_s();
  s.xi_true = model::Vec2(tr.theta_rad, tr.phi_rad);
  s.xi_est = model::Vec2(st.theta, st.phi);
  for (const auto& x : cmd.delay_prediction) s.delay_prediction.push_back(x);
  for (const auto& x : cmd.predicted_trajectory) s.mpc_prediction.push_back(x);
  for (double x : cmd.plan) s.plan.push_back(x);
  for (double x : cmd.plan_rate) s.plan_rate.push_back(x);
  const int n = static_cast<int>(path_xi_.size());
  const int l = static_cast<int>(cmd.reference_index);
  for (int i = l - cmd.delay_steps; i <= l + cmd.predicted_trajectory.size(); ++i) {
    s.reference.push_back(path_xi_[static_cast<std::size_t>(((i % n) + n) % n)]);
  }
  s.l_r = guidance_.l_r();
  s.t_d = params_.params.t_d;
  s.delay_steps = cmd.delay_steps;
  snapshots_.push_back(std::move(s));
}

bool Flight::step() {
  if (finished_ || k_ >= n_cycles_) {
    finished_ = true;
    return false;
  }
  const auto wall0 = std::chrono::steady_clock::now();
  // 1. Sensors through the hardware-link frame and its validator.
  const sim::SensorSample s = plant_->sample();
  const sim::Truth tr = plant_->truth();
  const hwlink::Frame f = hwlink::to_frame(s);
  const hwlink::Bytes bytes = hwlink::encode(f);
  hwlink::Sample hs;
  const bool frame_ok = validator_.accept(bytes.data(), bytes.size(), &hs) == hwlink::Reject::kNone;
  cascade::MeasurementMsg m;
  if (frame_ok) {
    hwlink::to_measurement(hs, f.seq, &m);
  } else {
    m.header.stamp_ns = f.stamp_ns;
    m.header.seq = f.seq;
    m.frame_seq = f.seq;
    m.theta_valid = m.phi_valid = m.r_valid = m.line_force_valid = m.reel_speed_valid = false;
  }

  // 2. Estimator and identifier.
  const cascade::EstimatorOutput& eo = estimator_->step(m, delta_prev_);
  const std::uint32_t attempts = estimator_->identifier().parameters().attempt_count;
  if (attempts != last_attempt_count_) {
    last_attempt_count_ = attempts;
    const auto& pe = estimator_->identifier().parameters();
    if (pe.last_attempt_accepted) {
      if (summary_.identifications_accepted == 0) summary_.first_identification_s = time_s();
      ++summary_.identifications_accepted;
    } else {
      ++summary_.identifications_rejected;
    }
    if (eo.params_updated) {
      params_ = eo.params;
      apply_params(params_);  // 3. planner -> guidance, tracking
    }
    IdentRecord ir;
    ir.t = time_s();
    ir.accepted = pe.last_attempt_accepted;
    ir.K = params_.params.K;
    ir.t_d = params_.params.t_d;
    ir.v = params_.params.v;
    ir.r = params_.params.r;
    const long w = std::clamp(std::lround(pe.last.window_s / ts_), 1L, k_ + 1);
    double ks = 0.0, tds = 0.0;
    for (long i = k_ + 1 - w; i <= k_; ++i) {
      ks += k_eff_hist_[static_cast<std::size_t>(std::max(i, 0L))];
      tds += td_eff_hist_[static_cast<std::size_t>(std::max(i, 0L))];
    }
    ir.K_true = ks / static_cast<double>(w);
    ir.t_d_true = tds / static_cast<double>(w);
    ir.reason = estimation::to_string(pe.last.reason);
    ir.r2 = pe.last.r2;
    ir.sharpness = pe.last.sharpness;
    ir.fit_K = pe.last.K;
    ir.fit_t_d = pe.last.t_d;
    idents_.push_back(ir);
  }
  k_eff_hist_[static_cast<std::size_t>(k_)] = tr.K_eff;
  td_eff_hist_[static_cast<std::size_t>(k_)] = tr.t_d_eff;

  // 4. Guidance (timed: the only wall-clock figure of the core cascade).
  const auto g0 = std::chrono::steady_clock::now();
  // A rejected measurement gives no new state: guidance keeps its last command.
  const cascade::HeadingCommandMsg& cmd =
      eo.state_published ? guidance_.step(eo.state) : guidance_.output();
  const auto g1 = std::chrono::steady_clock::now();
  const double qp_us = std::chrono::duration<double, std::micro>(g1 - g0).count();

  // 5. Tracking loop.
  const cascade::SteeringCommandMsg& sc = tracking_->step(m.header.stamp_ns, &eo.state, &cmd);
  guidance_.tracking_report(sc);  // used only in FALLBACK / FAULT (GuidanceCore header)

  // 6. Actuator.
  plant_->set_command(sc.delta);
  delta_prev_ = sc.delta;

  // Metrics at t_k (truth at the sample instant).
  const double t = time_s();
  int ref_i = 0;
  const double e = nearest_on_path(tr.theta_rad, tr.phi_rad, &ref_i);
  const bool eval = t >= options_.eval_start_s;
  if (eval) {
    ++eval_cycles_;
    err_sq_ += e * e;
    err_m_sq_ += (e * tr.r_m) * (e * tr.r_m);
    err_max_ = std::max(err_max_, e);
    const mpc::MpcSettings& ms = guidance_.mpc().settings();
    if (tr.theta_rad < ms.theta_min || tr.theta_rad > ms.theta_max || tr.phi_rad < ms.phi_min ||
        tr.phi_rad > ms.phi_max) {
      ++bound_violations_;
    }
  }
  if (tr.theta_rad < min_elev_) {
    min_elev_ = tr.theta_rad;
    min_elev_t_ = t;
  }
  const bool cmd_ok = cmd.valid && sc.mode == cascade::kSteeringNormal;
  if (cmd_ok) {
    max_abs_cmd_ = std::max(max_abs_cmd_, std::fabs(cmd.gamma_cmd));
    if (prev_cmd_ok_ && limits_.l_r_robust > 0.0) {
      const double rate = std::fabs(model::wrap_pi(cmd.gamma_cmd - prev_cmd_)) / ts_;
      max_rate_ratio_ = std::max(max_rate_ratio_, rate / limits_.l_r_robust);
    }
    qp_iter_max_ = std::max(qp_iter_max_, static_cast<int>(cmd.solver.iterations));
    if (cmd.solver.status == cascade::kSolverNumericalError) ++summary_.solver_failures;
    qp_times_.push_back(qp_us);
  }
  prev_cmd_ok_ = cmd_ok;
  prev_cmd_ = cmd.gamma_cmd;
  if (sc.mode == cascade::kSteeringFallback) ++summary_.fallback_cycles;
  if (sc.mode == cascade::kSteeringFault) ++summary_.fault_cycles;
  summary_.ground_protect_cycles = static_cast<int>(tracking_->counters().ground_protect);
  // Azimuth crossings of the centre (hysteresis 0.05 rad), each direction.
  const int side = tr.phi_rad > 0.05 ? 1 : (tr.phi_rad < -0.05 ? -1 : side_);
  if (side_ != 0 && side != side_) {
    if (side > 0) {
      ++summary_.azimuth_crossings_pos;
    } else {
      ++summary_.azimuth_crossings_neg;
    }
  }
  side_ = side;
  k_eff_sum_ += tr.K_eff;
  td_eff_sum_ += tr.t_d_eff;

  if (next_snapshot_ < options_.snapshot_times.size() &&
      t >= options_.snapshot_times[next_snapshot_] && cmd.valid) {
    take_snapshot(cmd, tr, eo.state);
    ++next_snapshot_;
  }

  CycleRecord& rec = last_;
  rec.t = t;
  rec.meas_theta = m.theta;
  rec.meas_phi = m.phi;
  rec.meas_r = m.r;
  rec.est_theta = eo.state.theta;
  rec.est_phi = eo.state.phi;
  rec.est_gamma = eo.state.gamma;
  rec.true_theta = tr.theta_rad;
  rec.true_phi = tr.phi_rad;
  rec.true_r = tr.r_m;
  rec.true_gamma = tr.gamma_rad;
  rec.gamma_cmd = sc.gamma_cmd;
  rec.gamma_hat = sc.gamma_predicted;
  rec.delta = sc.delta;
  rec.mode = sc.mode;
  rec.ref_theta = path_xi_[static_cast<std::size_t>(ref_i)](0);
  rec.ref_phi = path_xi_[static_cast<std::size_t>(ref_i)](1);
  rec.path_error_rad = e;
  rec.l_r = limits_.l_r_robust;
  rec.c0 = limits_.c0;
  rec.K = params_.params.K;
  rec.t_d = params_.params.t_d;
  rec.v = params_.params.v;
  rec.r = params_.params.r;
  rec.K_eff = tr.K_eff;
  rec.t_d_eff = tr.t_d_eff;
  rec.qp_iterations = static_cast<int>(cmd.solver.iterations);
  rec.qp_time_us = qp_us;
  rec.path_id = paths_.empty() ? 0 : paths_.back().path_id;
  const std::size_t np = cmd.delay_prediction.size();
  const bool solved = cmd.valid && np > 0;
  rec.pred_theta = solved ? cmd.delay_prediction[np - 1](0) : std::nan("");
  rec.pred_phi = solved ? cmd.delay_prediction[np - 1](1) : std::nan("");
  rec.delay_steps = solved ? cmd.delay_steps : 0;
  rec.ref_distance = solved ? cmd.ref_distance : std::nan("");
  if (options_.record) records_.push_back(rec);

  // 7. The plant moves on by one period.
  plant_->step(ts_);
  ++k_;
  // The plant flags ground contact (theta <= 0) and a non-finite or out-of-range state itself
  // (KitePlant::substep), so no truth() (3 force evaluations) is needed here.
  if (plant_->crashed()) {
    summary_.crashed = true;
    finished_ = true;
  }
  wall_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return !finished_;
}

void Flight::run(const std::function<void(const Flight&)>& progress) {
  double next_progress = 30.0;
  const std::clock_t c0 = std::clock();
  while (step()) {
    if (progress && time_s() >= next_progress) {
      progress(*this);
      next_progress += 30.0;
    }
  }
  cpu_s_ += static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
}

const Summary& Flight::summary() {
  Summary& s = summary_;
  s.duration_s = time_s();
  s.cycles = static_cast<double>(k_);
  s.wall_s = wall_s_;
  s.realtime_factor = wall_s_ > 0.0 ? s.duration_s / wall_s_ : 0.0;
  s.cpu_s = cpu_s_;
  s.realtime_factor_cpu = cpu_s_ > 0.0 ? s.duration_s / cpu_s_ : 0.0;
  const double n = static_cast<double>(std::max(eval_cycles_, 1L));
  s.path_error_rms_rad = std::sqrt(err_sq_ / n);
  s.path_error_rms_m = std::sqrt(err_m_sq_ / n);
  s.path_error_max_rad = err_max_;
  s.min_elevation_rad = min_elev_;
  s.min_elevation_t_s = min_elev_t_;
  s.state_bound_violation_fraction = static_cast<double>(bound_violations_) / n;
  s.max_cmd_rate_over_lr = max_rate_ratio_;
  s.max_abs_gamma_cmd = max_abs_cmd_;
  s.qp_iterations_max = qp_iter_max_;
  if (!qp_times_.empty()) {
    s.qp_time_us_p99 = stats::percentile(qp_times_, 0.99);
    s.qp_time_us_max = *std::max_element(qp_times_.begin(), qp_times_.end());
  }
  // Identification errors: parameters in use after each attempt (from eval_start_s) against
  // the plant truth averaged over the attempt's fit window.
  double ek = 0.0, et = 0.0, etf = 0.0;
  int ne = 0;
  for (const IdentRecord& r : idents_) {
    if (r.t < options_.eval_start_s || r.K_true == 0.0 || r.t_d_true <= 0.0) continue;
    ek += std::pow((r.K - r.K_true) / r.K_true, 2);
    et += std::pow((r.t_d - r.t_d_true) / r.t_d_true, 2);
    etf += std::pow((r.t_d - (r.t_d_true + 0.1)) / (r.t_d_true + 0.1), 2);
    ++ne;
  }
  if (ne > 0) {
    s.K_error_rel_rms = std::sqrt(ek / ne);
    s.td_error_rel_rms = std::sqrt(et / ne);
    s.td_error_rel_rms_vs_fit = std::sqrt(etf / ne);
  }
  s.r_end_m = plant_ ? plant_->truth().r_m : 0.0;
  const double kc = static_cast<double>(std::max(k_, 1L));
  s.mean_K_eff = k_eff_sum_ / kc;
  s.mean_t_d_eff = td_eff_sum_ / kc;
  return s;
}

}  // namespace kite::fly
