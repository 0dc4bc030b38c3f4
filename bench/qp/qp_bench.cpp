// qp_bench: solve time of the MPC QP (paper eq. 10) with RiccatiIpm<2,1> at H = 30 on
// realistic kite instances (common/qp/test/qp_instances.hpp).
//
//   build/bin/qp_bench                      Google Benchmark (counters: iterations/solve)
//   build/bin/qp_bench --figures [--n N] [--warm]
//       times N solves (default 10000, instance families mixed as in docs/qp-solver.md)
//       and prints {"qp_solve_us": {"p50","p99","max"}, "iterations": {...}, ...} as JSON.
#include "qp/riccati_ipm.hpp"
#include "qp/test/qp_instances.hpp"
#include "stats/percentile.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <random>
#include <vector>

namespace {

using kite::qp::IpmSettings;
using kite::qp::QpStatus;
using Qp = kite::qp::LtvQp<2, 1>;
using Sol = kite::qp::LtvQpSolution<2, 1>;
using Solver = kite::qp::RiccatiIpm<2, 1>;
using kite::qp::testing::InstanceKind;
constexpr int kH = 30;

// The kite families: mostly nominal flight, some with active input/rate bounds and some
// with violated soft bounds (start-up). The generic stress families are not flight data.
std::vector<Qp> make_instances(int n, bool stress) {
  std::mt19937_64 rng(42);
  std::vector<Qp> v;
  v.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    InstanceKind k = InstanceKind::kKite;
    const int r = i % 10;
    if (stress) {
      k = r < 5 ? InstanceKind::kGeneric : InstanceKind::kPartialBounds;
    } else if (r == 6 || r == 7) {
      k = r == 6 ? InstanceKind::kTightInputs : InstanceKind::kTightRates;
    } else if (r == 8) {
      k = InstanceKind::kViolatedSoft;
    }
    v.push_back(kite::qp::testing::make_kite_instance(rng, k, kH));
  }
  return v;
}

void BM_Solve(benchmark::State& state, InstanceKind kind) {
  std::mt19937_64 rng(7);
  std::vector<Qp> qps;
  for (int i = 0; i < 64; ++i) qps.push_back(kite::qp::testing::make_kite_instance(rng, kind, kH));
  Solver solver(kH);
  Sol sol(kH);
  std::size_t i = 0;
  long its = 0, n = 0;
  for (auto _ : state) {
    const auto st = solver.solve(qps[i++ % qps.size()], &sol);
    benchmark::DoNotOptimize(sol.u[0]);
    its += st.iterations;
    ++n;
  }
  state.counters["iterations"] = benchmark::Counter(static_cast<double>(its) / std::max(1L, n));
}
BENCHMARK_CAPTURE(BM_Solve, kite, InstanceKind::kKite)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Solve, tight_inputs, InstanceKind::kTightInputs)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Solve, tight_rates, InstanceKind::kTightRates)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Solve, violated_soft, InstanceKind::kViolatedSoft)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Solve, generic, InstanceKind::kGeneric)->Unit(benchmark::kMicrosecond);

double pct(const std::vector<double>& v, double p) { return kite::stats::percentile(v, p); }

int figures(int n, bool warm, bool stress) {
  const std::vector<Qp> qps = make_instances(n, stress);
  IpmSettings s;
  s.warm_start = warm;
  Solver solver(kH, s);
  Sol sol(kH);
  for (int i = 0; i < 200; ++i) solver.solve(qps[static_cast<std::size_t>(i) % qps.size()], &sol);
  // Wall time and this thread's CPU time: on the shared machine the wall time includes
  // preemption by other processes, the CPU time does not.
  auto cpu_us = [] {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return 1e6 * static_cast<double>(ts.tv_sec) + 1e-3 * static_cast<double>(ts.tv_nsec);
  };
  std::vector<double> us, cpu, its;
  cpu.reserve(qps.size());
  us.reserve(qps.size());
  its.reserve(qps.size());
  int unsolved = 0;
  for (const Qp& qp : qps) {
    const double c0 = cpu_us();
    const auto t0 = std::chrono::steady_clock::now();
    const auto st = solver.solve(qp, &sol);
    const auto t1 = std::chrono::steady_clock::now();
    cpu.push_back(cpu_us() - c0);
    us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    its.push_back(st.iterations);
    unsolved += st.status != QpStatus::kSolved;
  }
  std::printf(
      "{\"solver\": \"RiccatiIpm<2,1>\", \"horizon\": %d, \"instances\": %zu, \"families\": "
      "\"%s\", "
      "\"warm_start\": %s, \"unsolved\": %d,\n"
      " \"qp_solve_us\": {\"p50\": %.2f, \"p99\": %.2f, \"max\": %.2f, \"mean\": %.2f},\n"
      " \"qp_solve_cpu_us\": {\"p50\": %.2f, \"p99\": %.2f, \"max\": %.2f, \"mean\": %.2f},\n"
      " \"iterations\": {\"p50\": %.0f, \"p99\": %.0f, \"max\": %.0f}}\n",
      kH, qps.size(),
      stress ? "generic+partial_bounds" : "kite(60%)+tight_inputs+tight_rates+violated_soft",
      warm ? "true" : "false", unsolved, pct(us, 0.5), pct(us, 0.99), pct(us, 1.0),
      [&] {
        double m = 0;
        for (double x : us) m += x;
        return m / static_cast<double>(us.size());
      }(),
      pct(cpu, 0.5), pct(cpu, 0.99), pct(cpu, 1.0),
      [&] {
        double m = 0;
        for (double x : cpu) m += x;
        return m / static_cast<double>(cpu.size());
      }(),
      pct(its, 0.5), pct(its, 0.99), pct(its, 1.0));
  return unsolved == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  bool fig = false, warm = false, stress = false;
  int n = 10000;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--figures")) fig = true;
    if (!std::strcmp(argv[i], "--warm")) warm = true;
    if (!std::strcmp(argv[i], "--stress")) stress = true;
    if (!std::strcmp(argv[i], "--n") && i + 1 < argc) n = std::max(1, std::atoi(argv[++i]));
  }
  if (fig) return figures(n, warm, stress);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
