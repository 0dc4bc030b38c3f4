// guidance-bench: percentile figures of the QP solve and of the full guidance step
// (delay prediction + lobe-aware reference search + linearisation + QP) at H = 30, over
// closed-loop states sampled along and around the reference. Prints
// {"qp_solve_us": {"p50","p99","max"}, "guidance_step_us": {...}, "iterations": {"p50","max"}}
// (wall time) plus the same figures in thread CPU time ("*_cpu_us") and means.
#include "bench_common.hpp"
#include "qp/riccati_ipm.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iostream>
#include <string>

namespace {

using kite::bench::percentile;

double mean(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return v.empty() ? 0.0 : s / static_cast<double>(v.size());
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"guidance-bench: timing of the path-following MPC step and its QP"};
  int samples = 12000;
  unsigned seed = 1;
  bool json = false;
  bool warm = false, cold = false;
  app.add_option("--samples", samples, "number of guidance steps (>= 1)")->capture_default_str();
  app.add_option("--seed", seed, "seed of the state sampler")->capture_default_str();
  app.add_flag("--warm-start", warm, "warm-start the interior-point solver (the default)");
  app.add_flag("--cold-start", cold, "cold-start the interior-point solver at every step");
  double warm_floor = 0.0, init_slack = 0.0, init_dual = 0.0, step_fraction = 0.0;
  app.add_option("--warm-floor", warm_floor, "IpmSettings::warm_floor (0: the MPC default)");
  app.add_option("--init-slack", init_slack, "IpmSettings::init_slack (0: the MPC default)");
  app.add_option("--init-dual", init_dual, "IpmSettings::init_dual (0: the MPC default)");
  double warm_mu = -1.0;
  app.add_option("--warm-mu", warm_mu, "IpmSettings::warm_mu (< 0: the MPC default)");
  int init_centred = -1;
  app.add_option("--init-centred", init_centred,
                 "IpmSettings::init_centred, 0 or 1 (< 0: the MPC default)");
  int warm_max = 0;
  app.add_option("--warm-max-iterations", warm_max,
                 "IpmSettings::warm_max_iterations (0: the MPC default)");
  app.add_option("--step-fraction", step_fraction,
                 "IpmSettings::step_fraction (0: the MPC default)");
  app.add_flag("--json", json, "print one JSON object");
  int repeat = 1;
  app.add_option("--repeat", repeat,
                 "run the same closed-loop sequence N times (>= 1); N > 1 adds the per-step "
                 "minimum CPU time over the runs (min_over_repeats) and checks that every run "
                 "gives the same commands bit for bit")
      ->capture_default_str();
  std::string csv;
  app.add_option("--samples-csv", csv,
                 "write one line per step: iterations, qp_cpu_us, step_cpu_us, segment_start");
  CLI11_PARSE(app, argc, argv);
  if (samples < 1 || repeat < 1) {
    std::cerr << "guidance-bench: --samples and --repeat must be >= 1\n";
    return 2;
  }

  kite::bench::BenchSetup setup = kite::bench::make_setup();
  if (!setup.error.empty()) {
    std::cerr << "guidance-bench: " << setup.error << "\n";
    return 1;
  }
  if (warm || cold) setup.settings.ipm.warm_start = !cold;
  warm = setup.settings.ipm.warm_start;
  if (warm_floor > 0.0) setup.settings.ipm.warm_floor = warm_floor;
  if (init_slack > 0.0) setup.settings.ipm.init_slack = init_slack;
  if (warm_max > 0) setup.settings.ipm.warm_max_iterations = warm_max;
  if (warm_mu >= 0.0) setup.settings.ipm.warm_mu = warm_mu;
  if (init_centred >= 0) setup.settings.ipm.init_centred = init_centred != 0;
  if (init_dual > 0.0) setup.settings.ipm.init_dual = init_dual;
  if (step_fraction > 0.0) setup.settings.ipm.step_fraction = step_fraction;
  kite::mpc::PathFollowingMpc mpc;
  if (const std::string e = kite::bench::configure_mpc(&mpc, setup); !e.empty()) {
    std::cerr << "guidance-bench: " << e << "\n";
    return 1;
  }
  kite::bench::TimedSolver solver(
      kite::mpc::make_default_solver(setup.settings.horizon, setup.settings.ipm));
  mpc.set_solver(&solver);

