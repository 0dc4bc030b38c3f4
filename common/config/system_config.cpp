#include "config/system_config.hpp"

namespace kite::config {

void bind(ConfigReader& r, const std::string& prefix, TimingConfig* c) {
  bind_params(r, prefix, c);
}

// The declared sections: the ranges of for_each_param, then the library's own validate()
// for the rules between fields (its messages name the keys).
void bind(ConfigReader& r, const std::string& prefix, mpc::MpcSettings* c) {
  bind_params(r, prefix, c);
  r.add_validation(prefix, c->validate());
}

void bind(ConfigReader& r, const std::string& prefix, robust::RobustSettings* c) {
  bind_params(r, prefix, c);
  r.add_validation(prefix, c->validate(/*check_c0=*/false));
}

// --- The cores' settings structs, bound 1:1 (key = field name). -------------------------

namespace {

const auto kAny = Range<double>::any();
const auto kPositive = Range<double>::greater_than(0.0);
const auto kNonNegative = Range<double>::at_least(0.0);

// sim::for_each_field hands out double, bool, int, std::uint64_t and std::string fields.
struct SimBinder {
  ConfigReader& r;
  const std::string& prefix;
  void operator()(const char* key, double& v) const { r.get(join_key(prefix, key), &v); }
  void operator()(const char* key, bool& v) const { r.get(join_key(prefix, key), &v); }
  void operator()(const char* key, int& v) const { r.get(join_key(prefix, key), &v); }
  void operator()(const char* key, std::string& v) const { r.get(join_key(prefix, key), &v); }
  void operator()(const char* key, std::uint64_t& v) const {
    std::int64_t x = static_cast<std::int64_t>(v);
    if (r.get(join_key(prefix, key), &x, Range<std::int64_t>::at_least(0))) {
      v = static_cast<std::uint64_t>(x);
    }
  }
};

void bind_params(ConfigReader& r, const std::string& prefix, model::ModelParams* p) {
  r.get(join_key(prefix, "K"), &p->K, Range<double>::closed(-50.0, 50.0), "rad/(s m)");
  r.get(join_key(prefix, "t_d"), &p->t_d, Range<double>::closed(0.0, 2.0), "s");
  r.get(join_key(prefix, "v"), &p->v, kPositive, "m/s");
  r.get(join_key(prefix, "r"), &p->r, kPositive, "m");
}

}  // namespace

void bind(ConfigReader& r, const std::string& prefix, sim::SimSettings* c) {
  sim::for_each_field(*c, SimBinder{r, prefix});
  // validate() names "sim.<section>.<field>" itself.
  const std::string e = c->validate();
  if (!e.empty()) r.add_error(prefix, "", e);
}

void bind(ConfigReader& r, const std::string& prefix, estimation::EstimatorSettings* c) {
  auto k = [&](const char* name) { return join_key(prefix, name); };
  r.get(k("sigma_theta"), &c->sigma_theta, kPositive, "rad");
  r.get(k("sigma_phi"), &c->sigma_phi, kPositive, "rad");
  r.get(k("sigma_r"), &c->sigma_r, kPositive, "m");
  r.get(k("q_angle"), &c->q_angle, kPositive, "rad^2/s^5");
  r.get(k("q_r"), &c->q_r, kPositive, "m^2/s^3");
  r.get(k("theta_min"), &c->theta_min, kAny, "rad");
  r.get(k("theta_max"), &c->theta_max, kAny, "rad");
  r.get(k("phi_min"), &c->phi_min, kAny, "rad");
  r.get(k("phi_max"), &c->phi_max, kAny, "rad");
  r.get(k("r_min"), &c->r_min, kAny, "m");
  r.get(k("r_max"), &c->r_max, kAny, "m");
  r.get(k("innovation_gate"), &c->innovation_gate, kNonNegative, "sigma");
  r.get(k("max_consecutive_outliers"), &c->max_consecutive_outliers, Range<int>::at_least(1));
  r.get(k("max_gap_s"), &c->max_gap_s, kPositive, "s");
  r.get(k("omega_hold"), &c->omega_hold, kNonNegative, "rad/s");
  r.get(k("omega_full"), &c->omega_full, kPositive, "rad/s");
  r.get(k("use_turn_model"), &c->use_turn_model);
  r.get(k("q_turn"), &c->q_turn, kPositive, "rad^2/s^5");
  r.get(k("q_speed"), &c->q_speed, kPositive, "rad^2/s^3");
  r.get(k("q_position"), &c->q_position, kPositive, "rad^2/s");
  r.get(k("q_bridge"), &c->q_bridge, kPositive, "rad^2/s^3");
  r.get(k("turn_nis_limit"), &c->turn_nis_limit, kPositive);
  r.get(k("converge_samples"), &c->converge_samples, Range<int>::at_least(1), "samples");
  r.add_validation(prefix, c->validate());
}

void bind(ConfigReader& r, const std::string& prefix, estimation::IdentifierSettings* c) {
  auto k = [&](const char* name) { return join_key(prefix, name); };
  r.get(k("delay_min"), &c->delay_min, kPositive, "s");
  r.get(k("delay_max"), &c->delay_max, kPositive, "s");
  r.get(k("window_max_s"), &c->window_max_s, kPositive, "s");
  r.get(k("window_min_s"), &c->window_min_s, kPositive, "s");
  r.get(k("increment_horizon_s"), &c->increment_horizon_s, kPositive, "s");
  r.get_enum(k("heading_source"), &c->heading_source,
             {{"chord", estimation::HeadingSource::kChord},
              {"estimate", estimation::HeadingSource::kEstimate}});
  r.get(k("chord_half_span"), &c->chord_half_span, Range<int>{1, 100}, "samples");
  r.get(k("min_chord_rate"), &c->min_chord_rate, kPositive, "rad/s");
  r.get(k("center_azimuth"), &c->center_azimuth, Range<double>::closed(-1.6, 1.6), "rad");
  r.get(k("crossing_hysteresis"), &c->crossing_hysteresis, Range<double>::closed_open(0.0, 0.5),
        "rad");
  r.get(k("fallback_period_s"), &c->fallback_period_s, kNonNegative, "s");
  r.get(k("fit_bias"), &c->fit_bias);
  r.get(k("min_delta_std"), &c->min_delta_std, kNonNegative, "m");
  r.get(k("min_speed"), &c->min_speed, kNonNegative, "m/s");
  r.get(k("min_r2"), &c->min_r2, Range<double>::closed(0.0, 1.0));
  r.get(k("max_sharpness"), &c->max_sharpness, Range<double>::open_closed(0.0, 1.0));
  r.get(k("k_abs_min"), &c->k_abs_min, kNonNegative, "rad/(s m)");
  r.get(k("k_abs_max"), &c->k_abs_max, kPositive, "rad/(s m)");
  r.add_validation(prefix, c->validate());
}

void bind(ConfigReader& r, const std::string& prefix, planner::PlannerSettings* c) {
  bind_params(r, prefix, c);
  if (c->max_points > planner::kMaxMessagePoints) {  // the path travels in one DDS message
    r.add_error(join_key(prefix, "max_points"), std::to_string(c->max_points),
                "out of range, allowed [8, " + std::to_string(planner::kMaxMessagePoints) +
                    "] points (the bound of idl/reference_path.idl)");
  }
  r.add_validation(prefix, c->validate());
}

void bind(ConfigReader& r, const std::string& prefix, tracking::SmithSettings* c) {
  bind_params(r, prefix, c);
  r.add_validation(prefix, c->validate());
}

void bind(ConfigReader& r, const std::string& prefix, cascade::CascadeSettings* c) {
  auto k = [&](const char* name) { return join_key(prefix, name); };
  bind_params(r, k("initial"), &c->initial);
  r.get_enum(k("c0_policy"), &c->c0_policy,
             {{"robust_stability_max", cascade::C0Policy::kRobustStabilityMax},
              {"maximise_lr", cascade::C0Policy::kMaximiseLr}});
  r.get(k("cautious_start"), &c->cautious_start);
  r.get(k("plausible_K_min"), &c->plausible_K_min, Range<double>::closed(-100.0, 100.0),
        "rad/(s m)");
  r.get(k("plausible_K_max"), &c->plausible_K_max, Range<double>::closed(-100.0, 100.0),
        "rad/(s m)");
  r.get(k("plausible_t_d_min"), &c->plausible_t_d_min, kPositive, "s");
  r.get(k("plausible_t_d_max"), &c->plausible_t_d_max, kPositive, "s");
  r.get(k("c0_margin"), &c->c0_margin, Range<double>::open_closed(0.0, 1.0));
  r.get(k("l_r_max"), &c->l_r_max, kPositive, "rad/s");
  r.get(k("l_r_min"), &c->l_r_min, kPositive, "rad/s");
  r.get(k("path_rate_fraction"), &c->path_rate_fraction, Range<double>::open_closed(0.0, 1.0));
  r.get(k("path_width_rad"), &c->path_width_rad, Range<double>::closed(0.0, 3.0), "rad");
  r.get(k("path_lift_margin_rad"), &c->path_lift_margin_rad, Range<double>::closed(0.0, 0.5),
        "rad");
  r.get(k("rate_bound"), &c->rate_bound);
  r.get(k("adapt"), &c->adapt);
  r.get(k("min_quality"), &c->min_quality, Range<double>::closed(0.0, 1.0));
  r.get(k("guidance_timeout_s"), &c->guidance_timeout_s, kPositive, "s");
  r.get(k("state_timeout_s"), &c->state_timeout_s, kPositive, "s");
  r.get(k("state_bridge_s"), &c->state_bridge_s, kPositive, "s");
  r.get(k("state_fault_s"), &c->state_fault_s, kPositive, "s");
  r.get(k("resume_blend_s"), &c->resume_blend_s, kNonNegative, "s");
  r.get(k("gravity_turn_tau_s"), &c->gravity_turn_tau_s, kNonNegative, "s");
  r.get(k("command_future_s"), &c->command_future_s, kPositive, "s");
  r.get(k("stamp_future_s"), &c->stamp_future_s, kPositive, "s");
  r.get(k("stamp_resync_samples"), &c->stamp_resync_samples, Range<int>{2, 1000}, "samples");
  r.get(k("safe_heading_rad"), &c->safe_heading_rad, Range<double>::closed(-1.5, 1.5), "rad");
  r.get(k("safe_heading_rate"), &c->safe_heading_rate, kPositive, "rad/s");
  r.get(k("min_elevation_rad"), &c->min_elevation_rad, Range<double>::closed(0.0, 1.0), "rad");
  r.get(k("ground_release_rad"), &c->ground_release_rad, Range<double>::closed(0.0, 0.5), "rad");
  r.get(k("ground_turn_authority"), &c->ground_turn_authority,
        Range<double>::open_closed(0.0, 1.0));
  r.get(k("excitation_m"), &c->excitation_m, Range<double>::closed(0.0, 0.2), "m");
  r.get(k("excitation_bit_s"), &c->excitation_bit_s, kPositive, "s");
  r.add_validation(prefix, c->validate());
}

namespace {

// Each element a bindable unicast IPv4 address (dds::is_bindable_ipv4), no duplicates.
void check_addresses(ConfigReader& r, const std::string& key, const std::vector<std::string>& v) {
  for (std::size_t i = 0; i < v.size(); ++i) {
    const std::string k = key + "[" + std::to_string(i) + "]";
    if (!dds::is_bindable_ipv4(v[i])) {
      r.add_error(k, v[i],
                  "not a unicast IPv4 address (0.0.0.0, multicast, broadcast and host names are "
                  "refused)");
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (v[j] == v[i]) r.add_error(k, v[i], "listed twice");
    }
  }
}

}  // namespace

void bind(ConfigReader& r, const std::string& prefix, dds::DdsSettings* c) {
  auto k = [&](const char* name) { return join_key(prefix, name); };
  std::int64_t domain = c->domain_id;
  if (r.get(k("domain_id"), &domain, Range<std::int64_t>{0, 232})) {
    c->domain_id = static_cast<std::uint32_t>(domain);
  }
  if (r.get(k("allowed_addresses"), &c->allowed_addresses, SizeRange{1, 64})) {
    check_addresses(r, k("allowed_addresses"), c->allowed_addresses);
  }
  if (r.get(k("initial_peers"), &c->initial_peers, SizeRange{0, 64})) {
    check_addresses(r, k("initial_peers"), c->initial_peers);
  }
  r.get(k("shared_memory"), &c->shared_memory);
  r.get(k("data_sharing"), &c->data_sharing);
  std::int64_t peers = c->max_initial_peers_range;
  if (r.get(k("max_initial_peers_range"), &peers, Range<std::int64_t>{1, 120}, "participants")) {
    c->max_initial_peers_range = static_cast<std::uint32_t>(peers);
  }
  r.get(k("lease_duration_s"), &c->lease_duration_s, Range<double>::closed(0.5, 60.0), "s");
  r.get(k("announcement_period_s"), &c->announcement_period_s, Range<double>::closed(0.05, 60.0),
        "s");
  std::int64_t rcvbuf = c->socket_receive_buffer_bytes;
  if (r.get(k("socket_receive_buffer_bytes"), &rcvbuf, Range<std::int64_t>{0, 67108864}, "B")) {
    c->socket_receive_buffer_bytes = static_cast<std::uint32_t>(rcvbuf);  // 1..65535: validate()
  }
  r.get(k("deadline_s"), &c->deadline_s, Range<double>::open(0.0, 2.0), "s");
  r.get(k("reliable_topics"), &c->reliable_topics, SizeRange{0, 8});  // Participant::create
  auto& ds = c->discovery_server;
  const std::string dsk = k("discovery_server");
  r.get(join_key(dsk, "enabled"), &ds.enabled);
  r.get(join_key(dsk, "address"), &ds.address);
  std::int64_t port = ds.port;
  if (r.get(join_key(dsk, "port"), &port, Range<std::int64_t>{1024, 65535})) {
    ds.port = static_cast<std::uint16_t>(port);
  }
  std::int64_t id = ds.server_id;
  if (r.get(join_key(dsk, "server_id"), &id, Range<std::int64_t>{0, 255})) {
    ds.server_id = static_cast<std::uint32_t>(id);
  }
  r.get(join_key(dsk, "super_client"), &ds.super_client);
  auto& sec = c->security;
  const std::string sk = k("security");
  r.get(join_key(sk, "enabled"), &sec.enabled);
  r.get(join_key(sk, "keystore"), &sec.keystore);
  r.get(join_key(sk, "identity"), &sec.identity);
  if (sec.enabled && sec.keystore.empty()) {
    r.add_error(join_key(sk, "keystore"), "",
                "empty while dds.security.enabled is true: give "
                "the keystore directory (deploy/security/kite-keystore init DIR)");
  }
}

void bind(ConfigReader& r, const std::string& prefix, viewer::ViewerSettings* c) {
  using L = viewer::ViewerLimits;
  auto k = [&](const char* name) { return join_key(prefix, name); };
  if (r.get(k("address"), &c->address) && !viewer::is_unicast_ipv4(c->address)) {
    r.add_error(k("address"), c->address,
                "not a unicast IPv4 address (0.0.0.0, multicast, broadcast and host names are "
                "refused)");
  }
  std::int64_t port = c->port;
  if (r.get(k("port"), &port, Range<std::int64_t>{L::kPortMin, L::kPortMax})) {
    c->port = static_cast<std::uint16_t>(port);
  }
  r.get(k("max_clients"), &c->max_clients, Range<int>{L::kClientsMin, L::kClientsMax}, "clients");
  r.get(k("queue_messages"), &c->queue_messages,
        Range<int>{L::kQueueMessagesMin, L::kQueueMessagesMax}, "messages");
  r.get(k("queue_bytes"), &c->queue_bytes,
        Range<std::int64_t>{L::kQueueBytesMin, L::kQueueBytesMax}, "bytes");
  r.get(k("stall_timeout_s"), &c->stall_timeout_s,
        Range<double>::closed(L::kStallMin, L::kStallMax), "s");
  r.get(k("max_request_bytes"), &c->max_request_bytes,
        Range<std::int64_t>{L::kRequestMin, L::kRequestMax}, "bytes");
  r.get(k("json_rate_hz"), &c->json_rate_hz,
        Range<double>::closed(L::kJsonRateMin, L::kJsonRateMax), "Hz");
}

void bind(ConfigReader& r, const std::string& prefix, dds::InstanceSettings* c) {
  const std::string ik = join_key(prefix, "instance");
  if (r.get(ik, &c->instance)) {
    if (auto e = dds::check_instance_name(c->instance); !e.empty()) {
      r.add_error(ik, c->instance, e);
    }
  }
  r.get(join_key(prefix, "ownership_strength"), &c->ownership_strength,
        Range<int>{0, dds::InstanceSettings::kMaxOwnershipStrength});
}

void SystemConfig::resolve_shared() {
  const double ts = timing.ts_s;
  mpc.ts = ts;
  planner.ts = ts;
  smith.ts = ts;
  identifier.ts = ts;
  cascade.ts = ts;
  dds.period_s = ts;
  acquisition.frame_period_s = ts;
  planner.l_m = mpc.l_m;
  robust.l_m = mpc.l_m;
  identifier.initial = cascade.initial;
  robust.K = cascade.initial.K;
  robust.t_d = cascade.initial.t_d;
  dds.ownership_strength = static_cast<uint32_t>(service.ownership_strength);
}

namespace {
struct LinkBinder {
  ConfigReader& r;
  const std::string& prefix;
  void operator()(const hwlink::SettingSpec& s, double& v) const {
    r.get(join_key(prefix, s.key), &v, Range<double>::closed(s.min, s.max), s.unit);
  }
  void operator()(const hwlink::SettingSpec& s, int& v) const {
    r.get(join_key(prefix, s.key), &v, Range<int>{static_cast<int>(s.min), static_cast<int>(s.max)},
          s.unit);
  }
};
}  // namespace

void bind(ConfigReader& r, const std::string& prefix, hwlink::LinkSettings* c) {
  hwlink::for_each_setting(*c, LinkBinder{r, prefix});
}

namespace {

// planner.theta_max <= mpc.theta_max_rad, planner.phi_min >= mpc.phi_min_rad and
// planner.phi_max <= mpc.phi_max_rad, reported on the planner key. Not the elevation floor:
// the shipped mpc.theta_min_rad (0.2) is above planner.theta_min (0.1) on purpose, the soft
// bound lifting the kite where the path dips below it (mpc/mpc_settings.hpp).
void check_planner_inside_mpc(ConfigReader& r, const std::string& prefix, const SystemConfig& c) {
  struct Pair {
    const char* planner_key;
    double planner;
    const char* mpc_key;
    double mpc;
    bool lower;  // true: planner >= mpc
  };
  const Pair pairs[] = {
      {"theta_max", c.planner.theta_max, "theta_max_rad", c.mpc.theta_max, false},
      {"phi_min", c.planner.phi_min, "phi_min_rad", c.mpc.phi_min, true},
      {"phi_max", c.planner.phi_max, "phi_max_rad", c.mpc.phi_max, false},
  };
  for (const Pair& p : pairs) {
    const bool ok = p.lower ? p.planner >= p.mpc : p.planner <= p.mpc;
    if (ok) continue;
    const std::string mpc_key = join_key(join_key(prefix, "mpc"), p.mpc_key);
    r.add_error(join_key(join_key(prefix, "planner"), p.planner_key), format_number(p.planner),
                std::string("must be ") + (p.lower ? ">= " : "<= ") + mpc_key + " = " +
                    format_number(p.mpc) +
                    ": the planned path must lie inside the MPC's soft bounds");
  }
}

}  // namespace

void bind(ConfigReader& r, const std::string& prefix, SystemConfig* c) {
  config::bind(r, join_key(prefix, "timing"), &c->timing);
  config::bind(r, join_key(prefix, "mpc"), &c->mpc);
  config::bind(r, join_key(prefix, "robust"), &c->robust);
  config::bind(r, join_key(prefix, "sim"), &c->sim);
  config::bind(r, join_key(prefix, "estimator"), &c->estimator);
  config::bind(r, join_key(prefix, "identifier"), &c->identifier);
  config::bind(r, join_key(prefix, "planner"), &c->planner);
  config::bind(r, join_key(prefix, "smith"), &c->smith);
  config::bind(r, join_key(prefix, "cascade"), &c->cascade);
  config::bind(r, join_key(prefix, "service"), &c->service);
  c->resolve_shared();  // timing.ts_s, mpc.lm_rad, cascade.initial, the strength into every core
  const std::size_t errors_before_dds = r.errors().size();
  config::bind(r, join_key(prefix, "dds"), &c->dds);
  config::bind(r, join_key(prefix, "viewer"), &c->viewer);
  // The rules between dds keys and timing.ts_s (messages name the dds.* keys), once every
  // dds key is well-formed on its own.
  if (r.errors().size() == errors_before_dds) r.add_validation("", c->dds_settings().validate());
  const std::size_t errors_before_link = r.errors().size();
  config::bind(r, join_key(prefix, "acquisition"), &c->acquisition);
  if (r.errors().size() == errors_before_link) {
    r.add_validation(join_key(prefix, "acquisition"), c->link_settings().validate());
  }
  // Cross-section rules: the planner's bounds inside the MPC's soft bounds (but the
  // elevation floor, see check_planner_inside_mpc) and the Smith predictor must hold the
  // longest identified delay.
  check_planner_inside_mpc(r, prefix, *c);
  if (c->identifier.delay_max > c->smith.t_d_max) {
    r.add_error(join_key(prefix, "identifier.delay_max"), format_number(c->identifier.delay_max),
                "must be <= smith.t_d_max = " + format_number(c->smith.t_d_max));
  }
  // Ground protection (docs/mpc.md): the stated minimum lies below the MPC's soft bound and
  // not above the planner's path bound, so that path following and the soft bound act first.
  const double min_el = c->cascade.min_elevation_rad;
  if (min_el > 0.0 && !(min_el < c->mpc.theta_min && min_el <= c->planner.theta_min)) {
    r.add_error(join_key(prefix, "cascade.min_elevation_rad"), format_number(min_el),
                "must be < mpc.theta_min_rad = " + format_number(c->mpc.theta_min) +
                    " and <= planner.theta_min = " + format_number(c->planner.theta_min));
  }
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

Loaded<SystemConfig> load_system_config(const std::string& path,
                                        const std::vector<std::string>& overlays,
                                        const std::vector<std::string>& overrides,
                                        const std::vector<InterfaceAddress>& host) {
  return load_config<SystemConfig>(
      path, overlays, overrides, [&host](ConfigReader& r, const SystemConfig& c) {
        check_host_addresses(r, "dds.allowed_addresses", c.dds.allowed_addresses, host);
      });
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
