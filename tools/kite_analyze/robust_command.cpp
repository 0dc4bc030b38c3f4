// `kite-analyze robust`: tracking limits of the Smith predictor (paper section 2.2, appendix A).
// Prints the largest l_r of the sufficient condition (9) and of the exact condition (8) for the
// given C0, the robust-stability bound on C0, and the C0 that maximises l_r; --csv writes the
// curves of paper Fig. 3.
#include "commands.hpp"
#include "robust/robust_analysis.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <memory>

namespace kite::analyze {
namespace {

struct RobustOptions {
  robust::RobustSettings s;
  robust::GridSettings g;
  double l_r_curves = 0.0;  // [rad/s] l_r of the CSV curves; 0 = lr_max of (9)
  bool json = false;
  std::string csv;
};

nlohmann::json number_or_null(bool ok, double v) {
  return ok ? nlohmann::json(v) : nlohmann::json(nullptr);
}

void write_csv(const std::string& path, const robust::RobustSettings& s, double l_r,
               const robust::GridSettings& g) {
  std::ofstream out(path);
  if (!out) throw CommandError(kExitBadArguments, "--csv: cannot write '" + path + "'");
  out << "# kite-analyze robust: paper Fig. 3 curves, K=" << s.K << " t_d=" << s.t_d
      << " C0=" << s.C0 << " dK_rel=" << s.dK_rel << " dtd_rel=" << s.dtd_rel << " b_e=" << s.b_e
      << " l_m=" << s.l_m << " l_r=" << l_r << "\n";
  out << "omega,S0,T0,inv_Wp,inv_Wm,rhs9,exact8,bound_appA\n";
  out << std::setprecision(10);
  for (const robust::FrequencyPoint& p : robust::curves(s, l_r, g)) {
    out << p.w << ',' << p.s0 << ',' << p.t0 << ',' << p.inv_wp << ',' << p.inv_wm << ',' << p.rhs9
        << ',' << p.exact8 << ',' << p.bound_a << '\n';
  }
  if (!out) throw CommandError(kExitAnalysisFailed, "--csv: write to '" + path + "' failed");
}

void run(const RobustOptions& o) {
  std::string error = o.s.validate();
  if (error.empty()) error = o.g.validate();
  if (error.empty() && (!std::isfinite(o.l_r_curves) || o.l_r_curves < 0.0)) {
    error = "--lr must be a finite value >= 0 rad/s (0: use lr_max)";
  }
  if (!error.empty()) throw CommandError(kExitBadArguments, error);

  const robust::SearchResult rs = robust::c0_max_robust_stability(o.s, o.g);
  const robust::SearchResult lr9 = robust::lr_max_sufficient(o.s, o.g);
  const robust::SearchResult lr8 = robust::lr_max_exact(o.s, o.g);
  const robust::GainChoice best9 = robust::c0_maximising_lr(o.s, o.g, false);
  const robust::GainChoice best8 = robust::c0_maximising_lr(o.s, o.g, true);
  const robust::Peak rs_peak = robust::peak_robust_stability(o.s, o.g);

  nlohmann::json j;
  j["inputs"] = {{"K", o.s.K},           {"t_d", o.s.t_d},         {"C0", o.s.C0},
                 {"dK_rel", o.s.dK_rel}, {"dtd_rel", o.s.dtd_rel}, {"b_e", o.s.b_e},
                 {"l_m", o.s.l_m}};
  j["grid"] = {{"w_min", o.g.w_min},
               {"w_max", o.g.w_max},
               {"points", o.g.points},
               {"refine_peaks", o.g.refine_peaks},
               {"rel_tol", o.g.rel_tol}};
  j["lr_max"] = number_or_null(lr9.ok, lr9.value);
  j["lr_max_binding_w"] = number_or_null(lr9.ok, lr9.peak_w);
  j["lr_max_exact"] = number_or_null(lr8.ok, lr8.value);
  j["lr_max_exact_binding_w"] = number_or_null(lr8.ok, lr8.peak_w);
  j["C0_max_rs"] = number_or_null(rs.ok, rs.value);
  j["C0_max_rs_binding_w"] = number_or_null(rs.ok, rs.peak_w);
  j["robust_stability_peak"] = rs_peak.value;  // max |W_m T0| for the given C0
  j["C0_best"] = number_or_null(best9.ok, best9.C0);
  j["lr_at_C0_best"] = number_or_null(best9.ok, best9.l_r);
  j["C0_best_exact"] = number_or_null(best8.ok, best8.C0);
  j["lr_exact_at_C0_best_exact"] = number_or_null(best8.ok, best8.l_r);
  j["units"] = {{"lr", "rad/s"}, {"C0", "m/rad"}, {"w", "rad/s"}};
  nlohmann::json errors = nlohmann::json::array();
  for (const std::string* e : {&rs.error, &lr9.error, &lr8.error, &best9.error, &best8.error}) {
    if (!e->empty() && std::find(errors.begin(), errors.end(), *e) == errors.end()) {
      errors.push_back(*e);
    }
  }
  j["errors"] = errors;

  if (!o.csv.empty()) {
    const double l_r = o.l_r_curves > 0.0 ? o.l_r_curves : (lr9.ok ? lr9.value : 0.0);
    if (!(l_r > 0.0)) {
      throw CommandError(kExitAnalysisFailed, "--csv: no l_r to draw the curves for: " + lr9.error);
    }
    write_csv(o.csv, o.s, l_r, o.g);
    j["csv"] = {{"file", o.csv}, {"l_r", l_r}};
  }

  if (o.json) {
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << std::setprecision(6);
    std::cout << "lr_max (9)        " << j["lr_max"]
              << " rad/s  (binding at w = " << j["lr_max_binding_w"] << " rad/s)\n"
              << "lr_max_exact (8)  " << j["lr_max_exact"] << " rad/s\n"
              << "C0_max_rs         " << j["C0_max_rs"]
              << " m/rad  (max |W_m T0| for C0 = " << o.s.C0 << ": " << rs_peak.value << ")\n"
              << "C0_best (9)       " << j["C0_best"] << " m/rad  -> l_r " << j["lr_at_C0_best"]
              << " rad/s\n"
              << "C0_best (8)       " << j["C0_best_exact"] << " m/rad  -> l_r "
              << j["lr_exact_at_C0_best_exact"] << " rad/s\n";
    for (const auto& e : errors) std::cout << "note: " << e.get<std::string>() << "\n";
  }
  if (!lr9.ok || !lr8.ok) {
    throw CommandError(kExitAnalysisFailed, lr9.ok ? lr8.error : lr9.error);
  }
}

}  // namespace

void add_robust_command(CLI::App& app) {
  auto o = std::make_shared<RobustOptions>();
  CLI::App* cmd = app.add_subcommand(
      "robust", "Tracking limits of the Smith predictor: l_r of (9) and (8), C0 bounds (Fig. 3)");
  cmd->add_option("--K", o->s.K, "steering gain K [rad/(s m)]")->capture_default_str();
  cmd->add_option("--td", o->s.t_d, "dead time t_d [s]")->capture_default_str();
  cmd->add_option("--C0", o->s.C0, "nominal gain C0 [m/rad], sign of K")->capture_default_str();
  cmd->add_option("--dK-rel", o->s.dK_rel, "relative gain uncertainty dK/|K|")
      ->capture_default_str();
  cmd->add_option("--dtd-rel", o->s.dtd_rel, "relative delay uncertainty dt_d/t_d")
      ->capture_default_str();
  cmd->add_option("--be", o->s.b_e, "largest shifted tracking error b_e [rad]")
      ->capture_default_str();
  cmd->add_option("--lm", o->s.l_m, "bound on |gamma_cmd| l_m [rad]")->capture_default_str();
  cmd->add_option("--lr", o->l_r_curves, "l_r of the --csv curves [rad/s]; 0 = lr_max of (9)")
      ->capture_default_str();
  cmd->add_option("--w-min", o->g.w_min, "lowest grid frequency [rad/s]")->capture_default_str();
  cmd->add_option("--w-max", o->g.w_max, "highest grid frequency [rad/s]")->capture_default_str();
  cmd->add_option("--points", o->g.points, "log-spaced grid points")->capture_default_str();
  cmd->add_option("--tol", o->g.rel_tol, "relative tolerance of the bisections")
      ->capture_default_str();
  cmd->add_flag("--json", o->json, "print one JSON object");
  cmd->add_option("--csv", o->csv, "write the Fig. 3 curves to this CSV file");
  cmd->callback([o]() { run(*o); });
}

}  // namespace kite::analyze
