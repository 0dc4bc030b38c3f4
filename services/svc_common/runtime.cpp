#include "svc_common/runtime.hpp"

#include "dds/realtime.hpp"

#include <sched.h>
#include <spdlog/spdlog.h>
#include <sys/mman.h>
#include <CLI/CLI.hpp>

#include <cerrno>
#include <cstring>

namespace kite::svc {

void add_runtime_options(CLI::App& app, RuntimeOptions* o) {
  app.add_option("--domain-id", o->domain_id, "DDS domain id (one per run)")
      ->check(CLI::Range(0, 232))
      ->capture_default_str();
  app.add_option("--deadline-ms", o->deadline_ms,
                 "DEADLINE of the 100 Hz topics [ms] (16 = 15 ms effective)")
      ->check(CLI::Range(11.5, 20.0))
      ->capture_default_str();
  app.add_option("--rt-priority", o->rt_priority, "SCHED_FIFO priority, 0 = off")
      ->check(CLI::Range(0, 99))
      ->capture_default_str();
  app.add_option("--cpu", o->cpu, "pin to this CPU, -1 = no affinity")
      ->check(CLI::Range(-1, 1023))
      ->capture_default_str();
  app.add_flag("--mlock", o->mlock, "lock memory (mlockall)");
}

void apply_realtime(const RuntimeOptions& o, spdlog::logger& log) {
  if (o.cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(o.cpu, &set);
    if (sched_setaffinity(0, sizeof(set), &set) != 0) {
      log.warn("CPU affinity {} refused: {} (running unpinned)", o.cpu, std::strerror(errno));
    } else {
      log.info("pinned to CPU {}", o.cpu);
    }
  }
  if (o.rt_priority > 0) {
    const std::string e = dds::set_realtime_priority(o.rt_priority);
    if (!e.empty()) {
      log.warn("{} (running with normal scheduling)", e);
    } else {
      log.info("SCHED_FIFO priority {}", o.rt_priority);
    }
  }
  if (o.mlock) {
    if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
      log.warn("mlockall refused: {} (memory not locked)", std::strerror(errno));
    } else {
      log.info("memory locked");
    }
  }
}

dds::DdsSettings dds_settings(const RuntimeOptions& o) {
  dds::DdsSettings s;
  s.domain_id = o.domain_id;
  s.deadline_s = o.deadline_ms * 1e-3;
  return s;
}

}  // namespace kite::svc
