#include "svc_common/runtime.hpp"
#include "service/cli_checks.hpp"

#include "dds/realtime.hpp"

#include <sched.h>
#include <spdlog/spdlog.h>
#include <sys/mman.h>
#include <CLI/CLI.hpp>

#include <cerrno>
#include <cstring>

namespace kite::svc {

void add_runtime_options(CLI::App& app, RuntimeOptions* o) {
  // Function options: they record that the flag was given, so that only an explicit flag
  // overrides the config's dds section.
  app.add_option_function<std::uint32_t>(
         "--domain-id",
         [o](const std::uint32_t& v) {
           o->domain_id = v;
           o->domain_id_given = true;
         },
         "DDS domain id (one per run); default dds.domain_id of the config")
      ->check(CLI::Range(0, 232));
  app.add_option_function<double>(
         "--deadline-ms",
         [o](const double& v) {
           o->deadline_ms = v;
           o->deadline_given = true;
         },
         "DEADLINE of the 100 Hz topics [ms] (16 = 15 ms effective); default dds.deadline_s")
      ->check(kite::cli::finite_range(11.5, 20.0, "ms"));
  app.add_option("--rt-priority", o->rt_priority, "SCHED_FIFO priority, 0 = off")
      ->check(CLI::Range(0, 99))
      ->capture_default_str();
  app.add_option("--cpu", o->cpu, "pin to this CPU, -1 = no affinity")
      ->check(CLI::Range(-1, 1023))
      ->capture_default_str();
  app.add_flag("--mlock", o->mlock, "lock memory (mlockall)");
  app.add_option_function<std::string>(
         "--instance",
         [o](const std::string& v) {
           o->instance = v;
           o->instance_given = true;
         },
         "instance name when several run (issue 14); default service.instance")
      ->check(CLI::Validator(
          [](std::string& v) {
            const std::string e = dds::check_instance_name(v);
            return e.empty() ? std::string() : "'" + v + "': " + e;
          },
          "NAME", "instance name"));
  app.add_option_function<std::uint32_t>(
         "--strength",
         [o](const std::uint32_t& v) {
           o->strength = v;
           o->strength_given = true;
         },
         "ownership strength of the output writers; default service.ownership_strength")
      ->check(CLI::Range(0, dds::InstanceSettings::kMaxOwnershipStrength));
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

dds::DdsSettings dds_settings(const config::SystemConfig& c, const RuntimeOptions& o) {
  dds::DdsSettings s = c.dds_settings();
  if (o.domain_id_given) s.domain_id = o.domain_id;
  if (o.deadline_given) s.deadline_s = o.deadline_ms * 1e-3;
  if (o.strength_given) s.ownership_strength = o.strength;
  return s;
}

dds::InstanceSettings instance_settings(const config::SystemConfig& c, const RuntimeOptions& o) {
  dds::InstanceSettings s = c.service;
  if (o.instance_given) s.instance = o.instance;
  if (o.strength_given) s.ownership_strength = static_cast<int>(o.strength);
  return s;
}

}  // namespace kite::svc