  // The machine's interference just before and after the timed run (the VM's speed and
  // interruptions change over minutes; docs/qp-solver.md, "Fourth round").
  const kite::bench::Interference before = kite::bench::probe_interference(0.3);
  kite::bench::Sampler sampler(setup, seed);
  std::vector<double> qp_us, step_us, qp_cpu, step_cpu, iters, gammas;
  // The same split by the kind of step: the first step of each segment (global search,
  // cold QP start) and the continued steps (warm start). See docs/qp-solver.md.
  std::vector<double> qp_cpu_cont, step_cpu_cont, iters_cont, qp_cpu_first, iters_first;
  for (auto* v : {&qp_us, &step_us, &qp_cpu, &step_cpu, &iters, &gammas, &qp_cpu_cont,
                  &step_cpu_cont, &iters_cont, &qp_cpu_first, &iters_first}) {
    v->reserve(static_cast<std::size_t>(samples));
  }
  int fallbacks = 0, not_solved = 0, globals = 0;
  // Advance of the reference index between consecutive steps (0, 1, 2, 3, other).
  std::array<int, 5> advance{};
  int prev_index = -1;
  double max_distance = 0.0;
  kite::model::Vec2 xi;
  std::uint64_t path_id = 1;
  double stamp = 0.0;
  for (int k = 0; k < samples; ++k) {
    if (k % sampler.segment_length() == 0) {
      mpc.set_reference(setup.path, ++path_id);  // new segment: re-localise
      xi = sampler.start_segment(&mpc);
    }
    stamp += setup.settings.ts;
    const double c0 = kite::bench::thread_cpu_us();
    const auto t0 = std::chrono::steady_clock::now();
    const kite::mpc::GuidanceOutput& out = mpc.step(stamp, xi);
    const double us =
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
    step_cpu.push_back(kite::bench::thread_cpu_us() - c0);
    step_us.push_back(us);
    qp_us.push_back(solver.last_us());
    qp_cpu.push_back(solver.last_cpu_us());
    iters.push_back(out.qp.iterations);
    gammas.push_back(out.gamma_cmd);
    if (out.global_search) {
      qp_cpu_first.push_back(qp_cpu.back());
      iters_first.push_back(iters.back());
    } else {
      qp_cpu_cont.push_back(qp_cpu.back());
      step_cpu_cont.push_back(step_cpu.back());
      iters_cont.push_back(iters.back());
    }
    if (out.status != kite::mpc::GuidanceStatus::kOk) ++fallbacks;
    if (out.qp.status != kite::qp::QpStatus::kSolved) ++not_solved;
    if (out.global_search) ++globals;
    if (prev_index >= 0 && !out.global_search) {
      const int n = mpc.reference_size();
      const int a = ((out.ref_index - prev_index) % n + n) % n;
      ++advance[static_cast<std::size_t>(std::min(a, 4))];
    }
    prev_index = out.ref_index;
    max_distance = std::max(max_distance, out.ref_distance);
    xi = sampler.advance(xi, out.gamma_cmd);
  }

  const kite::bench::Interference after = kite::bench::probe_interference(0.3);
  const kite::bench::CostModel cost = kite::bench::fit_cost_model(iters_cont, qp_cpu_cont);

