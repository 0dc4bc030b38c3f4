// kite-mpc_guidance: delay compensation and path-following MPC (paper section 3, eq. 10)
// every cycle (README.md), wrapping kite::cascade::GuidanceCore. Data-driven: each
// kite/state sample is one solve; guidance/reference_path, guidance/limits and
// model/parameters (transient-local) are taken whenever new. The MPC's command history
// (delay prediction) is its own past commands: the core uses a steering/command only when
// the tracking loop reports that it did NOT apply the guidance (mode FALLBACK / FAULT after
// having followed it), matched to its state by header seq (GuidanceCore header, README).
#include "cascade/guidance_core.hpp"
#include "dds/data_waiter.hpp"
#include "dds/messages.hpp"
#include "service/service.hpp"
#include "svc_common/convert.hpp"
#include "svc_common/core_settings.hpp"
#include "svc_common/health.hpp"
#include "svc_common/ownership.hpp"
#include "svc_common/runtime.hpp"

#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include <chrono>

namespace {

kite::svc::RuntimeOptions g_rt;

class GuidanceNode : public kite::service::Node {
 public:
  explicit GuidanceNode(const kite::service::ServiceContext& ctx) : log_(ctx.logger) {}

  std::string configure(const kite::config::SystemConfig& config) override {
    const kite::svc::CoreSettings cs = kite::svc::core_settings(config);
    ts_ = cs.cascade.ts;
    if (auto e = core_.configure(cs.mpc, cs.cascade); !e.empty()) return "guidance core: " + e;
    kite::svc::apply_realtime(g_rt, *log_);
    auto p = kite::dds::Participant::create(kite::svc::dds_settings(config, g_rt), "mpc_guidance");
    if (!p) return p.error();
    participant_ = std::move(*p);
    namespace d = kite::dds;
    auto s = d::KiteStateReader::create(*participant_, d::kKiteState, d::ReaderMode::kWait);
    if (!s) return s.error();
    state_r_ = std::move(*s);
    auto path = d::ReferencePathReader::create(
        *participant_, d::kReferencePath, d::ReaderMode::kLatestBox,
        [](kite_msgs::ReferencePath& m) { kite::svc::reserve_bounds(m); });
    if (!path) return path.error();
    path_r_ = std::move(*path);
    auto lim = d::TrackingLimitsReader::create(*participant_, d::kTrackingLimits);
    if (!lim) return lim.error();
    limits_r_ = std::move(*lim);
    auto par = d::ModelParametersReader::create(*participant_, d::kModelParameters);
    if (!par) return par.error();
    params_r_ = std::move(*par);
    auto st = d::SteeringCommandReader::create(*participant_, d::kSteeringCommand);
    if (!st) return st.error();
    steer_r_ = std::move(*st);
    auto w = d::HeadingCommandWriter::create(*participant_, d::kHeadingCommand);
    if (!w) return w.error();
    cmd_w_ = std::move(*w);
    kite::svc::reserve_bounds(cmd_);
    if (auto e = waiter_.add(*state_r_); !e.empty()) return e;
    if (auto e = health_.configure(*participant_, "mpc_guidance"); !e.empty()) return e;
    health_.watch(*state_r_);
    health_.watch(*steer_r_);
    auto* cw = cmd_w_.get();
    health_.watch_writer(d::kHeadingCommand.name, [cw] { return cw->missed_deadlines(); });
    // Issue 14: strength, requests, the owner's commands read back (delay history, sync).
    return standby_.configure(*participant_, "mpc_guidance",
                              kite::svc::instance_settings(config, g_rt), log_, d::kHeadingCommand,
                              cw->raw(), {cw->raw()});
  }

