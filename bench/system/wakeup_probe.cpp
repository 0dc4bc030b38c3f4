// kite-bench-wakeup: how long can this machine keep a SCHED_FIFO thread from running?
// (a benchmark for docs/latency.md, not a test)
//
//   kite-bench-wakeup [--seconds S] [--priority P] [--period-us U] [--log FILE]
//
// One thread per CPU, pinned, SCHED_FIFO priority P (default 46, above every service of
// deploy/kite-run --rt), memory locked, wakes every U us (default 1000) on an absolute
// CLOCK_MONOTONIC schedule and records the gap since its previous wake-up. A gap of
// U + X means the thread could not run for about X although it had the highest priority
// on its CPU: interrupts, kernel work, or the hypervisor not running the vCPU. Gaps over
// 5 ms on every CPU within the same 2 ms are counted as whole-machine stalls: no process
// of the ground station can run then, whatever its priority, and a 100 Hz sample due in
// that window is late. Prints per CPU max / p99.9 of the lateness and the counts of gaps
// over 1, 5, 10 ms, then the whole-machine stalls with their times. --log FILE writes
// every gap over 2 ms as "<CLOCK_REALTIME ns at the wake-up> <cpu> <gap us>", to set
// beside a run's events (bench/system/nominal_run.sh --probe does).
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <time.h>
#include <unistd.h>

#include "stats/percentile.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string>
#include <thread>
#include <vector>

namespace {

std::int64_t now_ns() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<std::int64_t>(t.tv_sec) * 1000000000LL + t.tv_nsec;
}

struct Probe {
  int cpu = 0;
  std::vector<std::int64_t> gap_ns;    // per wake-up: time since the previous one
  std::vector<std::int64_t> stall_at;  // wake-up times after gaps > 5 ms
  struct Gap {
    std::int64_t realtime_ns;
    std::int64_t gap_ns;
  };
  std::vector<Gap> long_gaps;  // gaps > 2 ms, for --log
  std::string error;
};

void run(Probe* p, int priority, std::int64_t period_ns, std::int64_t end_ns) {
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(p->cpu, &set);
  if (pthread_setaffinity_np(pthread_self(), sizeof(set), &set) != 0) {
    p->error = "affinity refused";
  }
  sched_param sp{};
  sp.sched_priority = priority;
  if (const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp); rc != 0) {
    p->error = std::string("SCHED_FIFO refused: ") + std::strerror(rc);
  }
  std::int64_t next = now_ns();
  std::int64_t prev = next;
  while (true) {
    next += period_ns;
    timespec t{static_cast<time_t>(next / 1000000000LL), static_cast<long>(next % 1000000000LL)};
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &t, nullptr);
    const std::int64_t n = now_ns();
    const std::int64_t gap = n - prev;
    prev = n;
    if (p->gap_ns.size() < p->gap_ns.capacity()) p->gap_ns.push_back(gap);
    if (gap > 5000000 + period_ns && p->stall_at.size() < p->stall_at.capacity()) {
      p->stall_at.push_back(n);
    }
    if (gap > 2000000 && p->long_gaps.size() < p->long_gaps.capacity()) {
      timespec rt{};
      clock_gettime(CLOCK_REALTIME, &rt);
      p->long_gaps.push_back(
          {static_cast<std::int64_t>(rt.tv_sec) * 1000000000LL + rt.tv_nsec, gap});
    }
    if (n >= end_ns) break;
    if (next < n - 10 * period_ns) next = n;  // after a long stall: no burst of catch-ups
  }
}

}  // namespace

