// Google Benchmark view of the guidance work at H = 30: the full step and the QP alone,
// over a fixed cycle of closed-loop states (see bench_common.hpp).
#include "bench_common.hpp"

#include <benchmark/benchmark.h>

namespace {

struct Fixture {
  kite::bench::BenchSetup setup = kite::bench::make_setup();
  kite::mpc::PathFollowingMpc mpc;
  std::vector<kite::model::Vec2> states;
  std::vector<std::vector<double>> histories;
  Fixture() {
    if (setup.error.empty()) setup.error = kite::bench::configure_mpc(&mpc, setup);
  }
};

void BM_GuidanceStep(benchmark::State& state) {
  Fixture f;
  if (!f.setup.error.empty()) {
    state.SkipWithError(f.setup.error.c_str());
    return;
  }
  kite::bench::Sampler sampler(f.setup, 7);
  kite::model::Vec2 xi = sampler.start_segment(&f.mpc);
  double stamp = 0.0;
  int k = 0;
  for (auto _ : state) {
    stamp += f.setup.settings.ts;
    const auto& out = f.mpc.step(stamp, xi);
    benchmark::DoNotOptimize(out.gamma_cmd);
    state.PauseTiming();
    xi = sampler.advance(xi, out.gamma_cmd);
    if (++k % sampler.segment_length() == 0) {
      f.mpc.set_reference(f.setup.path, static_cast<std::uint64_t>(k));
      xi = sampler.start_segment(&f.mpc);
    }
    state.ResumeTiming();
  }
}
BENCHMARK(BM_GuidanceStep)->Unit(benchmark::kMicrosecond);

void BM_QpSolve(benchmark::State& state) {
  Fixture f;
  if (!f.setup.error.empty()) {
    state.SkipWithError(f.setup.error.c_str());
    return;
  }
  // A set of QPs captured from closed-loop steps, solved round-robin.
  kite::bench::Sampler sampler(f.setup, 11);
  kite::model::Vec2 xi = sampler.start_segment(&f.mpc);
  std::vector<kite::mpc::MpcQp> qps;
  for (int k = 0; k < 240; ++k) {
    const auto& out = f.mpc.step(0.01 * (k + 1), xi);
    qps.push_back(f.mpc.last_qp());
    xi = sampler.advance(xi, out.gamma_cmd);
    if ((k + 1) % sampler.segment_length() == 0) {
      f.mpc.set_reference(f.setup.path, static_cast<std::uint64_t>(k + 2));
      xi = sampler.start_segment(&f.mpc);
    }
  }
  auto solver = kite::mpc::make_default_solver(f.setup.settings.horizon, f.setup.settings.ipm);
  kite::mpc::MpcQpSolution sol(f.setup.settings.horizon);
  std::size_t i = 0;
  for (auto _ : state) {
    const auto st = solver->solve(qps[i], &sol);
    benchmark::DoNotOptimize(st.iterations);
    i = (i + 1) % qps.size();
  }
}
BENCHMARK(BM_QpSolve)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
