// kite-replay's options: the engine's (common/replay/engine.hpp), the runtime options of
// every service and --timing-csv, bound to the command line (options.cpp).
#pragma once

#include <CLI/CLI.hpp>

#include <string>

#include "replay/engine.hpp"
#include "svc_common/runtime.hpp"

namespace kite::replay {

struct Options {
  ReplayOptions replay;
  svc::RuntimeOptions rt;  // --domain-id, --deadline-ms, --rt-priority, --cpu, --mlock
  std::string timing_csv;  // --timing-csv: one row per timed write
};

void add_replay_options(CLI::App& app, Options* o);

}  // namespace kite::replay
