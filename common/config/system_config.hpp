// The configuration of the whole ground station: one plain struct per section, each with
// the paper's defaults, bound from config/default.yaml (+ --set overrides) and validated
// once at start-up, before any DDS entity exists.
//
// Adding a section (e.g. the simulator) is one struct + one bind function:
//   1. `struct SimConfig { double wind_mps = 10.0; ... };` (or reuse a core's settings struct)
//   2. `void bind(ConfigReader& r, const std::string& prefix, SimConfig* c);` in a .cpp next
//      to this file, with r.get(join_key(prefix, "wind_mps"), &c->wind_mps, range, "m/s")
//      per field and r.add_validation(prefix, c->validate()) for cross-field rules;
//   3. a member `SimConfig sim;` in SystemConfig and one line in bind(..., SystemConfig*);
//   4. the keys with their defaults in config/default.yaml.
// Keys name their unit (ts_s, lm_rad); the unit of each range is printed in errors.
#pragma once

#include "cascade/cascade_settings.hpp"
#include "config/config_reader.hpp"
#include "config/host_addresses.hpp"
#include "dds/settings.hpp"
#include "estimation/identifier.hpp"
#include "estimation/state_estimator.hpp"
#include "hwlink/link_settings.hpp"
#include "mpc/mpc_settings.hpp"
#include "planner/figure_eight.hpp"
#include "robust/robust_analysis.hpp"
#include "sim/sim_settings.hpp"
#include "tracking/smith_predictor.hpp"
#include "viewer/viewer_settings.hpp"

#include <array>
#include <string>
#include <vector>

namespace kite::config {

// Sampling of the control cascade. The DEADLINE of the 100 Hz topics is a DDS setting
// (dds.deadline_s), not repeated here; the DDS period is this ts_s.
struct TimingConfig {
  double ts_s = 0.01;  // [s] control period T_s (paper section 4)
};

// Path-following MPC, paper eq. (10) and section 4.
struct MpcConfig {
  int horizon = 30;                    // [steps] H, at most 128 (kite::mpc::kMaxHorizon)
  std::array<double, 2> q_diag{1, 2};  // [1/rad^2] Q = diag(q_theta, q_phi)
  double qh_scale = 5.0;               // [-] Q_H = qh_scale * Q
  double r = 5.0e-3;                   // [1/rad^2] R on the heading input
  double s_scale = 1.0e5;              // [-] S = s_scale * Q (soft state bound slack)
  double sh_scale = 1.0e5;             // [-] S_H = sh_scale * Q_H
  double lm_rad = 2.5;                 // [rad] l_m, |gamma_cmd| <= l_m < pi
  // Soft bounds xi_min, xi_max of the line angles. Not given in the paper: the values of
  // kite::mpc::MpcSettings.
  double theta_min_rad = 0.2;  // [rad] elevation, keeps the kite off the ground
  double theta_max_rad = 1.3;  // [rad]
  double phi_min_rad = -1.4;   // [rad] azimuth
  double phi_max_rad = 1.4;    // [rad]
  // Interior-point solver of (10) (kite::qp::IpmSettings via kite::mpc::MpcSettings::ipm).
  int ipm_max_iterations = 30;  // [-]
  double ipm_tol_gap = 1e-10;   // [-] mean complementarity at exit
  bool ipm_warm_start = false;  // start from the shifted previous solution

  std::array<double, 2> qh_diag() const { return {qh_scale * q_diag[0], qh_scale * q_diag[1]}; }
  std::array<double, 2> s_diag() const { return {s_scale * q_diag[0], s_scale * q_diag[1]}; }
  std::array<double, 2> sh_diag() const {
    const auto qh = qh_diag();
    return {sh_scale * qh[0], sh_scale * qh[1]};
  }
};

// Robust tracking limits of the Smith predictor, paper section 2.2 and appendix A.
// l_m is shared with the MPC (mpc.lm_rad): the performance weight W_p uses the same bound.
// C0 and l_r are not configured: they are computed online from K and t_d (section 4).
struct RobustConfig {
  double dk_rel = 0.2;   // [-] delta K / |K|, relative uncertainty of the steering gain
  double dtd_rel = 0.2;  // [-] delta t_d / t_d, relative uncertainty of the dead time
  double be_rad = 0.8;   // [rad] b_e, largest allowed shifted tracking error
};

// The cores' own settings structs are bound directly, key = field name (no second copy of a
// parameter): sim (kite::sim::SimSettings, the scenario files), estimator, identifier,
// planner, smith, cascade. Shared quantities have one key only: the control period is
// timing.ts_s (copied into every core's ts), l_m is mpc.lm_rad (planner, robust), the
// identifier's initial parameters are cascade.initial, the DDS period of the 100 Hz topics
// is timing.ts_s (kite::dds::DdsSettings, section `dds`: the network confinement, discovery
// and deadline of every participant, docs/dds.md). MpcConfig above stays the one copy of
// the MPC parameters; mpc_settings() expands it into kite::mpc::MpcSettings.
struct SystemConfig {
  TimingConfig timing;
  MpcConfig mpc;
  RobustConfig robust;
  sim::SimSettings sim;
  estimation::EstimatorSettings estimator;
  estimation::IdentifierSettings identifier;
  planner::PlannerSettings planner;
  tracking::SmithSettings smith;
  cascade::CascadeSettings cascade;
  dds::DdsSettings dds;
  viewer::ViewerSettings viewer;     // kite-viewer only (services/viewer)
  hwlink::LinkSettings acquisition;  // the hardware-link receiver (sensor_acquisition)
  dds::InstanceSettings service;     // which instance of a service (issue 14: standbys)

