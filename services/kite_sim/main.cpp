// kite-kite_sim: the plant in real time (README.md). Every 10 ms (absolute ticks, or
// faster with --rate) it applies the latest steering/command delta (or, after
// sim.actuator.command_timeout_s without one, the latest steering/hold_plan: common/sim
// CommandHold), advances the physical
// plant (common/sim), sends one hardware-link frame (common/hwlink, docs/hardware-link.md)
// over UDP to 127.0.0.1:--udp-port and publishes sim/truth.
#include "dds/messages.hpp"
#include "dds/stamp.hpp"
#include "hwlink/convert.hpp"
#include "hwlink/fault_injector.hpp"
#include "service/cli_checks.hpp"
#include "service/service.hpp"
#include "sim/command_hold.hpp"
#include "sim/kite_plant.hpp"
#include "svc_common/convert.hpp"
#include "svc_common/health.hpp"
#include "svc_common/loopback_udp.hpp"
#include "svc_common/runtime.hpp"

#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;

struct SimOptions {
  kite::svc::RuntimeOptions rt;
  int udp_port = 47800;
  double rate = 1.0;                     // [-] sim seconds per wall second
  double inject_at_s = -1;               // [s] sim time of the fault-injection burst, < 0: none
  std::vector<std::string> link_faults;  // KIND@T_S (hwlink::parse_link_fault)
};
SimOptions g_opt;

class SimNode : public kite::service::Node {
 public:
  explicit SimNode(const kite::service::ServiceContext& ctx) : log_(ctx.logger) {}

  std::string configure(const kite::config::SystemConfig& config) override {
    ts_ = config.timing.ts_s;
    injector_.emplace(ts_, g_opt.inject_at_s);
    for (const auto& text : g_opt.link_faults) {
      kite::hwlink::LinkFaultSpec f;
      std::string err;
      if (!kite::hwlink::parse_link_fault(text, ts_, &f, &err)) return "--link-fault " + err;
      if (!injector_->add(f)) {
        return "--link-fault: at most " +
               std::to_string(kite::hwlink::FaultInjector::kMaxLinkFaults) + " faults";
      }
      log_->info("link fault {} at sim time {} s", kite::hwlink::to_string(f.kind), f.at_s);
    }
    std::string err;
    plant_ = kite::sim::KitePlant::create(config.sim, &err);
    if (!plant_) return "sim settings: " + err;
    hold_.emplace(config.sim.actuator, config.sim.initial.delta_m);
    kite::svc::apply_realtime(g_opt.rt, *log_);
    auto p = kite::dds::Participant::create(kite::svc::dds_settings(config, g_opt.rt), "kite_sim");
    if (!p) return p.error();
    participant_ = std::move(*p);
    auto cmd = kite::dds::SteeringCommandReader::create(*participant_, kite::dds::kSteeringCommand);
    if (!cmd) return cmd.error();
    cmd_ = std::move(*cmd);
    auto plan = kite::dds::HoldPlanReader::create(
        *participant_, kite::dds::kHoldPlan, kite::dds::ReaderMode::kLatestBox,
        [](kite_msgs::HoldPlan& m) { kite::svc::reserve_bounds(m); });
    if (!plan) return plan.error();
    plan_ = std::move(*plan);
    auto truth = kite::dds::Writer<kite_msgs::SimTruth, kite_msgs::SimTruthPubSubType>::create(
        *participant_, kite::dds::kSimTruth);
    if (!truth) return truth.error();
    truth_w_ = std::move(*truth);
    if (auto e = health_.configure(*participant_, "kite_sim"); !e.empty()) return e;
    health_.watch(*cmd_);
    kite::dds::Writer<kite_msgs::SimTruth, kite_msgs::SimTruthPubSubType>* tw = truth_w_.get();
    health_.watch_writer(kite::dds::kSimTruth.name, [tw] { return tw->missed_deadlines(); });
    // Bound to loopback before the first frame (svc_common/loopback_udp.hpp).
    if (auto e = udp_.open(g_opt.udp_port); !e.empty()) return e;
    return {};
  }

  std::string activate() override {
    t0_wall_ = Clock::now();
    t0_stamp_ = kite::dds::now_ns();
    log_->info("plant running at {}x real time, frames to 127.0.0.1:{}", g_opt.rate,
               g_opt.udp_port);
    return {};
  }

