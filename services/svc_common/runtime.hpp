// Options every service shell shares beyond run_service's (--config, --set, ...): the DDS
// domain (one per run, so parallel tests never meet) and the periodic-topic deadline, both
// overriding the config's `dds` section when given, and the real-time levers (SCHED_FIFO
// priority, CPU affinity, locked memory). Out-of-range values are command-line errors:
// exit 2 before any DDS entity exists.
//
//   static kite::svc::RuntimeOptions rt;                   // outlives run_service
//   spec.add_options = [](CLI::App& app) { kite::svc::add_runtime_options(app, &rt); };
//   ... in configure(config): kite::svc::apply_realtime(rt, *logger);   // BEFORE the participant
//       auto p = dds::Participant::create(kite::svc::dds_settings(config, rt), name);
#pragma once

#include "config/system_config.hpp"
#include "dds/settings.hpp"

#include <cstdint>
#include <string>

namespace CLI {
class App;
}  // namespace CLI
namespace spdlog {
class logger;
}  // namespace spdlog

namespace kite::svc {

struct RuntimeOptions {
  std::uint32_t domain_id = 0;   // [-] DDS domain, 0..232 (used when domain_id_given)
  double deadline_ms = 16.0;     // [ms] deadline of the 100 Hz topics (when deadline_given)
  bool domain_id_given = false;  // --domain-id was on the command line: overrides dds.domain_id
  bool deadline_given = false;   // --deadline-ms was given: overrides dds.deadline_s
  int rt_priority = 0;           // [-] SCHED_FIFO priority 1..99, 0: normal scheduling
  int cpu = -1;                  // [-] pin the process to this CPU, -1: no affinity
  bool mlock = false;            // lock all current and future memory (mlockall)
  // Issue 14 (docs/services.md "Standby and swap"): which instance this process is.
  std::string instance;        // --instance NAME: overrides service.instance
  std::uint32_t strength = 0;  // [-] --strength N: overrides service.ownership_strength
  bool instance_given = false;
  bool strength_given = false;
};

void add_runtime_options(CLI::App& app, RuntimeOptions* o);

// Applies priority, affinity and memory locking to the calling thread / process; each
// refusal is logged as a warning and the service runs without that lever.
void apply_realtime(const RuntimeOptions& o, spdlog::logger& log);

// The participant settings of a service: the config's `dds` section (validated with the
// config; period = timing.ts_s), with --domain-id / --deadline-ms applied over it when given.
// Participant::create validates the result again (a --deadline-ms that contradicts
// timing.ts_s is refused there, naming dds.deadline_s).
dds::DdsSettings dds_settings(const config::SystemConfig& c, const RuntimeOptions& o);

// The instance of this process: service.instance / service.ownership_strength of the config
// with --instance / --strength applied over them.
dds::InstanceSettings instance_settings(const config::SystemConfig& c, const RuntimeOptions& o);

}  // namespace kite::svc
