// kite-fly: the whole cascade in one process against the simulated kite, faster than real
// time (issue 4, items 5 and 6). See tools/kite_fly/README.md.
//
//   kite-fly --scenario config/scenarios/paper_reelout.yaml --out DIR [--set key=value]...
//   kite-fly --ablation --scenario ... --out DIR
//
// Exit codes: 0 run completed (also when the kite crashed: see summary.json "crashed"),
// 1 runtime failure (a core refused the configuration, files not writable), 2 bad config or
// command line.
#include "flight.hpp"
#include "output.hpp"

#include "config/system_config.hpp"
#include "service/cli_checks.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#ifndef KITE_SOURCE_DIR
#define KITE_SOURCE_DIR "."
#endif

int main(int argc, char** argv) {
  CLI::App app{
      "kite-fly: estimator, planner, MPC guidance and tracking loop against the kite "
      "simulator in one process"};
  std::string config_path = std::string(KITE_SOURCE_DIR) + "/config/default.yaml";
  std::string scenario;
  std::vector<std::string> overrides;
  std::string out_dir;
  bool ablation = false;
  bool quiet = false;
  double duration = 0.0;
  std::vector<double> snapshots{20.0, 150.0, 280.0};
  app.add_option("--config", config_path, "base configuration (default: config/default.yaml)");
  app.add_option("--scenario", scenario, "scenario overlay (config/scenarios/*.yaml)");
  app.add_option("--set", overrides, "key=value override (repeatable)");
  app.add_option("--out", out_dir, "output directory (required unless --print-config)");
  // The same bound as sim.duration_s (sim::SimSettings::validate); 0 = that key.
  app.add_option("--duration", duration, "flight duration [s] (0, the default: sim.duration_s)")
      ->check(kite::cli::finite_range(0.0, 1e6, "s"));
  app.add_option("--snapshots", snapshots, "times [s] of the MPC snapshots (Fig. 5/6)")
      ->check(kite::cli::finite_range(0.0, 1e6, "s"));
  app.add_flag("--ablation", ablation, "run the ablations (a)-(f) and print the table");
  app.add_flag("--quiet", quiet, "no progress line");
  bool print_config = false;
  app.add_flag("--print-config", print_config, "print every key and its effective value, exit");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }

  if (out_dir.empty() && !print_config) {
    std::fprintf(stderr, "kite-fly: --out DIR is required\n");
    return 2;
  }
  std::vector<std::string> overlays;
  if (!scenario.empty()) overlays.push_back(scenario);
  const auto loaded = kite::config::load_system_config(config_path, overlays, overrides);
  if (!loaded.ok()) {
    std::fprintf(stderr, "kite-fly: configuration errors:\n%s",
                 kite::config::format_errors(loaded.errors).c_str());
    return 2;
  }
  if (print_config) {
    std::fputs(kite::config::format_values(loaded.values).c_str(), stdout);
    return 0;
  }
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) {
    std::fprintf(stderr, "kite-fly: cannot create %s: %s\n", out_dir.c_str(), ec.message().c_str());
    return 1;
  }

  kite::fly::FlightOptions opt;
  opt.duration_s = duration;
  opt.snapshot_times = snapshots;
  std::vector<kite::fly::Ablation> runs{kite::fly::Ablation::kFull};
  if (ablation) runs = kite::fly::all_ablations();
  std::vector<std::pair<kite::fly::Ablation, kite::fly::Summary>> table;
  for (const kite::fly::Ablation a : runs) {
    opt.ablation = a;
    kite::fly::Flight flight;
    const std::string err = flight.setup(loaded.config, opt);
    if (!err.empty()) {
      std::fprintf(stderr, "kite-fly: %s\n", err.c_str());
      return 1;
    }
    const std::string dir = ablation ? out_dir + "/" + kite::fly::to_string(a) : out_dir;
    std::filesystem::create_directories(dir, ec);
    flight.run([&](const kite::fly::Flight& f) {
      if (quiet) return;
      const auto& r = f.last();
      std::fprintf(stderr,
                   "kite-fly %s: t = %5.0f/%.0f s  r = %5.1f m  K = %5.2f  t_d = %4.2f s  "
                   "l_r = %4.2f rad/s  path error %5.3f rad\n",
                   kite::fly::to_string(a), r.t, f.duration_s(), r.true_r, r.K, r.t_d, r.l_r,
                   r.path_error_rad);
    });
    const kite::fly::Summary& s = flight.summary();
    std::string werr = kite::fly::write_outputs(flight, loaded.config, a, dir);
    if (!werr.empty()) {
      std::fprintf(stderr, "kite-fly: %s\n", werr.c_str());
      return 1;
    }
    if (!quiet) {
      std::fprintf(stderr,
                   "kite-fly %s: %.0f s in %.2f s wall (%.0fx real time), path error rms %.4f rad "
                   "(%.2f m), crashed %s\n",
                   kite::fly::to_string(a), s.duration_s, s.wall_s, s.realtime_factor,
                   s.path_error_rms_rad, s.path_error_rms_m, s.crashed ? "true" : "false");
    }
    table.emplace_back(a, s);
  }
  if (ablation) {
    const std::string md = kite::fly::ablation_table(table, scenario);
    std::fputs(md.c_str(), stdout);
    std::string werr = kite::fly::write_text(out_dir + "/ablation.md", md);
    if (!werr.empty()) {
      std::fprintf(stderr, "kite-fly: %s\n", werr.c_str());
      return 1;
    }
  }
  return 0;
}