  kite::service::StepResult step() override {
    ++tick_;
    const auto wall_period = std::chrono::duration<double>(ts_ / g_opt.rate);
    const auto due = t0_wall_ + std::chrono::duration_cast<Clock::duration>(
                                    wall_period * static_cast<double>(tick_));
    std::this_thread::sleep_until(due);
    health_.cycle_begin();
    // Actuator input: the latest steering command; when none has come for
    // command_timeout_s, the latest hold plan (docs/hardware-link.md).
    const uint64_t now = t0_stamp_ + static_cast<uint64_t>(plant_->time_ns());
    bool fresh = false;
    if (const auto* p = plan_->latest(&fresh); p != nullptr && fresh) {
      hold_->set_plan(p->header().stamp_ns(), p->period(), p->delta().data(),
                      static_cast<int>(p->delta().size()));
    }
    if (const auto* c = cmd_->latest(&fresh); c != nullptr && fresh) {
      if (std::isfinite(c->delta())) {
        hold_->on_command(now, c->delta());
      } else {
        ++rejected_commands_;
      }
    }
    plant_->set_command(hold_->output(now));
    if (hold_->holding() != holding_) {
      holding_ = hold_->holding();
      if (holding_) {
        log_->warn("no steering/command within sim.actuator.command_timeout_s: following {}",
                   hold_->has_plan() ? "the hold plan" : "no plan: the last command is held");
      } else {
        log_->info("steering/command back: following it ({} ticks on the plan so far)",
                   hold_->stats().hold_ticks);
      }
    }
    plant_->step(ts_);
    const kite::sim::SensorSample s = plant_->sample();
    const uint64_t stamp = t0_stamp_ + static_cast<uint64_t>(s.stamp_ns);
    send_frame(kite::hwlink::to_frame(s, t0_stamp_));
    const kite::sim::Truth t = plant_->truth();
    kite::svc::to_idl(t, stamp, s.sequence, &truth_);
    truth_w_->write(truth_);
    health_.cycle_end();
    if (t.crashed && !crash_logged_) {
      log_->error("the kite crashed at t = {:.2f} s", t.t_s());
      crash_logged_ = true;
    }
    const uint8_t state = t.crashed ? kite_msgs::SERVICE_FAULT : kite_msgs::SERVICE_RUNNING;
    health_.poll(state, truth_.header(), rejected_commands_, 0, t.crashed ? "crashed" : "");
    return kite::service::StepResult::kContinue;
  }

  void deactivate() override {
    health_.stopping(truth_.header());
    udp_.close();
  }

 private:
  // One good frame per tick, and the injected faults around it (hwlink::FaultInjector).
  void send_frame(const kite::hwlink::Frame& f) {
    const auto& t = injector_->apply(tick_, f);
    for (size_t i = 0; i < t.n; ++i) udp_.send(t.out[i].bytes.data(), t.out[i].size);
    if (t.what != nullptr) log_->info("injected: {}, seq {}", t.what, t.seq);
  }

  std::shared_ptr<spdlog::logger> log_;
  double ts_ = 0.01;
  std::optional<kite::sim::KitePlant> plant_;
  std::unique_ptr<kite::dds::Participant> participant_;
  std::unique_ptr<kite::dds::SteeringCommandReader> cmd_;
  std::unique_ptr<kite::dds::HoldPlanReader> plan_;
  std::optional<kite::sim::CommandHold> hold_;
  bool holding_ = false;
  std::unique_ptr<kite::dds::Writer<kite_msgs::SimTruth, kite_msgs::SimTruthPubSubType>> truth_w_;
  kite::svc::HealthReporter health_;
  kite_msgs::SimTruth truth_;
  kite::svc::LoopbackUdpSender udp_;
  Clock::time_point t0_wall_;
  uint64_t t0_stamp_ = 0;
  int64_t tick_ = 0;
  uint64_t rejected_commands_ = 0;
  bool crash_logged_ = false;
  std::optional<kite::hwlink::FaultInjector> injector_;
};

}  // namespace

int main(int argc, char** argv) {
  kite::service::ServiceSpec spec;
  spec.name = "kite_sim";
  spec.description = "the kite plant in real time: hardware-link frames out, steering in";
  spec.factory = [](const kite::service::ServiceContext& ctx) {
    return std::make_unique<SimNode>(ctx);
  };
  spec.add_options = [](CLI::App& app) {
    kite::svc::add_runtime_options(app, &g_opt.rt);
    app.add_option("--udp-port", g_opt.udp_port, "UDP port of sensor_acquisition on 127.0.0.1")
        ->check(CLI::Range(1024, 65535))
        ->capture_default_str();
    app.add_option("--rate", g_opt.rate, "sim seconds per wall second")
        ->check(kite::cli::finite_range(0.1, 20.0))
        ->capture_default_str();
    app.add_option("--inject-faults-at", g_opt.inject_at_s,
                   "sim time [s] of a burst of corrupt frames (bad CRC, truncated, NaN, "
                   "out of range, duplicated, reordered), < 0: none")
        ->check(kite::cli::finite_range(-1e6, 1e6, "s"))
        ->capture_default_str();
    app.add_option("--link-fault", g_opt.link_faults,
                   "a fault of the link at sim time T_S (repeatable): forged_future@T_S (one "
                   "frame with sequence +1000, stamp +1000 s, correct CRC), forged_old@T_S "
                   "(-1000, -1000 s), restart@T_S (sequence back to 0, stamps continue), "
                   "replay@T_S (the frames of 4 s earlier again for 1 s, T_S >= 4)")
        ->check([](const std::string& v) {
          kite::hwlink::LinkFaultSpec f;
          std::string err;
          // The period is checked against timing.ts_s again in configure().
          return kite::hwlink::parse_link_fault(v, 0.01, &f, &err) ? std::string() : err;
        });
  };
  return kite::service::run_service(argc, argv, spec);
}
