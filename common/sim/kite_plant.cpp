#include "sim/kite_plant.hpp"

#include "model/kinematics.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <utility>

namespace kite::sim {
namespace {

// Beyond this elevation the spherical coordinates approach their pole (1/cos(theta)); a
// kite there has left the wind window the plant is meant for.
constexpr double kMaxTheta = 1.55;

std::int32_t to_counts(double v, double lsb) {
  const double c = std::round(v / lsb);
  constexpr double kMax = static_cast<double>(std::numeric_limits<std::int32_t>::max());
  return static_cast<std::int32_t>(std::clamp(c, -kMax, kMax));
}

}  // namespace

KitePlant::KitePlant(const SimSettings& settings)
    : s_(settings), wind_(settings.wind, settings.seed), sensor_rng_(settings.seed, 21) {
  assert(s_.validate().empty());
  h_ns_ = std::llround(s_.step_s * 1e9);
  h_nominal_ = static_cast<double>(h_ns_) * 1e-9;

  const double d = s_.tether.diameter_m;
  tether_mass_per_m_ = s_.tether.lines * s_.tether.density_kgpm3 * M_PI * d * d / 4.0;
  tether_drag_per_m_ =
      s_.tether.lines * s_.tether.drag_coefficient * d * s_.tether.drag_lumping_factor;
  winch_sqrt_ = s_.winch.model == "sqrt";
  sin_max_roll_ = std::sin(s_.kite.max_roll_rad);  // once: deriv() runs ~45 times per 10 ms

  const InitialSettings& in = s_.initial;
  x_[kTh] = in.theta_rad;
  x_[kPh] = in.phi_rad;
  x_[kThd] = in.speed_mps * std::cos(in.heading_rad) / in.r_m;
  x_[kPhd] = in.speed_mps * std::sin(in.heading_rad) / (in.r_m * std::cos(in.theta_rad));
  x_[kR] = in.r_m;
  x_[kRd] = s_.winch.enabled ? in.reel_speed_mps : 0.0;
  x_[kDelta] = in.delta_m;

  cmd_ = motor_ = delayed_ = in.delta_m;
  const double r_max = std::max(in.r_m, s_.winch.max_line_length_m);
  const int capacity = static_cast<int>(std::ceil(dead_time_at(r_max) / h_nominal_)) + 4;
  delay_ = DelayLine(capacity, in.delta_m);

  wind_.advance_to(0.0, h_nominal_);
  // Start the winch's force filter at the actual line force (no start-up transient);
  // the force depends on the filter through the reel acceleration, hence the iteration.
  X xd;
  Aux aux;
  for (int i = 0; i < 5; ++i) {
    deriv(x_, 0.0, delayed_, &xd, &aux);
    x_[kFf] = aux.tether_force;
  }
}

std::optional<KitePlant> KitePlant::create(const SimSettings& settings, std::string* error) {
  std::string err = settings.validate();
  if (!err.empty()) {
    if (error != nullptr) *error = std::move(err);
    return std::nullopt;
  }
  return KitePlant(settings);
}

double KitePlant::dead_time_at(double r_m) const {
  return s_.actuator.dead_time_base_s + r_m / s_.actuator.wave_speed_mps;
}

double KitePlant::mass_inertia(double r) const {
  return s_.kite.mass_kg + s_.tether.inertia_mass_fraction * tether_mass_per_m_ * r;
}

double KitePlant::mass_gravity(double r) const {
  return s_.kite.mass_kg + s_.tether.gravity_mass_fraction * tether_mass_per_m_ * r;
}

bool KitePlant::set_command(double delta_cmd_m) {
  if (!std::isfinite(delta_cmd_m)) {
    ++stats_.rejected_commands;
    return false;
  }
  cmd_ = delta_cmd_m;
  return true;
}

void KitePlant::deriv(const X& x, double t, double u, X* xdot, Aux* aux) const {
  const double th = x[kTh], thd = x[kThd], phd = x[kPhd], r = x[kR], rd = x[kRd];
  const double st = std::sin(th), ct = std::cos(th);
  const double sp = std::sin(x[kPh]), cp = std::cos(x[kPh]);
  const Vec3 e_r(ct * cp, ct * sp, st);     // radial, ground station -> kite
  const Vec3 e_th(-st * cp, -st * sp, ct);  // local north (towards the zenith)
  const Vec3 e_ph(-sp, cp, 0.0);            // local east (towards +phi)

  const Vec3 v_kite = rd * e_r + (r * thd) * e_th + (r * ct * phd) * e_ph;
  const Vec3 wind = wind_.at(t, r * st);
  const Vec3 va = wind - v_kite;  // apparent wind at the kite
  const double va_n = va.norm();
  const double rho = s_.environment.air_density_kgpm3;

  Vec3 f(0.0, 0.0, -mass_gravity(r) * s_.environment.gravity_mps2);
  double s_psi = 0.0;
  if (va_n > 1e-6) {
    const Vec3 e_d = va / va_n;  // drag direction
    // Unrolled wing frame (KPS3): span axis perpendicular to the tether and the apparent
    // wind, lift perpendicular to the apparent wind in the plane of tether and wind.
    Vec3 y0 = e_r.cross(e_d);
    const double ny = y0.norm();
    y0 = ny > 1e-9 ? Vec3(y0 / ny) : e_ph;  // apparent wind along the tether: any span axis
    const Vec3 l0 = e_d.cross(y0);
    // Roll by the line-length difference; positive delta tilts the lift to -y0, the
    // kite's right seen from the ground station.
    s_psi = std::clamp(x[kDelta] / s_.kite.steering_lever_m, -sin_max_roll_, sin_max_roll_);
    const double c_psi = std::sqrt(1.0 - s_psi * s_psi);
    const double qa = 0.5 * rho * va_n * va_n * s_.kite.area_m2;
    // Steering adds drag; quadratic (smooth at delta = 0) rather than KPS3's |u_s|, so
    // that the steering gain has no kink at neutral steering.
    const double rel = x[kDelta] / s_.actuator.max_delta_m;
    const double cd = s_.kite.drag_coefficient * (1.0 + s_.kite.steering_drag_factor * rel * rel);
    f += qa * (s_.kite.lift_coefficient * (c_psi * l0 - s_psi * y0) + cd * e_d);
    // Line drag from the apparent wind across the lines, a fixed share lumped at the kite.
    const Vec3 va_perp = va - va.dot(e_r) * e_r;
    f += (0.5 * rho * tether_drag_per_m_ * r * va_perp.norm()) * va_perp;
  }

  const double m = mass_inertia(r);
  double rdd = 0.0;
  if (s_.winch.enabled) {
    const double df = x[kFf] - s_.winch.force_offset_n;
    double v_set = winch_sqrt_ ? s_.winch.sqrt_gain_mps_per_sqrt_n * std::sqrt(std::max(df, 0.0))
                               : s_.winch.linear_gain_mps_per_n * df;
    v_set = std::clamp(v_set, 0.0, s_.winch.max_speed_mps);
    if (r >= s_.winch.max_line_length_m) v_set = 0.0;
    rdd = (v_set - rd) / s_.winch.time_constant_s;
  }
  const double f_r = f.dot(e_r), f_th = f.dot(e_th), f_ph = f.dot(e_ph);
  // Point mass on the sphere of radius r(t): tangential components of Newton's law in
  // spherical coordinates (elevation from the ground plane); the radial one gives the
  // tether force as the constraint force.
  const double thdd = (f_th / m - 2.0 * rd * thd - r * st * ct * phd * phd) / r;
  const double phdd = (f_ph / m - 2.0 * rd * ct * phd + 2.0 * r * st * thd * phd) / (r * ct);
  const double tether = f_r - m * (rdd - r * thd * thd - r * ct * ct * phd * phd);

  (*xdot)[kTh] = thd;
  (*xdot)[kPh] = phd;
  (*xdot)[kThd] = thdd;
  (*xdot)[kPhd] = phdd;
  (*xdot)[kR] = rd;
  (*xdot)[kRd] = rdd;
  (*xdot)[kFf] = (tether - x[kFf]) / s_.winch.force_filter_time_constant_s;
  (*xdot)[kDelta] = (u - x[kDelta]) / s_.actuator.lag_time_constant_s;
  if (aux != nullptr) {
    aux->tether_force = tether;
    aux->v_apparent = va_n;
    aux->roll = s_psi;  // sin(psi); truth() turns it into the angle
    aux->v_kite = v_kite;
    aux->wind = wind;
  }
}

double KitePlant::gamma_rate(const X& x, const X& xdot) {
  // gamma = atan2(E, N) with N = theta_dot, E = cos(theta) phi_dot (eq. 2).
  const double ct = std::cos(x[kTh]), st = std::sin(x[kTh]);
  const double n = x[kThd];
  const double e = ct * x[kPhd];
  const double nd = xdot[kThd];
  const double ed = -st * x[kThd] * x[kPhd] + ct * xdot[kPhd];
  const double den = n * n + e * e;
  if (den < 1e-12) return 0.0;
  return (n * ed - e * nd) / den;
}

void KitePlant::step(double dt_s) {
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) return;
  const std::int64_t end = t_ns_ + std::llround(dt_s * 1e9);
  while (t_ns_ < end) substep(std::min(h_ns_, end - t_ns_));
}