  // Repetitions 2..N re-run the same sequence (fresh MPC, solver and sampler: the same
  // states and commands when the guidance is deterministic) and keep the per-step minimum
  // of the CPU times: the cost of each step without the machine's interference.
  std::vector<double> qp_cpu_min = qp_cpu, step_cpu_min = step_cpu;
  bool repeat_identical = true;
  for (int rep = 1; rep < repeat; ++rep) {
    kite::mpc::PathFollowingMpc mpc_r;
    if (const std::string err = kite::bench::configure_mpc(&mpc_r, setup); !err.empty()) {
      std::cerr << "guidance-bench: " << err << "\n";
      return 1;
    }
    kite::bench::TimedSolver solver_r(
        kite::mpc::make_default_solver(setup.settings.horizon, setup.settings.ipm));
    mpc_r.set_solver(&solver_r);
    kite::bench::Sampler sampler_r(setup, seed);
    kite::model::Vec2 xi_r;
    std::uint64_t pid_r = 1;
    double stamp_r = 0.0;
    for (int k = 0; k < samples; ++k) {
      if (k % sampler_r.segment_length() == 0) {
        mpc_r.set_reference(setup.path, ++pid_r);  // new segment: re-localise
        xi_r = sampler_r.start_segment(&mpc_r);
      }
      stamp_r += setup.settings.ts;
      const double c0 = kite::bench::thread_cpu_us();
      const kite::mpc::GuidanceOutput& out = mpc_r.step(stamp_r, xi_r);
      const double cpu = kite::bench::thread_cpu_us() - c0;
      const auto ks = static_cast<std::size_t>(k);
      qp_cpu_min[ks] = std::min(qp_cpu_min[ks], solver_r.last_cpu_us());
      step_cpu_min[ks] = std::min(step_cpu_min[ks], cpu);
      // Bit-for-bit comparison of the command with the first run.
      std::uint64_t bits0 = 0, bits1 = 0;
      std::memcpy(&bits0, &gammas[ks], sizeof bits0);
      std::memcpy(&bits1, &out.gamma_cmd, sizeof bits1);
      repeat_identical = repeat_identical && bits0 == bits1;
      xi_r = sampler_r.advance(xi_r, out.gamma_cmd);
    }
  }

  if (!csv.empty()) {
    std::ofstream f(csv);
    f << "iterations,qp_cpu_us,step_cpu_us,segment_start\n";
    for (std::size_t k = 0; k < iters.size(); ++k) {
      f << iters[k] << "," << qp_cpu[k] << "," << step_cpu[k] << ","
        << (k % static_cast<std::size_t>(sampler.segment_length()) == 0 ? 1 : 0) << "\n";
    }
    if (!f) {
      std::cerr << "guidance-bench: cannot write " << csv << "\n";
      return 1;
    }
  }

