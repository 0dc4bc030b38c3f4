// kite-service-probe: a node that steps until stopped, or fails at a chosen stage. It lets
// the tests check the lifecycle of run_service (signals, exit codes) as a real process.
#include "service/service.hpp"

#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include <chrono>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>

namespace {

using kite::service::StepResult;

struct ProbeOptions {
  std::string fail_at = "none";  // none | configure | activate | step | throw
  int steps = 0;                 // finish after this many steps; 0: until stopped
};

class ProbeNode : public kite::service::Node {
 public:
  ProbeNode(const kite::service::ServiceContext& ctx, const ProbeOptions& o)
      : logger_(ctx.logger), options_(o) {}

  std::string configure(const kite::config::SystemConfig& config) override {
    period_ = std::chrono::duration<double>(config.timing.ts_s);
    return options_.fail_at == "configure" ? "probe asked to fail in configure" : "";
  }
  std::string activate() override {
    if (options_.fail_at == "activate") return "probe asked to fail in activate";
    logger_->info("probe active");
    return {};
  }
  StepResult step() override {
    if (options_.fail_at == "step") return StepResult::kFailed;
    if (options_.fail_at == "throw") throw std::runtime_error("probe asked to throw");
    std::this_thread::sleep_for(period_);
    ++count_;
    return options_.steps > 0 && count_ >= options_.steps ? StepResult::kFinished
                                                          : StepResult::kContinue;
  }
  void deactivate() override { logger_->info("probe deactivated after {} steps", count_); }

 private:
  std::shared_ptr<spdlog::logger> logger_;
  ProbeOptions options_;
  std::chrono::duration<double> period_{0.01};
  int count_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  ProbeOptions options;
  kite::service::ServiceSpec spec;
  spec.name = "kite-service-probe";
  spec.description = "test node of the service lifecycle";
  spec.add_options = [&options](CLI::App& app) {
    app.add_option("--fail-at", options.fail_at, "none|configure|activate|step|throw")
        ->check(CLI::IsMember({"none", "configure", "activate", "step", "throw"}));
    app.add_option("--steps", options.steps, "finish after N steps (0: until stopped)")
        ->check(CLI::Range(0, 1000000000));
  };
  spec.factory = [&options](const kite::service::ServiceContext& ctx) {
    return std::make_unique<ProbeNode>(ctx, options);
  };
  return kite::service::run_service(argc, argv, spec);
}