void KitePlant::substep(std::int64_t h_ns) {
  const double h = static_cast<double>(h_ns) * 1e-9;
  const double t = static_cast<double>(t_ns_) * 1e-9;
  ++stats_.substeps;

  // Steering motor (saturation, rate limit), then the line dead time.
  const double target = std::clamp(cmd_, -s_.actuator.max_delta_m, s_.actuator.max_delta_m);
  const double max_step = s_.actuator.max_rate_mps * h;
  motor_ += std::clamp(target - motor_, -max_step, max_step);
  delay_.push(motor_);
  delayed_ = delay_.read(dead_time_at(x_[kR]) / h_nominal_);

  wind_.advance_to(t, h);
  if (crashed_) {
    t_ns_ += h_ns;
    return;
  }

  // Classic RK4; the lag input is held over the sub-step.
  X k1, k2, k3, k4;
  deriv(x_, t, delayed_, &k1, nullptr);
  deriv(x_ + (0.5 * h) * k1, t + 0.5 * h, delayed_, &k2, nullptr);
  deriv(x_ + (0.5 * h) * k2, t + 0.5 * h, delayed_, &k3, nullptr);
  deriv(x_ + h * k3, t + h, delayed_, &k4, nullptr);
  // Tether force at the last stage (state x + h k3), from the force filter equation.
  const double last_force = x_[kFf] + h * k3[kFf] + s_.winch.force_filter_time_constant_s * k4[kFf];
  const X x_prev = x_;
  x_ += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  t_ns_ += h_ns;
  if (last_force < 0.0) ++stats_.slack_substeps;

  if (!x_.allFinite() || x_[kTh] > kMaxTheta) {
    crashed_ = true;                   // left the valid state space: freeze, report as crashed
    if (!x_.allFinite()) x_ = x_prev;  // never hand out a NaN
    return;
  }
  if (x_[kTh] <= 0.0) {  // ground contact: the kite stays where it hit
    crashed_ = true;
    x_[kTh] = 0.0;
    x_[kThd] = 0.0;
    x_[kPhd] = 0.0;
    x_[kRd] = 0.0;
    return;
  }
  x_[kPh] = model::wrap_pi(x_[kPh]);
}

