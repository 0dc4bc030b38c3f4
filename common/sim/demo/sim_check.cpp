// Quick figures run of the plant (not a test): flies the test-local figure-eight pilot
// for the scenario duration, prints r, speed, force, K_eff and t_d every 10 s, then the
// cost of one RK4 sub-step measured on a plant-only run.
//   kite-sim-check [duration_s]
#include "sim/kite_plant.hpp"
#include "sim/test/figure_eight_pilot.hpp"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

int main(int argc, char** argv) {
  using kite::sim::KitePlant;
  kite::sim::SimSettings s;
  if (argc > 1) s.duration_s = std::atof(argv[1]);
  const std::string err = s.validate();
  if (!err.empty()) {
    std::fprintf(stderr, "invalid settings: %s\n", err.c_str());
    return 2;
  }
  KitePlant plant(s);
  std::vector<double> commands;
  commands.reserve(static_cast<size_t>(s.duration_s / 0.01) + 2);
  kite::sim::testing::FigureEightPilot pilot;
  const int cycles = static_cast<int>(s.duration_s / 0.01 + 0.5);
  double k_sum = 0, td_sum = 0, v_sum = 0, f_sum = 0;
  int n = 0;
  std::printf("%7s %8s %7s %7s %7s %8s %7s %6s %6s\n", "t_s", "r_m", "theta", "phi", "v_mps",
              "F_N", "K_eff", "t_d", "vreel");
  for (int k = 0; k <= cycles; ++k) {
    const kite::sim::Truth tr = plant.truth();
    if (k % 1000 == 0 || tr.crashed) {
      std::printf("%7.1f %8.2f %7.3f %7.3f %7.2f %8.1f %7.3f %6.3f %6.3f\n", plant.time_s(),
                  tr.r_m, tr.theta_rad, tr.phi_rad, tr.v_theta_phi, tr.tether_force_n, tr.K_eff,
                  tr.t_d_eff, tr.r_dot);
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
    plant.set_command(commands.back());
    plant.step(0.01);
  }
  std::printf("mean K_eff %.3f rad/(s m), t_d %.3f s, v %.2f m/s, F %.0f N\n", k_sum / n,
              td_sum / n, v_sum / n, f_sum / n);

  // Plant-only cost: the same flight again, the pilot's commands replayed.
  KitePlant bench(s);
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < cycles; ++k) {
    bench.set_command(commands[static_cast<size_t>(k)]);
    bench.step(0.01);
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (bench.crashed()) std::printf("plant-only run crashed at %.1f s\n", bench.time_s());
  std::printf("plant only: %.0f s simulated in %.3f s wall: %.3f us per sub-step, %.0fx real time\n",
              s.duration_s, wall, 1e6 * wall / static_cast<double>(bench.stats().substeps),
              s.duration_s / wall);
  return 0;
}