  nlohmann::json j = {{"qp_solve_us",
                       {{"p50", percentile(qp_us, 0.5)},
                        {"p99", percentile(qp_us, 0.99)},
                        {"max", percentile(qp_us, 1.0)}}},
                      {"guidance_step_us",
                       {{"p50", percentile(step_us, 0.5)},
                        {"p99", percentile(step_us, 0.99)},
                        {"max", percentile(step_us, 1.0)}}},
                      {"qp_solve_cpu_us",
                       {{"p50", percentile(qp_cpu, 0.5)},
                        {"p99", percentile(qp_cpu, 0.99)},
                        {"max", percentile(qp_cpu, 1.0)},
                        {"mean", mean(qp_cpu)}}},
                      {"guidance_step_cpu_us",
                       {{"p50", percentile(step_cpu, 0.5)},
                        {"p99", percentile(step_cpu, 0.99)},
                        {"max", percentile(step_cpu, 1.0)},
                        {"mean", mean(step_cpu)}}},
                      {"iterations",
                       {{"p50", percentile(iters, 0.5)},
                        {"p99", percentile(iters, 0.99)},
                        {"max", percentile(iters, 1.0)},
                        {"mean", mean(iters)}}},
                      // Continued steps only (no segment start): the closed loop between
                      // re-localisations. And the segment starts alone.
                      {"continued_steps",
                       {{"samples", qp_cpu_cont.size()},
                        {"qp_solve_cpu_us",
                         {{"p50", percentile(qp_cpu_cont, 0.5)},
                          {"p99", percentile(qp_cpu_cont, 0.99)},
                          {"max", percentile(qp_cpu_cont, 1.0)},
                          {"mean", mean(qp_cpu_cont)}}},
                        {"guidance_step_cpu_us",
                         {{"p50", percentile(step_cpu_cont, 0.5)},
                          {"p99", percentile(step_cpu_cont, 0.99)},
                          {"max", percentile(step_cpu_cont, 1.0)},
                          {"mean", mean(step_cpu_cont)}}},
                        {"iterations",
                         {{"p50", percentile(iters_cont, 0.5)},
                          {"p99", percentile(iters_cont, 0.99)},
                          {"max", percentile(iters_cont, 1.0)},
                          {"mean", mean(iters_cont)}}}}},
                      {"segment_starts",
                       {{"samples", qp_cpu_first.size()},
                        {"qp_solve_cpu_us",
                         {{"p50", percentile(qp_cpu_first, 0.5)},
                          {"p99", percentile(qp_cpu_first, 0.99)},
                          {"max", percentile(qp_cpu_first, 1.0)},
                          {"mean", mean(qp_cpu_first)}}},
                        {"iterations",
                         {{"p50", percentile(iters_first, 0.5)},
                          {"max", percentile(iters_first, 1.0)},
                          {"mean", mean(iters_first)}}}}},
                      {"samples", samples},
                      {"repeat", repeat},
                      {"horizon", setup.settings.horizon},
                      {"path_points", setup.path.size()},
                      {"warm_start", warm},
                      {"not_solved", not_solved},
                      {"fallbacks", fallbacks},
                      {"global_searches", globals},
                      {"ref_index_advance", advance},
                      {"max_ref_distance", max_distance}};
  if (repeat > 1) {
    // Per step the least CPU time over the runs; continued steps as above.
    std::vector<double> qp_min_cont, step_min_cont;
    for (std::size_t k = 0; k < qp_cpu_min.size(); ++k) {
      if (k % static_cast<std::size_t>(sampler.segment_length()) != 0) {
        qp_min_cont.push_back(qp_cpu_min[k]);
        step_min_cont.push_back(step_cpu_min[k]);
      }
    }
    auto fig = [&](const std::vector<double>& v) {
      return nlohmann::json{{"p50", percentile(v, 0.5)},
                            {"p99", percentile(v, 0.99)},
                            {"max", percentile(v, 1.0)},
                            {"mean", mean(v)}};
    };
    j["min_over_repeats"] = {
        {"repeat_identical", repeat_identical},
        {"qp_solve_cpu_us", fig(qp_cpu_min)},
        {"guidance_step_cpu_us", fig(step_cpu_min)},
        {"continued_steps",
         {{"qp_solve_cpu_us", fig(qp_min_cont)}, {"guidance_step_cpu_us", fig(step_min_cont)}}}};
  }
  // The solver's cost at the moment of this run (continued steps: median QP CPU time per
  // iteration count, fitted line) and the interference the run sat in.
  j["qp_cost_model"] = {{"us_per_iteration", cost.us_per_iteration},
                        {"us_fixed", cost.us_fixed},
                        {"iteration_counts_fitted", cost.points}};
  auto interference = [](const kite::bench::Interference& r) {
    return nlohmann::json{{"probe_s", r.seconds},       {"gaps_over_2us_per_s", r.gaps_per_s},
                          {"gap_p50_us", r.gap_p50_us}, {"gap_p90_us", r.gap_p90_us},
                          {"gap_max_us", r.gap_max_us}, {"lost_fraction", r.lost_fraction}};
  };
  j["machine_interference"] = {{"before", interference(before)}, {"after", interference(after)}};
  if (json) {
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << "qp_solve_us       p50 " << j["qp_solve_us"]["p50"] << "  p99 "
              << j["qp_solve_us"]["p99"] << "  max " << j["qp_solve_us"]["max"] << "\n"
              << "guidance_step_us  p50 " << j["guidance_step_us"]["p50"] << "  p99 "
              << j["guidance_step_us"]["p99"] << "  max " << j["guidance_step_us"]["max"] << "\n"
              << "qp_solve_cpu_us   p50 " << j["qp_solve_cpu_us"]["p50"] << "  p99 "
              << j["qp_solve_cpu_us"]["p99"] << "  mean " << j["qp_solve_cpu_us"]["mean"] << "\n"
              << "guidance_step_cpu p50 " << j["guidance_step_cpu_us"]["p50"] << "  p99 "
              << j["guidance_step_cpu_us"]["p99"] << "  mean " << j["guidance_step_cpu_us"]["mean"]
              << "\n"
              << "iterations        p50 " << j["iterations"]["p50"] << "  max "
              << j["iterations"]["max"] << "\n"
              << "qp cost model     " << cost.us_per_iteration << " us/iteration + "
              << cost.us_fixed << " us\n"
              << "interference      " << before.gaps_per_s << " gaps/s (p50 " << before.gap_p50_us
              << " us) before, " << after.gaps_per_s << " gaps/s (p50 " << after.gap_p50_us
              << " us) after\n"
              << "samples " << samples << ", not solved " << not_solved << ", fallbacks "
              << fallbacks << "\n";
  }
  return 0;
}
