// kite-tracking_loop: the Smith predictor (paper eq. 5) from the heading command to the
// steering input, with the graded fallbacks (README.md). Wiring only: DDS in and out, the
// wall clock measured here and handed as numbers to kite::cascade::TrackingWatchdog (when
// and on which stamp to step) and kite::cascade::TrackingCore (the ladder of fallbacks).
// Data-driven from kite/state (the critical path acquisition -> estimator -> tracking loop);
// it never waits for guidance: it takes the latest guidance/heading_command from a LatestBox.
// With each steering/command it publishes the hold plan (steering/hold_plan) the actuator
// follows if the commands stop.
#include "cascade/tracking_core.hpp"
#include "cascade/tracking_watchdog.hpp"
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
#include <optional>

namespace {

namespace c = kite::cascade;
kite::svc::RuntimeOptions g_rt;

class TrackingNode : public kite::service::Node {
 public:
  explicit TrackingNode(const kite::service::ServiceContext& ctx) : log_(ctx.logger) {}

  std::string configure(const kite::config::SystemConfig& config) override {
    const kite::svc::CoreSettings cs = kite::svc::core_settings(config);
    ts_ = cs.cascade.ts;
    core_.emplace(cs.smith, cs.cascade);
    kite::svc::apply_realtime(g_rt, *log_);
    const auto dds = kite::svc::dds_settings(config, g_rt);
    watchdog_.emplace(c::watchdog_settings(cs.cascade, dds.deadline_ms() * 1e-3));
    auto p = kite::dds::Participant::create(dds, "tracking_loop");
    if (!p) return p.error();
    participant_ = std::move(*p);
    namespace d = kite::dds;
    auto s = d::KiteStateReader::create(*participant_, d::kKiteState, d::ReaderMode::kWait);
    if (!s) return s.error();
    state_r_ = std::move(*s);
    auto m = d::MeasurementReader::create(*participant_, d::kMeasurement);
    if (!m) return m.error();
    meas_r_ = std::move(*m);
    auto cr = d::HeadingCommandReader::create(
        *participant_, d::kHeadingCommand, d::ReaderMode::kLatestBox,
        [](kite_msgs::HeadingCommand& h) { kite::svc::reserve_bounds(h); });
    if (!cr) return cr.error();
    cmd_r_ = std::move(*cr);
    auto path = d::ReferencePathReader::create(
        *participant_, d::kReferencePath, d::ReaderMode::kLatestBox,
        [](kite_msgs::ReferencePath& m2) { kite::svc::reserve_bounds(m2); });
    if (!path) return path.error();
    path_r_ = std::move(*path);
    auto lim = d::TrackingLimitsReader::create(*participant_, d::kTrackingLimits);
    if (!lim) return lim.error();
    limits_r_ = std::move(*lim);
    auto par = d::ModelParametersReader::create(*participant_, d::kModelParameters);
    if (!par) return par.error();
    params_r_ = std::move(*par);
    auto w = d::SteeringCommandWriter::create(*participant_, d::kSteeringCommand);
    if (!w) return w.error();
    steer_w_ = std::move(*w);
    auto hw = d::HoldPlanWriter::create(*participant_, d::kHoldPlan);
    if (!hw) return hw.error();
    hold_w_ = std::move(*hw);
    kite::svc::reserve_bounds(hold_idl_);
    if (auto e = waiter_.add(*state_r_); !e.empty()) return e;
    if (auto e = health_.configure(*participant_, "tracking_loop"); !e.empty()) return e;
    health_.watch(*state_r_);
    health_.watch(*meas_r_);
    health_.watch(*cmd_r_);
    auto* sw = steer_w_.get();
    health_.watch_writer(d::kSteeringCommand.name, [sw] { return sw->missed_deadlines(); });
    auto* hwp = hold_w_.get();
    health_.watch_writer(d::kHoldPlan.name, [hwp] { return hwp->missed_deadlines(); });
    prev_wall_ = std::chrono::steady_clock::now();
    return standby_.configure(*participant_, "tracking_loop",
                              kite::svc::instance_settings(config, g_rt), log_, d::kSteeringCommand,
                              sw->raw(), {sw->raw(), hwp->raw()});
  }

  kite::service::StepResult step() override {
    take_slow_inputs();
    // Short wait: a silent state must be noticed within one deadline.
    const auto r = waiter_.wait(kWait);
    const auto now_wall = std::chrono::steady_clock::now();
    c::TrackingWatchdog::Input in;
    in.elapsed_ns = static_cast<std::uint64_t>(
        std::chrono::duration_cast<std::chrono::nanoseconds>(now_wall - prev_wall_).count());
    in.wait_ns = static_cast<std::uint64_t>(std::chrono::nanoseconds(kWait).count());
    prev_wall_ = now_wall;
    if (r == kite::dds::WaitResult::kData && state_r_->take_latest(rx_idl_) > 0) {
      in.state = true;
      in.state_stamp_ns = rx_idl_.header().stamp_ns();
    }
    bool new_meas = false;
    if (const auto* meas = meas_r_->latest(&new_meas); meas != nullptr && new_meas) {
      in.meas = true;
      in.meas_stamp_ns = meas->header().stamp_ns();
    }
    const auto d = watchdog_->update(in);
    if (d.state_accepted) {
      kite::svc::to_msg(rx_idl_, &state_);
      have_state_ = true;
    }
    if (d.step != c::TrackingWatchdog::Step::kNone) run(d.now_ns);
    std::uint8_t st = kite_msgs::SERVICE_STARTING;
    if (steps_ > 0) {
      st = out_mode_ == c::kSteeringNormal     ? kite_msgs::SERVICE_RUNNING
           : out_mode_ == c::kSteeringFallback ? kite_msgs::SERVICE_DEGRADED
           : out_mode_ == c::kSteeringStarting ? kite_msgs::SERVICE_STARTING
                                               : kite_msgs::SERVICE_FAULT;
    }
    const auto& w = watchdog_->counters();
    standby_.poll(steer_values);
    if (health_.due(st)) {
      report_ = report();  // built at 2 Hz only, outside the hot path
      health_.ownership(standby_.report());
    }
    health_.poll(st, steer_.header(), core_->counters().rejected() + w.state_future + w.meas_future,
                 0, report_);
    return kite::service::StepResult::kContinue;
  }

