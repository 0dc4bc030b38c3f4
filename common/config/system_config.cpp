#include "config/system_config.hpp"

namespace kite::config {

namespace {
constexpr double kPi = 3.14159265358979323846;
}  // namespace

void bind(ConfigReader& r, const std::string& prefix, TimingConfig* c) {
  r.get(join_key(prefix, "ts_s"), &c->ts_s, Range<double>::open_closed(0.0, 1.0), "s");
}

void bind(ConfigReader& r, const std::string& prefix, MpcConfig* c) {
  const auto positive = Range<double>::greater_than(0.0);
  r.get(join_key(prefix, "horizon"), &c->horizon, Range<int>{1, 128}, "steps");
  r.get(join_key(prefix, "q_diag"), &c->q_diag, positive, "1/rad^2");
  r.get(join_key(prefix, "qh_scale"), &c->qh_scale, positive);
  r.get(join_key(prefix, "r"), &c->r, positive, "1/rad^2");
  r.get(join_key(prefix, "s_scale"), &c->s_scale, positive);
  r.get(join_key(prefix, "sh_scale"), &c->sh_scale, positive);
  r.get(join_key(prefix, "lm_rad"), &c->lm_rad, Range<double>::open(0.0, kPi), "rad");

  const std::string tmin = join_key(prefix, "theta_min_rad");
  const std::string tmax = join_key(prefix, "theta_max_rad");
  const std::string pmin = join_key(prefix, "phi_min_rad");
  const std::string pmax = join_key(prefix, "phi_max_rad");
  const auto theta_range = Range<double>::closed_open(0.0, kPi / 2);
  const auto phi_range = Range<double>::closed(-kPi, kPi);
  // Each bound is read even when its partner failed, so that all errors are reported.
  const bool tmin_ok = r.get(tmin, &c->theta_min_rad, theta_range, "rad");
  const bool tmax_ok = r.get(tmax, &c->theta_max_rad, theta_range, "rad");
  const bool pmin_ok = r.get(pmin, &c->phi_min_rad, phi_range, "rad");
  const bool pmax_ok = r.get(pmax, &c->phi_max_rad, phi_range, "rad");
  const bool t_ok = tmin_ok && tmax_ok;
  const bool p_ok = pmin_ok && pmax_ok;
  if (t_ok && !(c->theta_min_rad < c->theta_max_rad)) {
    r.add_error(tmax, format_number(c->theta_max_rad),
                "must be greater than " + tmin + " = " + format_number(c->theta_min_rad));
  }
  if (p_ok && !(c->phi_min_rad < c->phi_max_rad)) {
    r.add_error(pmax, format_number(c->phi_max_rad),
                "must be greater than " + pmin + " = " + format_number(c->phi_min_rad));
  }
}

void bind(ConfigReader& r, const std::string& prefix, RobustConfig* c) {
  const auto rel = Range<double>::closed_open(0.0, 1.0);
  r.get(join_key(prefix, "dk_rel"), &c->dk_rel, rel);
  r.get(join_key(prefix, "dtd_rel"), &c->dtd_rel, rel);
  r.get(join_key(prefix, "be_rad"), &c->be_rad, Range<double>::open(0.0, kPi), "rad");
}

void bind(ConfigReader& r, const std::string& prefix, SystemConfig* c) {
  bind(r, join_key(prefix, "timing"), &c->timing);
  bind(r, join_key(prefix, "mpc"), &c->mpc);
  bind(r, join_key(prefix, "robust"), &c->robust);
}

Loaded<SystemConfig> load_system_config(const std::string& path,
                                        const std::vector<std::string>& overrides) {
  return load_config<SystemConfig>(path, {}, overrides);
}

Loaded<SystemConfig> load_system_config(const std::string& path,
                                        const std::vector<std::string>& overlays,
                                        const std::vector<std::string>& overrides) {
  return load_config<SystemConfig>(path, overlays, overrides);
}

std::string format_values(const std::vector<BoundValue>& values) {
  std::string out;
  for (const auto& v : values) {
    out += v.key + ": " + v.value;
    if (v.source == "--set") out += "  # --set";
    out += '\n';
  }
  return out;
}

}  // namespace kite::config
