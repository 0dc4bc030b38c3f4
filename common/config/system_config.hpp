// The configuration of the whole ground station: one plain struct per section, each with
// the paper's defaults, bound from config/default.yaml (+ --set overrides) and validated
// once at start-up, before any DDS entity exists.
//
// Adding a key to a declared section (mpc, robust, planner, smith, timing) is one line in
// the library's for_each_param (param/param.hpp: key, range, unit; the default is the
// field's initialiser) plus its default in config/default.yaml: the binder
// (bind_params) and the library's validate() both derive from it.
// Adding a section: the core's settings struct with a for_each_param beside it, a member in
// SystemConfig, one bind line in bind(..., SystemConfig*), its keys in config/default.yaml.
// Keys name their unit (ts_s, lm_rad); the unit of each range is printed in errors.
#pragma once

#include "cascade/cascade_settings.hpp"
#include "config/config_reader.hpp"
#include "config/host_addresses.hpp"
#include "config/param_binder.hpp"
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

template <class F>
void for_each_param(TimingConfig& s, F&& f) {
  f(param::open_closed("ts_s", 0.0, 1.0, "s"), s.ts_s);
}

// The cores' own settings structs are bound directly (no second copy of a parameter): mpc,
// robust, planner and smith from their declarations (for_each_param beside each struct,
// config/param_binder.hpp); sim (kite::sim::SimSettings, the scenario files), estimator,
// identifier, cascade by their bind functions below, key = field name. Shared quantities
// have one key only and are copied into every core by resolve_shared(), once, at the end
// of bind(): the control period timing.ts_s (every core's ts, dds.period_s,
// acquisition.frame_period_s), l_m = mpc.lm_rad (planner, robust), the initial parameters
// cascade.initial (identifier, robust K and t_d).
struct SystemConfig {
  TimingConfig timing;
  mpc::MpcSettings mpc;           // section `mpc`: the keys of mpc::for_each_param
  robust::RobustSettings robust;  // section `robust`: the keys of robust::for_each_param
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

  SystemConfig() { resolve_shared(); }
  // Copies the shared keys (timing.ts_s, mpc.lm_rad, cascade.initial) into every core's
  // settings: the one place they are resolved.
  void resolve_shared();

  // The core settings with the shared keys filled in (ts, l_m, initial parameters).
  const mpc::MpcSettings& mpc_settings() const { return mpc; }
  const robust::RobustSettings& robust_settings() const { return robust; }
  const planner::PlannerSettings& planner_settings() const { return planner; }
  const tracking::SmithSettings& smith_settings() const { return smith; }
  const estimation::IdentifierSettings& identifier_settings() const { return identifier; }
  const cascade::CascadeSettings& cascade_settings() const { return cascade; }
  // The participant settings of every service (period_s = timing.ts_s).
  const dds::DdsSettings& dds_settings() const { return dds; }
  // The link receiver's settings (frame_period_s = timing.ts_s).
  const hwlink::LinkSettings& link_settings() const { return acquisition; }
};

void bind(ConfigReader& r, const std::string& prefix, TimingConfig* c);
void bind(ConfigReader& r, const std::string& prefix, mpc::MpcSettings* c);
void bind(ConfigReader& r, const std::string& prefix, robust::RobustSettings* c);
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