  void deactivate() override {
    log_->info("{}", report());
    health_.stopping(steer_.header());
  }

 private:
  void run(std::uint64_t now) {
    health_.cycle_begin();
    bool fresh = false;
    const kite_msgs::HeadingCommand* hc = cmd_r_->latest(&fresh);
    if (hc != nullptr && fresh) {
      kite::svc::to_msg(*hc, paths_.find(hc->path_version()), ts_, &cmd_);
      have_cmd_ = true;
    }
    const auto& out =
        core_->step(now, have_state_ ? &state_ : nullptr, have_cmd_ ? &cmd_ : nullptr);
    kite::svc::to_idl(out, &steer_);
    steer_w_->write(steer_);
    double v[2];
    standby_.own(steer_.header().seq(), v, steer_values(steer_, v));
    // What the actuator steers if this is the last command (docs/hardware-link.md).
    if (core_->hold_plan(&plan_)) {
      kite::svc::to_idl(plan_, steer_.header(), &hold_idl_);
      hold_w_->write(hold_idl_);
    }
    health_.cycle_end();
    if (out.mode != out_mode_ || steps_ == 0)
      log_->info("mode {}", c::steering_mode_name(out.mode));
    out_mode_ = out.mode;
    ++steps_;
  }

  // The values compared with the owner's (kite::standby::kTrackingSync).
  static std::size_t steer_values(const kite_msgs::SteeringCommand& s, double* v) {
    v[0] = s.delta();
    v[1] = static_cast<double>(s.mode());
    return 2;
  }

  std::string report() const {
    const std::string t = c::counters_text(core_->counters(), watchdog_->counters());
    return problem_.empty() ? t : problem_ + "; " + t;
  }

  void take_slow_inputs() {
    bool fresh = false;
    if (const auto* p = params_r_->latest(&fresh); p != nullptr && fresh) {
      kite::svc::to_msg(*p, &params_);
      if (auto e = core_->set_params(params_); !e.empty()) problem_ = "parameters refused: " + e;
    }
    if (const auto* l = limits_r_->latest(&fresh); l != nullptr && fresh) {
      kite::svc::to_msg(*l, &limits_);
      if (auto e = core_->set_limits(limits_); !e.empty()) problem_ = "limits refused: " + e;
    }
    if (const auto* p = path_r_->latest(&fresh); p != nullptr && fresh) paths_.add(*p);
  }

  std::shared_ptr<spdlog::logger> log_;
  double ts_ = 0.01;
  std::optional<c::TrackingCore> core_;
  std::optional<c::TrackingWatchdog> watchdog_;
  std::unique_ptr<kite::dds::Participant> participant_;
  std::unique_ptr<kite::dds::KiteStateReader> state_r_;
  std::unique_ptr<kite::dds::MeasurementReader> meas_r_;
  std::unique_ptr<kite::dds::HeadingCommandReader> cmd_r_;
  std::unique_ptr<kite::dds::ReferencePathReader> path_r_;
  std::unique_ptr<kite::dds::TrackingLimitsReader> limits_r_;
  std::unique_ptr<kite::dds::ModelParametersReader> params_r_;
  std::unique_ptr<kite::dds::SteeringCommandWriter> steer_w_;
  std::unique_ptr<kite::dds::HoldPlanWriter> hold_w_;
  kite::dds::DataWaiter waiter_;
  kite::svc::HealthReporter health_;
  kite::svc::Standby<kite::dds::SteeringCommandReader> standby_{kite::standby::kTrackingSync};
  kite::svc::PathStore paths_;
  kite_msgs::KiteState rx_idl_;
  c::KiteStateMsg state_;
  c::HeadingCommandMsg cmd_;
  c::ModelParametersMsg params_;
  c::TrackingLimitsMsg limits_;
  kite_msgs::SteeringCommand steer_;
  kite::tracking::HoldPlan plan_;
  kite_msgs::HoldPlan hold_idl_;
  bool have_state_ = false;
  bool have_cmd_ = false;
  std::uint8_t out_mode_ = c::kSteeringFault;
  std::uint64_t steps_ = 0;
  static constexpr std::chrono::milliseconds kWait{2};
  std::chrono::steady_clock::time_point prev_wall_{};  // the previous wake-up of step()
  std::string problem_;
  std::string report_;
};

}  // namespace

int main(int argc, char** argv) {
  kite::service::ServiceSpec spec;
  spec.name = "tracking_loop";
  spec.description = "kite/state + latest heading command in, steering/command out";
  spec.factory = [](const kite::service::ServiceContext& ctx) {
    return std::make_unique<TrackingNode>(ctx);
  };
  spec.add_options = [](CLI::App& app) { kite::svc::add_runtime_options(app, &g_rt); };
  return kite::service::run_service(argc, argv, spec);
}