  // The core settings with the shared keys filled in (ts, l_m, initial parameters).
  mpc::MpcSettings mpc_settings() const;
  robust::RobustSettings robust_settings() const;
  planner::PlannerSettings planner_settings() const;
  tracking::SmithSettings smith_settings() const;
  estimation::IdentifierSettings identifier_settings() const;
  cascade::CascadeSettings cascade_settings() const;
  // The participant settings of every service (period_s = timing.ts_s).
  dds::DdsSettings dds_settings() const;
  // The link receiver's settings (frame_period_s = timing.ts_s).
  hwlink::LinkSettings link_settings() const;
};

void bind(ConfigReader& r, const std::string& prefix, TimingConfig* c);
void bind(ConfigReader& r, const std::string& prefix, MpcConfig* c);
void bind(ConfigReader& r, const std::string& prefix, RobustConfig* c);
void bind(ConfigReader& r, const std::string& prefix, sim::SimSettings* c);
void bind(ConfigReader& r, const std::string& prefix, estimation::EstimatorSettings* c);
void bind(ConfigReader& r, const std::string& prefix, estimation::IdentifierSettings* c);
void bind(ConfigReader& r, const std::string& prefix, planner::PlannerSettings* c);
void bind(ConfigReader& r, const std::string& prefix, tracking::SmithSettings* c);
void bind(ConfigReader& r, const std::string& prefix, cascade::CascadeSettings* c);
// dds.*: every field of DdsSettings except period_s (= timing.ts_s); the cross-field rules
// (deadline vs. period, lease, discovery server address) are checked by the caller that
// knows the period (bind(..., SystemConfig*)).
void bind(ConfigReader& r, const std::string& prefix, dds::DdsSettings* c);
// viewer.*: kite-viewer's server address, port and per-client limits (ranges: ViewerLimits).
void bind(ConfigReader& r, const std::string& prefix, viewer::ViewerSettings* c);
// acquisition.*: the fields declared by hwlink::for_each_setting, with their ranges; the
// rules against timing.ts_s are checked by bind(..., SystemConfig*).
void bind(ConfigReader& r, const std::string& prefix, hwlink::LinkSettings* c);
// service.*: instance name and ownership strength (dds::InstanceSettings).
void bind(ConfigReader& r, const std::string& prefix, dds::InstanceSettings* c);
// Binds every section of SystemConfig under prefix ("" for the top level).
void bind(ConfigReader& r, const std::string& prefix, SystemConfig* c);

// The outcome of loading one configuration file.
template <class Config>
struct Loaded {
  Config config;                    // defaults where the file says nothing
  std::vector<ConfigError> errors;  // empty when the configuration is valid
  std::vector<BoundValue> values;   // every bound key and its effective value
  bool ok() const { return errors.empty(); }
};

// Loads `path`, applies the --set `overrides`, binds with bind(r, "", &config) (found by
// argument-dependent lookup, so any struct with a bind function works) and rejects unknown
// keys. Never throws; all problems are in .errors, each naming the file (or --set) that
// holds the offending value. `overlays` are merged over `path` in order
// (ConfigReader::merge_file) before the overrides.
// `after_bind(r, config)` adds checks that need more than the files (e.g. this host).
template <class Config, class AfterBind>
Loaded<Config> load_config(const std::string& path, const std::vector<std::string>& overlays,
                           const std::vector<std::string>& overrides, AfterBind after_bind) {
  Loaded<Config> out;
  ConfigReader r;
  // Every file is read and every value checked even when one file cannot be read or
  // parsed, so that one run reports every error of every file (each names its file).
  r.load_file(path);
  for (const auto& o : overlays) r.merge_file(o);
  r.apply_overrides(overrides);
  bind(r, "", &out.config);
  after_bind(r, out.config);
  r.check_unknown_keys();
  out.errors = r.errors();
  out.values = r.values();
  return out;
}

template <class Config>
Loaded<Config> load_config(const std::string& path, const std::vector<std::string>& overlays,
                           const std::vector<std::string>& overrides) {
  return load_config<Config>(path, overlays, overrides, [](ConfigReader&, const Config&) {});
}

Loaded<SystemConfig> load_system_config(const std::string& path,
                                        const std::vector<std::string>& overrides);
Loaded<SystemConfig> load_system_config(const std::string& path,
                                        const std::vector<std::string>& overlays,
                                        const std::vector<std::string>& overrides);
// The same, plus the rule that ties the `dds` section to this host: dds.allowed_addresses
// checked against `host` (check_host_addresses). A service about to create its participant
// passes local_interface_addresses(); a tool that only reads the files (kite-version,
// kite-fly, the render test of another host's map) uses the overloads above.
Loaded<SystemConfig> load_system_config(const std::string& path,
                                        const std::vector<std::string>& overlays,
                                        const std::vector<std::string>& overrides,
                                        const std::vector<InterfaceAddress>& host);

// "key: value" per line, for logs and --version style summaries.
std::string format_values(const std::vector<BoundValue>& values);

}  // namespace kite::config
