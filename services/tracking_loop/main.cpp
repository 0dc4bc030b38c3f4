// kite-tracking_loop: the Smith predictor (paper eq. 5) from the heading command to the
// steering input, with the fallbacks (README.md), wrapping kite::cascade::TrackingCore.
// Data-driven from kite/state (the critical path acquisition -> estimator -> tracking
// loop); it never waits for guidance: it takes the latest guidance/heading_command from a
// LatestBox and the core follows that command's plan sample for the current stamp.
// Fallbacks (decided in the core from the stamps):
//  - guidance silent (command older than the deadline) -> the last plan sample by sample,
//    then a safe heading towards the zenith; mode FALLBACK, health DEGRADED;
//  - state alive but not converged (ESTIMATE_INITIALIZING: start-up, estimator restart) ->
//    neutral steering, mode STARTING, health STARTING (not a fault);
//  - nothing at all yet (no measurement, no state: the plant is not reporting) -> no
//    steering/command is published, health STARTING;
//  - state silent -> neutral steering, mode FAULT, health FAULT. Silence of kite/state is
//    detected from the reader's DEADLINE event (or, before the first sample, from the
//    wall clock); the step then runs on the latest kite/measurement stamp, at least one
//    deadline after the last state, so the core sees the state as stale.
#include "cascade/tracking_core.hpp"
#include "dds/data_waiter.hpp"
#include "dds/messages.hpp"
#include "dds/stamp.hpp"
#include "service/service.hpp"
#include "svc_common/convert.hpp"
#include "svc_common/core_settings.hpp"
#include "svc_common/health.hpp"
#include "svc_common/runtime.hpp"

#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <optional>

namespace {

kite::svc::RuntimeOptions g_rt;

class TrackingNode : public kite::service::Node {
 public:
  explicit TrackingNode(const kite::service::ServiceContext& ctx) : log_(ctx.logger) {}

  std::string configure(const kite::config::SystemConfig& config) override {
    const kite::svc::CoreSettings cs = kite::svc::core_settings(config);
    ts_ = cs.cascade.ts;
    ts_ns_ = static_cast<uint64_t>(ts_ * 1e9);
    core_.emplace(cs.smith, cs.cascade);
    kite::svc::apply_realtime(g_rt, *log_);
    const auto dds = kite::svc::dds_settings(config, g_rt);
    deadline_ns_ = static_cast<uint64_t>(dds.deadline_ms()) * 1000000ULL;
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
    auto c = d::HeadingCommandReader::create(
        *participant_, d::kHeadingCommand, d::ReaderMode::kLatestBox,
        [](kite_msgs::HeadingCommand& h) { kite::svc::reserve_bounds(h); });
    if (!c) return c.error();
    cmd_r_ = std::move(*c);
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
    if (auto e = waiter_.add(*state_r_); !e.empty()) return e;
    if (auto e = health_.configure(*participant_, "tracking_loop"); !e.empty()) return e;
    health_.watch(*state_r_);
    health_.watch(*meas_r_);
    health_.watch(*cmd_r_);
    auto* sw = steer_w_.get();
    health_.watch_writer(d::kSteeringCommand.name, [sw] { return sw->missed_deadlines(); });
    last_state_rx_ = prev_wall_ = std::chrono::steady_clock::now();
    return {};
  }

