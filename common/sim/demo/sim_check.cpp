// Quick figures run of the plant (not a test): flies the test-local figure-eight pilot
// for the scenario duration, prints r, speed, force, K_eff and t_d every 10 s, then the
// cost of one RK4 sub-step measured on a plant-only run.
//   kite-sim-check [scenario.yaml [duration_s [trace.csv]]]
// (default config/scenarios/paper_reelout.yaml); trace.csv gets one row per 10 ms cycle
// for common/sim/demo/plot_sim_check.py.
#include "sim/kite_plant.hpp"
#include "sim/test/figure_eight_pilot.hpp"
#include "sim/test/scenario_yaml.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <vector>

int main(int argc, char** argv) {
  using kite::sim::KitePlant;
  kite::sim::SimSettings s;
  const std::string path = argc > 1 ? argv[1] : "config/scenarios/paper_reelout.yaml";
  const std::string load_err = kite::sim::testing::load_scenario(path, &s);
  if (!load_err.empty()) {
    std::fprintf(stderr, "%s\n", load_err.c_str());
    return 2;
  }
  if (argc > 2) s.duration_s = std::atof(argv[2]);
  const std::string err = s.validate();
  if (!err.empty()) {
    std::fprintf(stderr, "invalid settings: %s\n", err.c_str());
    return 2;
  }
  std::FILE* csv = argc > 3 ? std::fopen(argv[3], "w") : nullptr;
  if (argc > 3 && csv == nullptr) {
    std::fprintf(stderr, "cannot write %s\n", argv[3]);
    return 2;
  }
  if (csv != nullptr) {
    std::fprintf(csv,
                 "t_s,theta_rad,phi_rad,r_m,gamma_rad,gamma_ref_rad,v_mps,force_n,K_eff,t_d_eff_s,"
                 "delta_cmd_m,delta_applied_m,theta_meas_rad,phi_meas_rad\n");
  }
  KitePlant plant(s);
  std::vector<double> commands;
  commands.reserve(static_cast<size_t>(s.duration_s / 0.01) + 2);
  kite::sim::testing::FigureEightPilot pilot;
  const int cycles = static_cast<int>(std::lround(s.duration_s / 0.01));
  double k_sum = 0, td_sum = 0, v_sum = 0, f_sum = 0;
  int n = 0;
  std::printf("%7s %8s %7s %7s %7s %8s %7s %6s %6s\n", "t_s", "r_m", "theta", "phi", "v_mps", "F_N",
              "K_eff", "t_d", "vreel");
  for (int k = 0; k <= cycles; ++k) {
    const kite::sim::Truth tr = plant.truth();
    if (k % 1000 == 0 || tr.crashed) {
      std::printf("%7.1f %8.2f %7.3f %7.3f %7.2f %8.1f %7.3f %6.3f %6.3f\n", plant.time_s(), tr.r_m,
                  tr.theta_rad, tr.phi_rad, tr.v_theta_phi, tr.tether_force_n, tr.K_eff, tr.t_d_eff,
                  tr.r_dot);
      if (tr.crashed) return 1;
    }
    if (k > 200) {
      k_sum += tr.K_eff;
      td_sum += tr.t_d_eff;
      v_sum += tr.v_theta_phi;
      f_sum += tr.tether_force_n;
      ++n;
    }
    commands.push_back(pilot.command(tr.theta_rad, tr.phi_rad, tr.gamma_rad));
    if (csv != nullptr) {
      const kite::sim::SensorSample m = plant.sample();
      std::fprintf(csv, "%.2f,%.6f,%.6f,%.4f,%.5f,%.5f,%.3f,%.1f,%.4f,%.4f,%.4f,%.4f,%.6f,%.6f\n",
                   plant.time_s(), tr.theta_rad, tr.phi_rad, tr.r_m, tr.gamma_rad,
                   pilot.gamma_ref(), tr.v_theta_phi, tr.tether_force_n, tr.K_eff, tr.t_d_eff,
                   commands.back(), tr.delta_applied_m, m.theta_rad, m.phi_rad);
    }
    plant.set_command(commands.back());
    plant.step(0.01);
  }
  if (csv != nullptr) std::fclose(csv);
  std::printf("mean K_eff %.3f rad/(s m), t_d %.3f s, v %.2f m/s, F %.0f N\n", k_sum / n,
              td_sum / n, v_sum / n, f_sum / n);

  // Plant-only cost: the same flight again, the pilot's commands replayed.
  KitePlant bench(s);
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();
  for (int k = 0; k < cycles; ++k) {
    bench.set_command(commands[static_cast<size_t>(k)]);
    bench.step(0.01);
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  if (bench.crashed()) std::printf("plant-only run crashed at %.1f s\n", bench.time_s());
  const double n_sub = static_cast<double>(bench.stats().substeps);
  std::printf(
      "plant only: %.0f s simulated, %lld sub-steps, wall %.3f s (%.3f us/sub-step, "
      "%.0fx real time), cpu %.3f s (%.3f us/sub-step)\n",
      s.duration_s, static_cast<long long>(bench.stats().substeps), wall, 1e6 * wall / n_sub,
      s.duration_s / wall, cpu, 1e6 * cpu / n_sub);
  return 0;
}
