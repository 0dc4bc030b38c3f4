// The common main of every service and tool (DESIGN: configure -> activate -> step ->
// deactivate, as in ros2_control). A service's main.cpp is one line:
//
//   int main(int argc, char** argv) {
//     return kite::service::run_service(argc, argv, "mpc_guidance",
//         [](const kite::service::ServiceContext& ctx) { return std::make_unique<MpcNode>(ctx); });
//   }
//
// Command line: --config FILE (default: config/default.yaml of the install or the source
// tree), --overlay FILE (repeatable: merged over it, e.g. a scenario), --set a.b=value
// (repeatable), --log-level LEVEL, --check-config, --help, --version.
//
// Exit codes (kExit*):
//   0  clean stop: SIGINT/SIGTERM, the node finished, --help, --version, --check-config
//   1  runtime failure: configure/activate returned an error, step() failed, an exception
//   2  bad input before start: a config error (missing file, wrong type, out of range,
//      unknown key; also in an --overlay file; an unreadable, oversized or hostile file; a
//      dds.allowed_addresses entry that is not on this host) or a command-line error (an
//      unknown option, a number out of its range). Every config error is printed, one per
//      line, with key path, value, allowed range and the file (or --set) that holds it, and
//      no node (hence no DDS entity) is created.
#pragma once

#include "config/system_config.hpp"

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace CLI {
class App;
}  // namespace CLI
namespace spdlog {
class logger;
}  // namespace spdlog

namespace kite::service {

enum ExitCode : int { kExitOk = 0, kExitFailure = 1, kExitConfigError = 2 };

enum class StepResult {
  kContinue,  // call step() again
  kFinished,  // done (end of a replay, a one-shot tool): deactivate, exit 0
  kFailed,    // unrecoverable: deactivate, exit 1 (the node logs why)
};

// What a node gets at construction. Built after the config was validated.
struct ServiceContext {
  std::string name;         // service name, also the logger name
  std::string version;      // see version()
  std::string config_path;  // the file that was loaded
  std::shared_ptr<spdlog::logger> logger;
  std::vector<config::BoundValue> config_values;  // every key and its effective value
};

// The lifecycle of one service. The constructor and configure() run only on a valid
// configuration; DDS entities are created in configure(), never before.
class Node {
 public:
  virtual ~Node() = default;
  // Takes the node's settings from the validated config and creates its entities.
  // Returns "" on success, otherwise the reason (exit 1).
  virtual std::string configure(const config::SystemConfig& config) = 0;
  // Starts publishing/processing. Returns "" on success, otherwise the reason (exit 1).
  virtual std::string activate() { return {}; }
  // One cycle. A data-driven service waits for its input here with a bounded timeout
  // (<= 100 ms) so that a stop request is seen promptly.
  virtual StepResult step() = 0;
  // Stops and releases entities. Called once after a successful activate(), also on failure.
  virtual void deactivate() {}
};

using NodeFactory = std::function<std::unique_ptr<Node>(const ServiceContext&)>;

struct ServiceSpec {
  std::string name;         // e.g. "mpc_guidance"
  std::string description;  // one line for --help
  NodeFactory factory;
  // Optional: adds service-specific options to the parser; the values must be bound to
  // variables that outlive run_service (e.g. captured by the factory).
  std::function<void(CLI::App&)> add_options;
  // Whether the node creates a DDS participant (whose identity is `name`): then
  // dds.allowed_addresses is also checked against this host's interfaces
  // (config::check_host_addresses) and, with dds.security.enabled, its keystore files are
  // checked before configure; each a config error (exit 2) naming the address or the file.
  // False for tools that only read the configuration (kite-version).
  bool uses_dds = true;
};

int run_service(int argc, char** argv, const ServiceSpec& spec);
int run_service(int argc, char** argv, const std::string& name, NodeFactory factory);

// Set by SIGINT/SIGTERM (async-signal-safe: a lock-free atomic store only) or by
// request_stop(). A second signal while stopping ends the process at once (exit 128+sig).
bool stop_requested();
void request_stop();
void install_signal_handlers();

// "0.1.0" plus " (<git describe>)" when the source tree was a git checkout at configure time.
std::string version();
// config/default.yaml of the install (<prefix>/share/kite_guidance/config) if present,
// else of the source tree.
std::string default_config_path();

}  // namespace kite::service
