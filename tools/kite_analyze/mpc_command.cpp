// `kite-analyze mpc`: one guidance step of the path-following MPC (paper section 3, eq. 10)
// for a state, command history and parameters from the command line or a YAML file. Prints
// gamma_cmd, the optimal command sequence and its rates (Fig. 6), the delay and MPC
// predictions (Fig. 5) and the solver statistics; --dump-qp writes the QP data as JSON
// (format in docs/mpc.md). Command-line values override the YAML file.
#include "commands.hpp"
#include "config/yaml_file.hpp"
#include "mpc/path_following_mpc.hpp"
#include "planner/figure_eight.hpp"
#include "service/cli_checks.hpp"

#include <yaml-cpp/yaml.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iostream>
#include <limits>
#include <memory>
#include <sstream>
#include <type_traits>
#include <vector>

namespace kite::analyze {
namespace {

struct MpcOptions {
  model::ModelParams p;
  mpc::MpcSettings m;
  planner::PlannerSettings plan;
  std::string path_csv;  // optional reference from `kite-analyze plan --csv`
  // State: explicit (theta, phi) or a point of the reference plus an offset.
  double theta = std::numeric_limits<double>::quiet_NaN();
  double phi = std::numeric_limits<double>::quiet_NaN();
  int index = 0;
  double dtheta = 0.0, dphi = 0.0;
  std::vector<double> history;  // oldest to newest; empty: the reference's own history
  bool json = false;
  std::string dump_qp;
  std::string config;
};

nlohmann::json vec2(const model::Vec2& v) { return nlohmann::json::array({v(0), v(1)}); }
nlohmann::json bound(double b) {
  return mpc::MpcQp::is_bound(b) ? nlohmann::json(b) : nlohmann::json(nullptr);
}

planner::ReferencePath read_path_csv(const std::string& file, const MpcOptions& o) {
  std::ifstream in(file);
  if (!in) throw CommandError(kExitBadArguments, "--path-csv: cannot read '" + file + "'");
  planner::ReferencePath path;
  path.params = o.p;
  path.ts = o.m.ts;
  std::string line;
  int row = 0;
  while (std::getline(in, line)) {
    ++row;
    if (line.empty() || line[0] == '#' || line[0] == 'i') continue;
    std::stringstream ss(line);
    double i = 0, th = 0, ph = 0, g = 0;
    char c1 = 0, c2 = 0, c3 = 0;
    if (!(ss >> i >> c1 >> th >> c2 >> ph >> c3 >> g)) {
      throw CommandError(kExitBadArguments, "--path-csv: '" + file + "' line " +
                                                std::to_string(row) +
                                                ": expected i,theta,phi,gamma");
    }
    path.xi.emplace_back(th, ph);
    path.gamma.push_back(g);
  }
  path.omega = 2.0 * M_PI / (path.size() * path.ts);
  return path;
}

// YAML keys (all optional): params {K, t_d, v, r}, limits {l_r, l_m},
// state {theta, phi} or {index, dtheta, dphi}, history [oldest .. newest],
// planner {omega, theta_c, phi_c, b3}, path_csv, mpc {horizon, ts, constrained,
// delay_compensation, theta_min, theta_max, phi_min, phi_max}.
void load_yaml(const std::string& file, MpcOptions* o) {
  YAML::Node y;
  config::ConfigError err;
  if (!config::load_yaml_file(file, "--config", &y, &err)) {
    throw CommandError(kExitBadArguments, err.to_string());
  }
  const YAML::Node& cy = y;  // const access: operator[] must not insert keys
  auto get = [&](const char* sec, const char* key, auto* dst) {
    const YAML::Node s = cy[sec];
    if (!s || !s.IsMap()) return;
    const YAML::Node n = s[key];
    if (!n || n.IsNull()) return;
    try {
      *dst = n.as<std::remove_pointer_t<decltype(dst)>>();
    } catch (const std::exception&) {
      throw CommandError(kExitBadArguments,
                         "--config " + file + ": " + sec + "." + key + ": not a valid value");
    }
  };
  get("params", "K", &o->p.K);
  get("params", "t_d", &o->p.t_d);
  get("params", "v", &o->p.v);
  get("params", "r", &o->p.r);
  get("limits", "l_r", &o->m.l_r);
  get("limits", "l_m", &o->m.l_m);
  get("state", "theta", &o->theta);
  get("state", "phi", &o->phi);
  get("state", "index", &o->index);
  get("state", "dtheta", &o->dtheta);
  get("state", "dphi", &o->dphi);
  get("planner", "omega", &o->plan.omega);
  get("planner", "theta_c", &o->plan.theta_c);
  get("planner", "phi_c", &o->plan.phi_c);
  get("planner", "b3", &o->plan.harmonic3);
  get("mpc", "horizon", &o->m.horizon);
  get("mpc", "ts", &o->m.ts);
  get("mpc", "constrained", &o->m.constrained);
  get("mpc", "delay_compensation", &o->m.delay_compensation);
  get("mpc", "theta_min", &o->m.theta_min);
  get("mpc", "theta_max", &o->m.theta_max);
  get("mpc", "phi_min", &o->m.phi_min);
  get("mpc", "phi_max", &o->m.phi_max);
  if (cy["history"]) {
    try {
      o->history = cy["history"].as<std::vector<double>>();
    } catch (const std::exception&) {
      throw CommandError(kExitBadArguments,
                         "--config " + file + ": history: not a list of numbers");
    }
  }
  if (cy["path_csv"]) o->path_csv = cy["path_csv"].as<std::string>();
}

nlohmann::json dump_qp(const mpc::MpcQp& q) {
  nlohmann::json stages = nlohmann::json::array();
  for (int i = 0; i <= q.H; ++i) {
    const auto k = static_cast<std::size_t>(i);
    nlohmann::json s = {{"i", i}};
    if (i < q.H) {
      s["A"] = {{q.A[k](0, 0), q.A[k](0, 1)}, {q.A[k](1, 0), q.A[k](1, 1)}};
      s["B"] = {q.B[k](0), q.B[k](1)};
      s["c"] = vec2(q.c[k]);
      s["R"] = q.R[k](0);
      s["r"] = q.r[k](0);
      s["umin"] = bound(q.umin[k](0));
      s["umax"] = bound(q.umax[k](0));
      s["dumin"] = bound(q.dumin[k](0));
      s["dumax"] = bound(q.dumax[k](0));
    }
    s["Q"] = vec2(q.Q[k]);
    s["q"] = vec2(q.q[k]);
    if (i >= 1) {
      s["S"] = vec2(q.S[k]);
      s["s"] = vec2(q.s[k]);
      s["xmin"] = {bound(q.xmin[k](0)), bound(q.xmin[k](1))};
      s["xmax"] = {bound(q.xmax[k](0)), bound(q.xmax[k](1))};
    }
    stages.push_back(s);
  }
  return {{"format", "kite-ltv-qp/1"}, {"nx", 2},         {"nu", 1}, {"H", q.H}, {"x0", vec2(q.x0)},
          {"u_prev", q.u_prev(0)},     {"stages", stages}};
}

void run(MpcOptions o) {
  if (std::string e = o.m.validate(); !e.empty()) throw CommandError(kExitBadArguments, e);
  planner::ReferencePath path;
  if (!o.path_csv.empty()) {
    path = read_path_csv(o.path_csv, o);
  } else {
    o.plan.ts = o.m.ts;
    o.plan.l_m = o.m.l_m;
    const planner::PlanResult r = planner::plan(o.plan, o.p, o.m.l_r);
    if (!r.ok) throw CommandError(kExitAnalysisFailed, "planner: " + r.error);
    path = r.path;
  }
  mpc::PathFollowingMpc mpc;
  const int max_delay = mpc::kMaxDelaySteps;
  auto check = [](const std::string& e) {
    if (!e.empty()) throw CommandError(kExitBadArguments, e);
  };
  check(mpc.configure(o.m, max_delay, std::max(path.size(), o.m.horizon + 2)));
  check(mpc.set_params(o.p));
  check(mpc.set_reference(path, 1));
  const int d = mpc.delay_steps();
  const int n = path.size();
  const int j = path.wrap(o.index);

  model::Vec2 xi_k;
  if (std::isfinite(o.theta) || std::isfinite(o.phi)) {
    if (!std::isfinite(o.theta) || !std::isfinite(o.phi)) {
      throw CommandError(kExitBadArguments, "--theta and --phi must be given together");
    }
    xi_k = model::Vec2(o.theta, o.phi);
  } else {
    xi_k = path.xi[static_cast<std::size_t>(j)] + model::Vec2(o.dtheta, o.dphi);
  }
  if (o.history.empty()) {
    // The commands that put the kite on the path at point j: gamma*_j .. gamma*_{j+d-1}.
    for (int m = 0; m < std::max(d, 1); ++m) {
      o.history.push_back(path.gamma[static_cast<std::size_t>(path.wrap(j + m))]);
    }
  }
  check(mpc.set_history(o.history.data(), static_cast<int>(o.history.size())));

  const mpc::GuidanceOutput& out = mpc.step(0.0, xi_k);
  if (!o.dump_qp.empty()) {
    std::ofstream f(o.dump_qp);
    if (!f) throw CommandError(kExitBadArguments, "--dump-qp: cannot write '" + o.dump_qp + "'");
    f << std::setprecision(17) << dump_qp(mpc.last_qp()).dump(1) << "\n";
  }

  nlohmann::json ref = nlohmann::json::array(), gref = nlohmann::json::array();
  for (int i = 0; i <= o.m.horizon; ++i) {
    const auto k = static_cast<std::size_t>(path.wrap(out.ref_index + i));
    ref.push_back(vec2(path.xi[k]));
    if (i < o.m.horizon) gref.push_back(path.gamma[k]);
  }
  auto pts = [](const auto& v) {
    nlohmann::json a = nlohmann::json::array();
    for (const auto& x : v) a.push_back(vec2(x));
    return a;
  };
  auto nums = [](const auto& v) {
    nlohmann::json a = nlohmann::json::array();
    for (const double x : v) a.push_back(x);
    return a;
  };
  nlohmann::json j_out = {{"gamma_cmd", out.gamma_cmd},
                          {"status", mpc::to_string(out.status)},
                          {"ref_index", out.ref_index},
                          {"ref_distance", out.ref_distance},
                          {"delay_steps", d},
                          {"prev_command_clamped", out.prev_command_clamped},
                          {"xi_k", vec2(xi_k)},
                          {"xi_hat", vec2(out.xi_hat)},
                          {"delay_prediction", pts(out.delay_prediction)},
                          {"mpc_prediction", pts(out.mpc_prediction)},
                          {"reference", ref},
                          {"gamma_ref", gref},
                          {"gamma_sequence", nums(out.gamma_sequence)},
                          {"gamma_rate", nums(out.gamma_rate)},
                          {"path", {{"points", n}, {"omega", path.omega}, {"ts", path.ts}}},
                          {"limits", {{"l_r", o.m.l_r}, {"l_m", o.m.l_m}}},
                          {"qp",
                           {{"status", qp::to_string(out.qp.status)},
                            {"iterations", out.qp.iterations},
                            {"primal_residual", out.qp.primal_residual},
                            {"dual_residual", out.qp.dual_residual},
                            {"duality_gap", out.qp.duality_gap},
                            {"objective", out.qp.objective}}}};
  if (o.json) {
    std::cout << j_out.dump(2) << "\n";
  } else {
    std::cout << "gamma_cmd      " << out.gamma_cmd
              << " rad (gamma*_l = " << path.gamma[static_cast<std::size_t>(out.ref_index)] << ")\n"
              << "status         " << mpc::to_string(out.status) << "\n"
              << "ref_index      " << out.ref_index << " of " << n << ", distance "
              << out.ref_distance << " rad\n"
              << "delay_steps    " << d << "\n"
              << "qp             " << qp::to_string(out.qp.status) << ", " << out.qp.iterations
              << " iterations, objective " << out.qp.objective << "\n";
  }
  if (out.status != mpc::GuidanceStatus::kOk) {
    throw CommandError(kExitAnalysisFailed,
                       std::string("guidance step: ") + mpc::to_string(out.status));
  }
}

// A number option must be finite (NaN or inf would reach the core as "not given" or as an
// invalid state, exit 1); its range is the core's to check (MpcSettings, ModelParams).
template <class T>
void finite_if_floating(CLI::Option* opt, const T& /*value*/) {
  if constexpr (std::is_floating_point_v<T> || std::is_same_v<T, std::vector<double>>) {
    opt->check(kite::cli::finite());
  }
}

}  // namespace

void add_mpc_command(CLI::App& app) {
  auto o = std::make_shared<MpcOptions>();
  auto cli = std::make_shared<MpcOptions>();
  CLI::App* cmd =
      app.add_subcommand("mpc", "One guidance step of the path-following MPC (section 3)");
  cmd->add_option("--config", cli->config,
                  "YAML file with params/limits/state/history/planner/mpc keys");
  // Each option writes into `cli`; in the callback the values given on the command line
  // are copied over the YAML ones.
  std::vector<std::pair<CLI::Option*, std::function<void(MpcOptions&)>>> overrides;
  auto num = [&](const char* name, auto member, const char* help) {
    CLI::Option* opt = cmd->add_option(name, (*cli).*member, help);
    finite_if_floating(opt, (*cli).*member);
    overrides.emplace_back(opt, [cli, member](MpcOptions& dst) { dst.*member = (*cli).*member; });
  };
  num("--theta", &MpcOptions::theta,
      "elevation theta_k [rad] (with --phi; default: point --index)");
  num("--phi", &MpcOptions::phi, "azimuth phi_k [rad]");
  num("--index", &MpcOptions::index, "reference point the state starts from (default 0)");
  num("--dtheta", &MpcOptions::dtheta, "offset of theta from the reference point [rad]");
  num("--dphi", &MpcOptions::dphi, "offset of phi from the reference point [rad]");
  num("--history", &MpcOptions::history,
      "past commands gamma_cmd_{k-d}..gamma_cmd_{k-1} [rad], oldest first (default: the path's "
      "own)");
  num("--path-csv", &MpcOptions::path_csv, "reference path from `kite-analyze plan --csv`");
  auto sub = [&](const char* name, auto getter, const char* help) {
    using T = std::remove_reference_t<decltype(getter(*cli))>;
    auto holder = std::make_shared<T>();
    CLI::Option* opt = cmd->add_option(name, *holder, help);
    finite_if_floating(opt, *holder);
    overrides.emplace_back(opt, [holder, getter](MpcOptions& dst) { getter(dst) = *holder; });
  };
  sub(
      "--K", [](MpcOptions& x) -> double& { return x.p.K; }, "steering gain K [rad/(s m)]");
  sub(
      "--td", [](MpcOptions& x) -> double& { return x.p.t_d; }, "dead time t_d [s] (default 0.6)");
  sub(
      "--v", [](MpcOptions& x) -> double& { return x.p.v; },
      "tangential speed v [m/s] (default 25)");
  sub(
      "--r", [](MpcOptions& x) -> double& { return x.p.r; }, "line length r [m] (default 150)");
  sub(
      "--lr", [](MpcOptions& x) -> double& { return x.m.l_r; },
      "rate bound l_r [rad/s] (default 0.99)");
  sub(
      "--lm", [](MpcOptions& x) -> double& { return x.m.l_m; },
      "magnitude bound l_m [rad] (default 2.5)");
  sub(
      "--horizon", [](MpcOptions& x) -> int& { return x.m.horizon; }, "horizon H (default 30)");
  sub(
      "--omega", [](MpcOptions& x) -> double& { return x.plan.omega; },
      "planner cycle frequency [rad/s]");
  sub(
      "--theta-c", [](MpcOptions& x) -> double& { return x.plan.theta_c; },
      "planner crossing elevation [rad]");
  sub(
      "--phi-c", [](MpcOptions& x) -> double& { return x.plan.phi_c; },
      "planner symmetry azimuth [rad]");
  auto unconstrained = std::make_shared<bool>(false);
  auto no_delay = std::make_shared<bool>(false);
  CLI::Option* f1 =
      cmd->add_flag("--unconstrained", *unconstrained, "predecessor's unconstrained guidance");
  CLI::Option* f2 = cmd->add_flag("--no-delay", *no_delay, "no delay compensation (d = 0)");
  overrides.emplace_back(f1,
                         [unconstrained](MpcOptions& dst) { dst.m.constrained = !*unconstrained; });
  overrides.emplace_back(f2,
                         [no_delay](MpcOptions& dst) { dst.m.delay_compensation = !*no_delay; });
  cmd->add_flag("--json", cli->json, "print one JSON object");
  cmd->add_option("--dump-qp", cli->dump_qp,
                  "write the QP data (docs/mpc.md format) to this JSON file");
  cmd->callback([o, cli, overrides]() {
    MpcOptions opts = *o;
    if (!cli->config.empty()) load_yaml(cli->config, &opts);
    for (const auto& [opt, apply] : overrides) {
      if (opt->count() > 0) apply(opts);
    }
    opts.json = cli->json;
    opts.dump_qp = cli->dump_qp;
    run(opts);
  });
}

}  // namespace kite::analyze