int main(int argc, char** argv) {
  double seconds = 30.0;
  int priority = 46;
  std::int64_t period_us = 1000;
  std::string log_path;
  CLI::App app{"How long can this machine keep a SCHED_FIFO thread from running?"};
  app.add_option("--seconds", seconds, "[s] how long to probe")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--priority", priority, "SCHED_FIFO priority of the probe threads")
      ->check(CLI::Range(1, 99))
      ->capture_default_str();
  app.add_option("--period-us", period_us, "[us] wake-up period")
      ->check(CLI::Range(std::int64_t{100}, std::numeric_limits<std::int64_t>::max()))
      ->capture_default_str();
  app.add_option("--log", log_path, "write every gap over 2 ms: <realtime ns> <cpu> <gap us>");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);  // prints the help or the error
    return rc == 0 ? 0 : 2;
  }
  if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0) std::fprintf(stderr, "mlockall refused\n");
  const int ncpu = static_cast<int>(sysconf(_SC_NPROCESSORS_ONLN));
  const std::int64_t period_ns = period_us * 1000;
  const auto n_samples =
      static_cast<std::size_t>(seconds * 1e9 / static_cast<double>(period_ns)) + 16;
  std::vector<Probe> probes(static_cast<std::size_t>(ncpu));
  for (int c = 0; c < ncpu; ++c) {
    probes[static_cast<std::size_t>(c)].cpu = c;
    probes[static_cast<std::size_t>(c)].gap_ns.reserve(n_samples);
    probes[static_cast<std::size_t>(c)].stall_at.reserve(100000);
    probes[static_cast<std::size_t>(c)].long_gaps.reserve(1000000);
  }
  const std::int64_t t0 = now_ns();
  const std::int64_t end = t0 + static_cast<std::int64_t>(seconds * 1e9);
  std::vector<std::thread> threads;
  for (auto& p : probes) threads.emplace_back(run, &p, priority, period_ns, end);
  for (auto& t : threads) t.join();

  if (!log_path.empty()) {
    std::FILE* f = std::fopen(log_path.c_str(), "w");
    if (f == nullptr) {
      std::fprintf(stderr, "cannot write %s\n", log_path.c_str());
      return 1;
    }
    for (const auto& p : probes) {
      for (const auto& g : p.long_gaps) {
        std::fprintf(f, "%lld %d %lld\n", static_cast<long long>(g.realtime_ns), p.cpu,
                     static_cast<long long>(g.gap_ns / 1000));
      }
    }
    std::fclose(f);
  }
  double load[3] = {0, 0, 0};
  getloadavg(load, 3);
  std::printf("wake-up probe: %d CPUs, SCHED_FIFO %d, period %lld us, %.0f s, load %.2f\n", ncpu,
              priority, static_cast<long long>(period_us), seconds, load[0]);
  for (auto& p : probes) {
    if (!p.error.empty()) std::printf("cpu %d: %s\n", p.cpu, p.error.c_str());
    std::vector<std::int64_t> late(p.gap_ns.size());
    std::transform(p.gap_ns.begin(), p.gap_ns.end(), late.begin(), [period_ns](std::int64_t g) {
      return std::max<std::int64_t>(0, g - period_ns);
    });
    std::sort(late.begin(), late.end());
    auto count_over = [&](std::int64_t ns) {
      return late.end() - std::upper_bound(late.begin(), late.end(), ns);
    };
    const double p999 = static_cast<double>(kite::stats::percentile_of_sorted(late, 0.999)) * 1e-3;
    std::printf(
        "cpu %d: %zu wake-ups, lateness p99.9 %.0f us, max %.2f ms; gaps over 1 ms %td, "
        "5 ms %td, 10 ms %td\n",
        p.cpu, late.size(), p999, late.empty() ? 0.0 : late.back() * 1e-6, count_over(1000000),
        count_over(5000000), count_over(10000000));
  }
  // Whole-machine stalls: a > 5 ms gap on every CPU ending within 2 ms of each other.
  int machine = 0;
  for (const std::int64_t t : probes[0].stall_at) {
    bool all = true;
    for (std::size_t c = 1; c < probes.size(); ++c) {
      const auto& s = probes[c].stall_at;
      all = all && std::any_of(s.begin(), s.end(),
                               [t](std::int64_t u) { return u > t - 2000000 && u < t + 2000000; });
    }
    if (all) {
      ++machine;
      std::printf("  whole-machine stall ending at %.2f s\n", static_cast<double>(t - t0) * 1e-9);
    }
  }
  std::printf("whole-machine stalls (> 5 ms on all %d CPUs at once): %d in %.0f s\n", ncpu, machine,
              seconds);
  return 0;
}