  kite::service::StepResult step() override {
    const auto r = waiter_.wait(std::chrono::milliseconds(100));
    // After the wait: a path / limits / parameters sample that arrived while we waited is
    // in force for this state (a lockstep replay acknowledges it before the next state).
    take_slow_inputs();
    if (r == kite::dds::WaitResult::kData && state_r_->take_latest(state_idl_) > 0) {
      health_.cycle_begin();
      const auto t0 = std::chrono::steady_clock::now();
      bool fresh = false;
      if (const auto* s = steer_r_->latest(&fresh); s != nullptr && fresh) {
        kite::svc::to_msg(*s, &steer_);
        core_.tracking_report(steer_);
      }
      kite::svc::to_msg(state_idl_, &state_);
      kite::cascade::HeadingCommandMsg out = core_.step(state_, rx_now());
      out.solver.solve_time_us =
          static_cast<uint32_t>(std::chrono::duration_cast<std::chrono::microseconds>(
                                    std::chrono::steady_clock::now() - t0)
                                    .count());
      if (!core_.state_rejected()) {  // a rejected state: nothing new to say
        kite::svc::to_idl(out, paths_.find(out.path_version), &cmd_);
        cmd_w_->write(cmd_);
        standby_.own(cmd_.header().seq(), &out.gamma_cmd, 1);
      }
      health_.cycle_end();
      valid_ = out.valid;
      if (out.valid && out.solver.status != kite::cascade::kSolverOptimal) ++solver_problems_;
    }
    // A standby's delay history: the owner's published commands (GuidanceCore::owner_command).
    standby_.poll(
        [](const kite_msgs::HeadingCommand& c, double* v) {
          v[0] = c.gamma_cmd();
          return 1;
        },
        [this](const kite_msgs::HeadingCommand& c) {
          kite::svc::to_msg(c.header(), &owner_header_);
          core_.owner_command(owner_header_, c.gamma_cmd());
        });
    const uint8_t st = !valid_ ? kite_msgs::SERVICE_STARTING : kite_msgs::SERVICE_RUNNING;
    if (health_.due(st)) {
      health_.ownership(standby_.report());
      // Rejected input samples of the four inputs by reason (InputGuard), after the problem.
      char counts[160];
      kite::guard::format(core_.input_counts(), counts, sizeof counts);
      report_ = problem_.empty() ? std::string(counts) : problem_ + "; " + counts;
    }
    health_.poll(st, state_idl_.header(), solver_problems_ + core_.input_counts().total(), 0,
                 report_);
    return kite::service::StepResult::kContinue;
  }

  void deactivate() override { health_.stopping(state_idl_.header()); }

 private:
  static std::uint64_t rx_now() {
    return static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                          std::chrono::steady_clock::now().time_since_epoch())
                                          .count());
  }

  void take_slow_inputs() {
    bool fresh = false;
    if (const auto* p = params_r_->latest(&fresh); p != nullptr && fresh) {
      kite::svc::to_msg(*p, &params_);
      if (auto e = core_.set_params(params_, rx_now()); !e.empty()) {
        problem_ = "parameters refused: " + e;
      }
    }
    if (const auto* l = limits_r_->latest(&fresh); l != nullptr && fresh) {
      kite::svc::to_msg(*l, &limits_);
      if (auto e = core_.set_limits(limits_, rx_now()); !e.empty()) {
        problem_ = "limits refused: " + e;
      }
    }
    if (const auto* p = path_r_->latest(&fresh); p != nullptr && fresh) {
      paths_.add(*p);
      if (auto e = core_.set_path(*paths_.latest(), rx_now()); !e.empty()) {
        problem_ = "path refused: " + e;
      } else {
        log_->info("path {} ({} points)", p->version(), p->points().size());
      }
    }
  }

  std::shared_ptr<spdlog::logger> log_;
  double ts_ = 0.01;
  kite::cascade::GuidanceCore core_;
  std::string report_;
  std::unique_ptr<kite::dds::Participant> participant_;
  std::unique_ptr<kite::dds::KiteStateReader> state_r_;
  std::unique_ptr<kite::dds::ReferencePathReader> path_r_;
  std::unique_ptr<kite::dds::TrackingLimitsReader> limits_r_;
  std::unique_ptr<kite::dds::ModelParametersReader> params_r_;
  std::unique_ptr<kite::dds::SteeringCommandReader> steer_r_;
  std::unique_ptr<kite::dds::HeadingCommandWriter> cmd_w_;
  kite::dds::DataWaiter waiter_;
  kite::svc::HealthReporter health_;
  kite::svc::Standby<kite::dds::HeadingCommandReader> standby_{kite::standby::kMpcSync};
  kite::cascade::Header owner_header_;
  kite::svc::PathStore paths_;
  kite_msgs::KiteState state_idl_;
  kite::cascade::KiteStateMsg state_;
  kite::cascade::ModelParametersMsg params_;
  kite::cascade::TrackingLimitsMsg limits_;
  kite::cascade::SteeringCommandMsg steer_;
  kite_msgs::HeadingCommand cmd_;
  uint64_t solver_problems_ = 0;
  bool valid_ = false;
  std::string problem_;
};

}  // namespace

int main(int argc, char** argv) {
  kite::service::ServiceSpec spec;
  spec.name = "mpc_guidance";
  spec.description = "kite/state in, guidance/heading_command out (delay compensation + MPC)";
  spec.factory = [](const kite::service::ServiceContext& ctx) {
    return std::make_unique<GuidanceNode>(ctx);
  };
  spec.add_options = [](CLI::App& app) { kite::svc::add_runtime_options(app, &g_rt); };
  return kite::service::run_service(argc, argv, spec);
}
