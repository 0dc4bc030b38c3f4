// `kite-analyze plan`: the closed figure-of-eight reference of paper section 2.1 for given
// model parameters; prints its figures and optionally writes its points.
#include "commands.hpp"
#include "planner/figure_eight.hpp"
#include "service/cli_checks.hpp"

#include <nlohmann/json.hpp>

#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <memory>

namespace kite::analyze {
namespace {

struct PlanOptions {
  planner::PlannerSettings s;
  model::ModelParams p;
  double l_r = std::numeric_limits<double>::infinity();
  double width = 0.0;
  bool adaptive = false;
  bool json = false;
  std::string csv;
};

void run(const PlanOptions& o) {
  planner::PlannerSettings s = o.s;
  if (o.width > 0.0) {
    const planner::OmegaChoice c = planner::omega_for_width(s, o.p, o.width);
    if (!c.ok) throw CommandError(kExitAnalysisFailed, c.error);
    s.omega = c.omega;
  }
  const planner::PlanResult r =
      o.adaptive ? planner::plan_adaptive(s, o.p, o.l_r) : planner::plan(s, o.p, o.l_r);
  if (!r.ok) {
    const std::string e = s.validate();
    throw CommandError(e.empty() ? kExitAnalysisFailed : kExitBadArguments, r.error);
  }
  if (!o.csv.empty()) {
    std::ofstream out(o.csv);
    if (!out) throw CommandError(kExitBadArguments, "--csv: cannot write '" + o.csv + "'");
    out << "i,theta,phi,gamma\n" << std::setprecision(17);
    for (int i = 0; i < r.path.size(); ++i) {
      out << i << ',' << r.path.xi[i](0) << ',' << r.path.xi[i](1) << ',' << r.path.gamma[i]
          << '\n';
    }
  }
  nlohmann::json j = {{"omega", r.path.omega},
                      {"points", r.path.size()},
                      {"ts", r.path.ts},
                      {"amplitude", r.amplitude},
                      {"gamma_peak", r.gamma_peak},
                      {"rate_peak", r.rate_peak},
                      {"closure_error", r.closure_error},
                      {"width", r.width},
                      {"height", r.height},
                      {"theta_cross", r.theta_cross}};
  if (o.json) {
    std::cout << j.dump(2) << "\n";
  } else {
    for (auto it = j.begin(); it != j.end(); ++it) {
      std::cout << std::left << std::setw(15) << it.key() << it.value() << "\n";
    }
  }
}

}  // namespace

void add_plan_command(CLI::App& app) {
  auto o = std::make_shared<PlanOptions>();
  CLI::App* cmd = app.add_subcommand("plan", "Closed figure-of-eight reference (section 2.1)");
  cmd->add_option("--omega", o->s.omega, "cycle frequency omega* [rad/s]")->capture_default_str();
  cmd->add_option("--width", o->width,
                  "azimuth range [rad]: choose omega* for it (overrides --omega)")
      ->check(kite::cli::finite_at_least(0.0, "rad"));
  cmd->add_option("--theta-c", o->s.theta_c, "elevation of the crossing [rad]")
      ->capture_default_str();
  cmd->add_option("--phi-c", o->s.phi_c, "azimuth of the symmetry axis [rad]")
      ->capture_default_str();
  cmd->add_option("--b3", o->s.harmonic3, "third-harmonic shape b3")->capture_default_str();
  cmd->add_option("--ts", o->s.ts, "step Ts [s]")->capture_default_str();
  cmd->add_option("--lm", o->s.l_m, "bound on |gamma*| [rad]")->capture_default_str();
  // The ranges of the planner's settings are checked by PlannerSettings::validate (exit 2);
  // these three are not planner settings: checked here.
  cmd->add_option("--lr", o->l_r, "bound on the heading rate [rad/s] (default: none)")
      ->check(kite::cli::positive("rad/s"));
  cmd->add_option("--v", o->p.v, "tangential speed v [m/s]")
      ->check(kite::cli::positive("m/s"))
      ->capture_default_str();
  cmd->add_option("--r", o->p.r, "line length r [m]")
      ->check(kite::cli::positive("m"))
      ->capture_default_str();
  cmd->add_flag("--adaptive", o->adaptive, "cap omega* at the largest flyable for --lr");
  cmd->add_flag("--json", o->json, "print one JSON object");
  cmd->add_option("--csv", o->csv, "write the points (i, theta, phi, gamma) to this CSV file");
  cmd->callback([o]() { run(*o); });
}

}  // namespace kite::analyze
