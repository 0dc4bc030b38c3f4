// kite-version: prints the version and the effective configuration, then exits.
// The smallest user of the common service main (service/service.hpp): it goes through the
// same command line, config validation (exit 2 on any config error) and lifecycle as every
// service, so it is also the process-level test of that path.
#include "service/service.hpp"

#include <cstdio>
#include <memory>
#include <string>

namespace {

class VersionNode : public kite::service::Node {
 public:
  explicit VersionNode(kite::service::ServiceContext ctx) : ctx_(std::move(ctx)) {}

  // Nothing to create: the configuration was validated before the node existed.
  std::string configure(const kite::config::SystemConfig& /*config*/) override { return {}; }

  kite::service::StepResult step() override {
    std::printf("kite_guidance %s\nconfig: %s\n%s", ctx_.version.c_str(), ctx_.config_path.c_str(),
                kite::config::format_values(ctx_.config_values).c_str());
    std::fflush(stdout);
    return kite::service::StepResult::kFinished;
  }

 private:
  kite::service::ServiceContext ctx_;
};

}  // namespace

int main(int argc, char** argv) {
  kite::service::ServiceSpec spec;
  spec.name = "kite-version";
  spec.dds_participant = false;  // no DDS: no keystore check
  spec.description = "print the version and the effective configuration";
  spec.factory = [](const kite::service::ServiceContext& ctx) {
    return std::make_unique<VersionNode>(ctx);
  };
  return kite::service::run_service(argc, argv, spec);
}