  kite::service::StepResult step() override {
    take_slow_inputs();
    // Short wait: a silent state must turn into FAULT within one deadline.
    const auto r = waiter_.wait(kWait);
    const auto now_wall = std::chrono::steady_clock::now();
    // Held off the CPU (the loop wakes every kWait at most): during a stall of the machine
    // neither this loop nor the chain upstream could run, so that time is not silence of
    // the estimator; the silence clock pauses for it, and after the stall the chain gets
    // its deadline to deliver. A dead estimator is still reported one observed deadline
    // after its last state.
    const auto held = now_wall - prev_wall_ - kWait;
    if (held > std::chrono::nanoseconds(ts_ns_)) last_state_rx_ += held;
    prev_wall_ = now_wall;
    bool new_meas = false;
    const kite_msgs::Measurement* meas = meas_r_->latest(&new_meas);
    if (r == kite::dds::WaitResult::kData && state_r_->take_latest(state_idl_) > 0) {
      kite::svc::to_msg(state_idl_, &state_);
      have_state_ = true;
      last_state_rx_ = now_wall;
      meas_since_state_ = false;
      const uint64_t now = state_.header.stamp_ns;
      run(now);
    } else {
      // State silent for a deadline (DDS event, or wall clock before any sample): step on
      // the measurement clock, once per new measurement (or per period without any).
      const uint64_t silent_ns = static_cast<uint64_t>(
          std::chrono::duration_cast<std::chrono::nanoseconds>(now_wall - last_state_rx_).count());
      // The measurement clock alive (a measurement since the last state): the estimator is
      // silent -> FAULT after one deadline. Nothing at all since the last state (the whole
      // host stalled, or the acquisition died): one more period of grace first, so that
      // after a stall of the machine the frame that the (lower-priority) plant and chain
      // still deliver is taken instead of a FAULT cycle; a dead clock still gives FAULT.
      // Only a measurement newer than that state counts: the one the state was made from
      // can reach this reader after the state (the estimator, above the acquisition,
      // publishes before the acquisition's write has reached every reader).
      if (new_meas && (!have_state_ || meas->header().stamp_ns() > state_.header.stamp_ns)) {
        meas_since_state_ = true;
      }
      const bool silent =
          silent_ns >= deadline_ns_ + (meas_since_state_ || !have_state_ ? 0 : ts_ns_);
      if (silent) {
        uint64_t now = last_now_ + ts_ns_;
        const bool tick =
            new_meas || now_wall - last_fault_step_ >= std::chrono::nanoseconds(ts_ns_);
        if (meas != nullptr && new_meas) now = std::max(now, meas->header().stamp_ns());
        if (have_state_) now = std::max(now, state_.header.stamp_ns + deadline_ns_);
        // Before the first measurement or state nothing flies yet: publish nothing (the
        // actuator holds neutral); from the first measurement on a silent state is a FAULT.
        if (tick && (meas != nullptr || have_state_)) {
          last_fault_step_ = now_wall;
          run(now);
        }
      }
    }
    uint8_t st = kite_msgs::SERVICE_STARTING;
    if (steps_ > 0) {
      st = out_mode_ == kite::cascade::kSteeringNormal     ? kite_msgs::SERVICE_RUNNING
           : out_mode_ == kite::cascade::kSteeringFallback ? kite_msgs::SERVICE_DEGRADED
           : out_mode_ == kite::cascade::kSteeringStarting ? kite_msgs::SERVICE_STARTING
                                                           : kite_msgs::SERVICE_FAULT;
    }
    health_.poll(st, steer_.header(), 0, 0, problem_);
    return kite::service::StepResult::kContinue;
  }

  void deactivate() override { health_.stopping(steer_.header()); }

 private:
  void run(uint64_t now) {
    health_.cycle_begin();
    bool fresh = false;
    const kite_msgs::HeadingCommand* c = cmd_r_->latest(&fresh);
    if (c != nullptr && fresh) {
      kite::svc::to_msg(*c, paths_.find(c->path_version()), ts_, &cmd_);
      have_cmd_ = true;
    }
    const auto& out =
        core_->step(now, have_state_ ? &state_ : nullptr, have_cmd_ ? &cmd_ : nullptr);
    kite::svc::to_idl(out, &steer_);
    steer_w_->write(steer_);
    health_.cycle_end();
    if (out.mode != out_mode_ || steps_ == 0) {
      log_->info("mode {}", out.mode == kite::cascade::kSteeringNormal     ? "NORMAL"
                            : out.mode == kite::cascade::kSteeringFallback ? "FALLBACK"
                            : out.mode == kite::cascade::kSteeringStarting ? "STARTING"
                                                                           : "FAULT");
    }
    out_mode_ = out.mode;
    last_now_ = now;
    ++steps_;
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
  uint64_t ts_ns_ = 10000000;
  uint64_t deadline_ns_ = 15000000;
  std::optional<kite::cascade::TrackingCore> core_;
  std::unique_ptr<kite::dds::Participant> participant_;
  std::unique_ptr<kite::dds::KiteStateReader> state_r_;
  std::unique_ptr<kite::dds::MeasurementReader> meas_r_;
  std::unique_ptr<kite::dds::HeadingCommandReader> cmd_r_;
  std::unique_ptr<kite::dds::ReferencePathReader> path_r_;
  std::unique_ptr<kite::dds::TrackingLimitsReader> limits_r_;
  std::unique_ptr<kite::dds::ModelParametersReader> params_r_;
  std::unique_ptr<kite::dds::SteeringCommandWriter> steer_w_;
  kite::dds::DataWaiter waiter_;
  kite::svc::HealthReporter health_;
  kite::svc::PathStore paths_;
  kite_msgs::KiteState state_idl_;
  kite::cascade::KiteStateMsg state_;
  kite::cascade::HeadingCommandMsg cmd_;
  kite::cascade::ModelParametersMsg params_;
  kite::cascade::TrackingLimitsMsg limits_;
  kite_msgs::SteeringCommand steer_;
  bool have_state_ = false;
  bool have_cmd_ = false;
  bool meas_since_state_ = false;  // a kite/measurement arrived after the latest kite/state
  uint8_t out_mode_ = kite::cascade::kSteeringFault;
  uint64_t steps_ = 0;
  uint64_t last_now_ = 0;
  static constexpr std::chrono::milliseconds kWait{2};
  std::chrono::steady_clock::time_point last_state_rx_{};
  std::chrono::steady_clock::time_point prev_wall_{};  // the previous wake-up of step()
  std::chrono::steady_clock::time_point last_fault_step_{};
  std::string problem_;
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
