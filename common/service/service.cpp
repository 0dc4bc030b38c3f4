#include "service/service.hpp"

#include "dds/security.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include <unistd.h>
#include <atomic>
#include <csignal>
#include <exception>
#include <filesystem>

#ifndef KITE_VERSION
#define KITE_VERSION "unknown"
#endif
#ifndef KITE_GIT_DESCRIBE
#define KITE_GIT_DESCRIBE ""
#endif
#ifndef KITE_SOURCE_DIR
#define KITE_SOURCE_DIR "."
#endif

namespace kite::service {

namespace {

std::atomic<bool> g_stop{false};
static_assert(std::atomic<bool>::is_always_lock_free, "the signal handler needs a lock-free flag");

extern "C" void on_signal(int sig) {
  if (g_stop.exchange(true)) _exit(128 + sig);  // second signal: the user insists
}

std::shared_ptr<spdlog::logger> make_logger(const std::string& name) {
  if (auto existing = spdlog::get(name)) return existing;
  auto logger = spdlog::stderr_color_mt(name);
  logger->set_pattern("[%Y-%m-%d %H:%M:%S.%e] [%n] [%^%l%$] %v");
  return logger;
}

}  // namespace

bool stop_requested() { return g_stop.load(std::memory_order_relaxed); }
void request_stop() { g_stop.store(true); }

void install_signal_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;  // no SA_RESTART: a blocking wait returns EINTR and sees the flag
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

std::string version() {
  const std::string git = KITE_GIT_DESCRIBE;
  return git.empty() ? std::string(KITE_VERSION) : std::string(KITE_VERSION) + " (" + git + ")";
}

std::string default_config_path() {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed =
        exe.parent_path().parent_path() / "share" / "kite_guidance" / "config" / "default.yaml";
    if (fs::exists(installed, ec)) return installed.string();
  }
  return (fs::path(KITE_SOURCE_DIR) / "config" / "default.yaml").string();
}

int run_service(int argc, char** argv, const std::string& name, NodeFactory factory) {
  ServiceSpec spec;
  spec.name = name;
  spec.factory = std::move(factory);
  return run_service(argc, argv, spec);
}

int run_service(int argc, char** argv, const ServiceSpec& spec) {
  CLI::App app{spec.description.empty() ? spec.name : spec.name + ": " + spec.description,
               spec.name};
  std::string config_path = default_config_path();
  std::vector<std::string> overlays;
  std::vector<std::string> overrides;
  std::string log_level = "info";
  bool check_only = false;
  app.add_option("-c,--config", config_path, "YAML configuration file")->capture_default_str();
  app.add_option("--overlay", overlays,
                 "YAML file merged over --config, e.g. a scenario (repeatable, in order)")
      ->type_name("FILE")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  app.add_option("--set", overrides, "Override a config key: --set mpc.horizon=40 (repeatable)")
      ->type_name("KEY=VALUE")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  app.add_option("--log-level", log_level, "Log level")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "critical", "off"}))
      ->capture_default_str();
  app.add_flag("--check-config", check_only,
               "Validate the configuration, print every key's effective value, exit");
  app.set_version_flag("--version", spec.name + " " + version());
  app.footer("Exit codes: 0 clean stop, 1 runtime failure, 2 bad configuration or command line.");
  if (spec.add_options) spec.add_options(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);  // prints help, version or the parse error
    return rc == 0 ? kExitOk : kExitConfigError;
  }

  auto logger = make_logger(spec.name);
  logger->set_level(spdlog::level::from_str(log_level));
  spdlog::set_default_logger(logger);

  // Configuration first: nothing else exists until it is valid.
  const auto loaded = spec.uses_dds
                          ? config::load_system_config(config_path, overlays, overrides,
                                                       config::local_interface_addresses())
                          : config::load_system_config(config_path, overlays, overrides);
  if (!loaded.ok()) {
    // Each error names the file (or --set) that holds its value; the headline names them all.
    std::string files = config_path;
    for (const auto& o : overlays) files += " + " + o;
    logger->error("invalid configuration {} ({} error{}):", files, loaded.errors.size(),
                  loaded.errors.size() == 1 ? "" : "s");
    for (const auto& e : loaded.errors) logger->error("  {}", e.to_string());
    return kExitConfigError;
  }
  logger->info("{} {} with config {}", spec.name, version(), config_path);
  // DDS Security files of this service's identity: a configuration error before any entity
  // (the participant factory checks them again for participants made outside a service).
  const auto& sec = loaded.config.dds.security;
  if (spec.uses_dds && sec.enabled) {
    const std::string id = dds::security_identity(sec, spec.name);
    if (const std::string e = dds::check_security_files(dds::security_files(sec, id), id);
        !e.empty()) {
      logger->error("invalid configuration {}: dds.security (identity '{}'): {}", config_path, id,
                    e);
      return kExitConfigError;
    }
    logger->info("dds.security: on, identity '{}', keystore {}", id, sec.keystore);
  } else if (spec.uses_dds) {
    logger->warn("dds.security: OFF (dds.security.enabled false): unauthenticated, unencrypted");
  }
  if (check_only) {
    std::fputs(config::format_values(loaded.values).c_str(), stdout);
    return kExitOk;
  }

  install_signal_handlers();
  ServiceContext ctx{spec.name, version(), config_path, logger, loaded.values};
  std::unique_ptr<Node> node;
  bool active = false;
  int rc = kExitOk;
  try {
    node = spec.factory(ctx);
    if (!node) {
      logger->error("no node created");
      return kExitFailure;
    }
    if (std::string err = node->configure(loaded.config); !err.empty()) {
      logger->error("configure failed: {}", err);
      return kExitFailure;
    }
    if (std::string err = node->activate(); !err.empty()) {
      logger->error("activate failed: {}", err);
      return kExitFailure;
    }
    active = true;
    while (!stop_requested()) {
      const StepResult r = node->step();
      if (r == StepResult::kFinished) break;
      if (r == StepResult::kFailed) {
        logger->error("step failed, stopping");
        rc = kExitFailure;
        break;
      }
    }
    if (stop_requested()) logger->info("stop requested");
    active = false;
    node->deactivate();
  } catch (const std::exception& e) {
    logger->error("unexpected exception: {}", e.what());
    rc = kExitFailure;
    if (active && node) {
      try {
        node->deactivate();
      } catch (const std::exception& e2) {
        logger->error("deactivate failed: {}", e2.what());
      }
    }
  }
  logger->info("stopped (exit {})", rc);
  logger->flush();
  return rc;
}

}  // namespace kite::service