SensorSample KitePlant::sample() {
  X xd;
  Aux aux;
  deriv(x_, time_s(), delayed_, &xd, &aux);
  const SensorSettings& ss = s_.sensors;
  double th = x_[kTh], ph = x_[kPh], r = x_[kR];
  double force = std::max(aux.tether_force, 0.0);  // a load cell cannot read compression
  double reel = x_[kRd];
  if (ss.noise_enabled) {
    th += ss.theta_noise_rad * sensor_rng_.normal();
    ph += ss.phi_noise_rad * sensor_rng_.normal();
    r += ss.line_length_noise_m * sensor_rng_.normal();
    force += ss.force_noise_n * sensor_rng_.normal();
    reel += ss.reel_speed_noise_mps * sensor_rng_.normal();
  }
  const double angle_lsb = 2.0 * M_PI / ss.angle_counts_per_rev;
  SensorSample out;
  out.stamp_ns = t_ns_;
  out.sequence = sequence_++;
  out.counts.theta = to_counts(th, angle_lsb);
  out.counts.phi = to_counts(ph, angle_lsb);
  out.counts.line_length = to_counts(r, ss.line_length_lsb_m);
  out.counts.force = to_counts(force, ss.force_lsb_n);
  out.counts.reel_speed = to_counts(reel, ss.reel_speed_lsb_mps);
  out.theta_rad = out.counts.theta * angle_lsb;
  out.phi_rad = out.counts.phi * angle_lsb;
  out.r_m = out.counts.line_length * ss.line_length_lsb_m;
  out.force_n = out.counts.force * ss.force_lsb_n;
  out.reel_speed_mps = out.counts.reel_speed * ss.reel_speed_lsb_mps;
  return out;
}

