// Shared set-up of the guidance benchmarks: the default planner path, an MPC configured as
// in the guidance service, a timing wrapper around its QP solver, and a deterministic
// sampler of states along and around the reference (closed-loop segments of the control
// model with random initial offsets and command noise).
#pragma once

#include "mpc/path_following_mpc.hpp"
#include "planner/reference_path.hpp"
#include "stats/percentile.hpp"

#include <chrono>
#include <cstdint>
#include <ctime>
#include <memory>
#include <random>
#include <string>
#include <vector>

namespace kite::bench {

// This thread's CPU time [us]: unlike the wall time it excludes preemption by other
// processes, which dominates the wall-time tail on the shared machine.
inline double thread_cpu_us() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e6 * static_cast<double>(ts.tv_sec) + 1e-3 * static_cast<double>(ts.tv_nsec);
}

// Times every solve of the wrapped solver [us], wall and thread CPU time.
class TimedSolver final : public mpc::QpSolverInterface {
 public:
  explicit TimedSolver(std::unique_ptr<mpc::QpSolverInterface> inner) : inner_(std::move(inner)) {}
  qp::QpStats solve(const mpc::MpcQp& problem, mpc::MpcQpSolution* solution) override {
    const double c0 = thread_cpu_us();
    const auto t0 = std::chrono::steady_clock::now();
    const qp::QpStats s = inner_->solve(problem, solution);
    last_us_ =
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
    last_cpu_us_ = thread_cpu_us() - c0;
    return s;
  }
  void reset_warm_start() override { inner_->reset_warm_start(); }
  double last_us() const { return last_us_; }
  double last_cpu_us() const { return last_cpu_us_; }

 private:
  std::unique_ptr<mpc::QpSolverInterface> inner_;
  double last_us_ = 0.0;
  double last_cpu_us_ = 0.0;
};

// The project's percentile rule (nearest rank, common/stats/percentile.hpp); 0 when empty.
using stats::percentile;

// What the machine takes from a thread that never blocks: the thread reads the monotonic
// clock in a tight loop for `seconds` and every step between two reads above 2 us is a
// gap (the thread was interrupted or its vCPU descheduled). On this VM: about 1300 gaps
// per second of 10-30 us on an idle machine, invisible to the guest's interrupt counts
// (docs/qp-solver.md, "Fourth round"). A solve of T us is hit with probability about
// gaps_per_s * T, which sets the single-run p99 of short solves.
struct Interference {
  double seconds = 0.0;
  double gaps_per_s = 0.0;
  double gap_p50_us = 0.0;
  double gap_p90_us = 0.0;
  double gap_max_us = 0.0;
  double lost_fraction = 0.0;  // time in gaps / probe time
};
Interference probe_interference(double seconds);

// Least-squares line through the median (the 0.5 percentile) QP time per iteration count (counts seen at least
// min_count times): the solver's cost per iteration and per solve at that moment. Fewer
// than two such counts: points = 0 and both figures 0.
struct CostModel {
  double us_per_iteration = 0.0;
  double us_fixed = 0.0;
  int points = 0;
};
CostModel fit_cost_model(const std::vector<double>& iterations, const std::vector<double>& us,
                         std::size_t min_count = 50);

struct BenchSetup {
  planner::ReferencePath path;
  model::ModelParams params;
  mpc::MpcSettings settings;
  std::string error;  // non-empty if the set-up failed
};

// Paper example: K = -2, t_d = 0.6 s, v = 25 m/s, r = 150 m, l_r = 0.99 rad/s, H = 30.
BenchSetup make_setup();

// Configures mpc for the set-up (settings, model parameters, path as path id 1). Empty when
// fine, else the first error.
std::string configure_mpc(mpc::PathFollowingMpc* mpc, const BenchSetup& setup);

// One sample: a state, the command history of that step (oldest first) and whether the
// reference index is continued from the previous sample (false: a new segment).
struct Sample {
  model::Vec2 xi;
  std::vector<double> history;
  bool new_segment = false;
};

// Runs closed-loop segments (plant: control model with gamma_k = gamma_cmd_{k-d} plus
// command noise) and calls `on_step(mpc, sample)` which must call mpc.step() once.
class Sampler {
 public:
  Sampler(const BenchSetup& setup, std::uint32_t seed, int segment_length = 60)
      : setup_(setup), rng_(seed), segment_length_(segment_length) {}
  // Starts a new segment: random point, random normal offset in [-0.08, 0.08] rad, history
  // of the path perturbed by up to 0.3 rad. Writes the history into mpc.
  model::Vec2 start_segment(mpc::PathFollowingMpc* mpc);
  // Plant step with the command just produced; returns the next state.
  model::Vec2 advance(const model::Vec2& xi, double gamma_cmd);
  int segment_length() const { return segment_length_; }

 private:
  const BenchSetup& setup_;
  std::mt19937 rng_;
  int segment_length_;
  std::vector<double> plant_delay_;  // ring of commands in flight
  int head_ = 0;
};

}  // namespace kite::bench