Truth KitePlant::truth() const {
  X xd;
  Aux aux;
  const double t = time_s();
  deriv(x_, t, delayed_, &xd, &aux);

  Truth tr;
  tr.stamp_ns = t_ns_;
  tr.theta_rad = x_[kTh];
  tr.phi_rad = x_[kPh];
  tr.r_m = x_[kR];
  tr.theta_dot = x_[kThd];
  tr.phi_dot = x_[kPhd];
  tr.r_dot = x_[kRd];
  const double ct = std::cos(x_[kTh]);
  tr.gamma_rad = model::heading(x_[kTh], x_[kThd], x_[kPhd], 0.0, 1e-9);
  tr.v_theta_phi = x_[kR] * std::hypot(x_[kThd], ct * x_[kPhd]);
  tr.p_GK_G = model::position(x_[kTh], x_[kPh], x_[kR]);
  tr.v_GK_G = aux.v_kite;
  tr.v_w_G = aux.wind;
  tr.v_apparent = aux.v_apparent;
  tr.tether_force_n = aux.tether_force;
  tr.delta_cmd_m = cmd_;
  tr.delta_motor_m = motor_;
  tr.delta_delayed_m = delayed_;
  tr.delta_applied_m = x_[kDelta];
  tr.roll_rad = std::asin(aux.roll);
  tr.dead_time_s = dead_time_at(x_[kR]);
  tr.t_d_eff = tr.dead_time_s + s_.actuator.lag_time_constant_s;
  tr.crashed = crashed_;
  tr.energy_j = 0.5 * mass_inertia(x_[kR]) * aux.v_kite.squaredNorm() +
                mass_gravity(x_[kR]) * s_.environment.gravity_mps2 * tr.p_GK_G.z();
  if (!crashed_) {
    tr.gamma_dot = gamma_rate(x_, xd);
    // Central difference of the turn rate in the applied steering at the frozen state.
    constexpr double kEps = 1e-3;
    X xp = x_, xm = x_, dp, dm;
    xp[kDelta] += kEps;
    xm[kDelta] -= kEps;
    deriv(xp, t, delayed_, &dp, nullptr);
    deriv(xm, t, delayed_, &dm, nullptr);
    tr.K_eff = (gamma_rate(xp, dp) - gamma_rate(xm, dm)) / (2.0 * kEps);
  }
  return tr;
}

}  // namespace kite::sim
