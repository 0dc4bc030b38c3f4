// kite-swap-dds: the DDS part of a checked hand-over between two instances of a service
// (issue 14, docs/services.md "Standby and swap"; deploy/kite-swap is the tool around it,
// which starts the replacement and retires the old instance).
//
//   kite-swap-dds --service S --new-instance NEW [--old-instance OLD] [--min-sync-cycles N]
//                 [--timeout S] [--result FILE]  (plus the common --config/--set/--domain-id)
//
// 1. Waits until NEW reports on system/health that it is in sync with the owner
//    (in_sync and sync_cycles >= N). Not within --timeout: refused, exit 3, nothing changed;
//    the result says by how much NEW differs (sync_max_diff, sync_field).
// 2. Publishes system/ownership {S, NEW, strength}: one above the strongest instance of S.
// 3. Waits until NEW reports role OWNER with that strength and OLD (--old-instance, else the
//    instance that reported role OWNER at the promotion) no longer OWNER.
//    Not within --promote-timeout: NEW's old strength is restored, exit 4.
// 4. Watches steering/command across the hand-over: the largest interval between samples
//    (receive time here) and the largest jump of their measurement sequence number, from
//    the promotion to --observe seconds after it.
// The result (JSON) goes to --result and stdout. Exit 0 when the hand-over is done.
// Its participant's identity is "kite_swap" (permissions: publish system/ownership only).
#include "dds/data_waiter.hpp"
#include "dds/messages.hpp"
#include "dds/participant.hpp"
#include "dds/stamp.hpp"
#include "dds/topics.hpp"
#include "service/cli_checks.hpp"
#include "service/service.hpp"
#include "svc_common/runtime.hpp"

#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <string>

namespace {

using Clock = std::chrono::steady_clock;
constexpr int kExitRefused = 3;      // the replacement did not converge: nothing changed
constexpr int kExitNotPromoted = 4;  // promoted but not confirmed: old strength restored

struct Options {
  kite::svc::RuntimeOptions rt;
  std::string service;
  std::string new_instance;
  std::string old_instance;
  uint64_t min_sync_cycles = 300;  // [-] 3 s at 100 Hz
  double timeout_s = 30.0;         // [s] for the replacement to be in sync
  double promote_timeout_s = 5.0;  // [s] for the promotion to show on system/health
  double observe_s = 2.0;          // [s] of steering/command watched after the promotion
  std::string result;
} g_opt;
int g_exit = 0;  // the swap's outcome, returned by main (kExitRefused, kExitNotPromoted)

struct InstanceView {
  bool seen = false;
  kite_msgs::Health last;
  Clock::time_point at;
  double max_diff_seen = 0.0;  // largest sync_max_diff over the wait
  uint64_t best_sync_cycles = 0;
};

const char* role_name(kite_msgs::OwnershipRole r) {
  return r == kite_msgs::ROLE_OWNER     ? "owner"
         : r == kite_msgs::ROLE_STANDBY ? "standby"
                                        : "unknown";
}

class SwapNode : public kite::service::Node {
 public:
  explicit SwapNode(const kite::service::ServiceContext& ctx) : log_(ctx.logger) {}

  std::string configure(const kite::config::SystemConfig& config) override {
    if (g_opt.new_instance == g_opt.old_instance) {
      return "--new-instance and --old-instance are both '" + g_opt.new_instance + "'";
    }
    auto p = kite::dds::Participant::create(kite::svc::dds_settings(config, g_opt.rt), "kite_swap");
    if (!p) return p.error();
    participant_ = std::move(*p);
    namespace d = kite::dds;
    auto h = d::HealthReader::create(*participant_, d::kHealth, d::ReaderMode::kWait);
    if (!h) return h.error();
    health_r_ = std::move(*h);
    auto s =
        d::SteeringCommandReader::create(*participant_, d::kSteeringCommand, d::ReaderMode::kWait);
    if (!s) return s.error();
    steer_r_ = std::move(*s);
    auto w = d::OwnershipWriter::create(*participant_, d::kOwnership);
    if (!w) return w.error();
    own_w_ = std::move(*w);
    for (d::ReaderBase* r : {static_cast<d::ReaderBase*>(health_r_.get()),
                             static_cast<d::ReaderBase*>(steer_r_.get())}) {
      if (auto e = waiter_.add(*r); !e.empty()) return e;
    }
    return {};
  }

  std::string activate() override {
    start_ = Clock::now();
    log_->info("swap {}: waiting for instance '{}' to be in sync for {} cycles (timeout {} s)",
               g_opt.service, g_opt.new_instance, g_opt.min_sync_cycles, g_opt.timeout_s);
    return {};
  }

  kite::service::StepResult step() override {
    waiter_.wait(std::chrono::milliseconds(20));
    take_health();
    take_steering();
    const auto now = Clock::now();
    switch (phase_) {
      case Phase::kWaitSync:
        return wait_sync(now);
      case Phase::kPromoting:
        return promoting(now);
      case Phase::kObserving:
        if (now - promoted_at_ > seconds(g_opt.observe_s)) return finish(0, "done", "");
        return kite::service::StepResult::kContinue;
    }
    return kite::service::StepResult::kContinue;
  }

 private:
  enum class Phase { kWaitSync, kPromoting, kObserving };

  static Clock::duration seconds(double s) {
    return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
  }

  void take_health() {
    kite_msgs::Health h;
    eprosima::fastdds::dds::SampleInfo info;
    while (health_r_->raw()->take_next_sample(&h, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data || h.service().to_string() != g_opt.service) continue;
      InstanceView& v = instances_[h.instance().to_string()];
      v.seen = true;
      v.last = h;
      v.at = Clock::now();
      if (h.instance().to_string() == g_opt.new_instance) {
        v.max_diff_seen = std::max(v.max_diff_seen, h.sync_max_diff());
        v.best_sync_cycles = std::max<uint64_t>(v.best_sync_cycles, h.sync_cycles());
      }
    }
  }

  void take_steering() {
    kite_msgs::SteeringCommand c;
    eprosima::fastdds::dds::SampleInfo info;
    while (steer_r_->raw()->take_next_sample(&c, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      const auto now = Clock::now();
      const bool watching = phase_ != Phase::kWaitSync;
      if (watching && have_steer_) {
        const double ms = std::chrono::duration<double, std::milli>(now - last_steer_at_).count();
        steer_max_interval_ms_ = std::max(steer_max_interval_ms_, ms);
        if (c.header().seq() > last_seq_) {
          steer_max_seq_jump_ =
              std::max<uint64_t>(steer_max_seq_jump_, c.header().seq() - last_seq_);
        }
        if (c.mode() == kite_msgs::STEERING_FALLBACK) ++fallback_;
        if (c.mode() == kite_msgs::STEERING_FAULT) ++fault_;
        ++steer_samples_;
      }
      have_steer_ = true;
      last_steer_at_ = now;
      last_seq_ = c.header().seq();
    }
  }

  const InstanceView* view(const std::string& instance) const {
    auto it = instances_.find(instance);
    return it == instances_.end() ? nullptr : &it->second;
  }

  kite::service::StepResult wait_sync(Clock::time_point now) {
    const InstanceView* n = view(g_opt.new_instance);
    if (n != nullptr && n->last.in_sync() && n->last.sync_cycles() >= g_opt.min_sync_cycles) {
      promote(now);
      return kite::service::StepResult::kContinue;
    }
    if (now - start_ > seconds(g_opt.timeout_s)) {
      std::string why;
      if (n == nullptr) {
        why = "no health report from instance '" + g_opt.new_instance + "' of " + g_opt.service;
      } else {
        char buf[512];
        std::snprintf(buf, sizeof buf,
                      "instance '%s' of %s does not converge: largest difference %.6g (%s), "
                      "in sync for %llu of %llu cycles at best",
                      g_opt.new_instance.c_str(), g_opt.service.c_str(), n->max_diff_seen,
                      n->last.sync_field().to_string().c_str(),
                      static_cast<unsigned long long>(n->best_sync_cycles),
                      static_cast<unsigned long long>(g_opt.min_sync_cycles));
        why = buf;
      }
      return finish(kExitRefused, "refused", why);
    }
    return kite::service::StepResult::kContinue;
  }

  void promote(Clock::time_point now) {
    uint32_t top = 0;
    for (const auto& [name, v] : instances_) {
      if (name != g_opt.new_instance && now - v.at < std::chrono::seconds(3)) {
        top = std::max<uint32_t>(top, v.last.ownership_strength());
      }
    }
    // The owner to be replaced: --old-instance, else the instance reporting role owner.
    old_instance_ = g_opt.old_instance;
    for (const auto& [name, v] : instances_) {
      if (old_instance_.empty() && name != g_opt.new_instance &&
          now - v.at < std::chrono::seconds(3) && v.last.role() == kite_msgs::ROLE_OWNER) {
        old_instance_ = name;
      }
    }
    const InstanceView* n = view(g_opt.new_instance);
    new_old_strength_ = n->last.ownership_strength();
    target_strength_ = top + 1;
    sync_cycles_at_promotion_ = n->last.sync_cycles();
    sync_diff_at_promotion_ = n->last.sync_max_diff();
    publish(g_opt.new_instance, target_strength_);
    promoted_at_ = now;
    phase_ = Phase::kPromoting;
    log_->info("swap {}: '{}' in sync for {} cycles (max diff {:.3g}): strength {} -> {}",
               g_opt.service, g_opt.new_instance, sync_cycles_at_promotion_,
               sync_diff_at_promotion_, new_old_strength_, target_strength_);
  }

  void publish(const std::string& instance, uint32_t strength) {
    kite_msgs::OwnershipRequest r;
    r.service(g_opt.service);
    r.instance(instance);
    r.strength(strength);
    r.header().stamp_ns(kite::dds::now_ns());
    own_w_->write(r);
  }

  kite::service::StepResult promoting(Clock::time_point now) {
    const InstanceView* n = view(g_opt.new_instance);
    const InstanceView* o = old_instance_.empty() ? nullptr : view(old_instance_);
    const bool new_owner = n != nullptr && n->at > promoted_at_ &&
                           n->last.role() == kite_msgs::ROLE_OWNER &&
                           n->last.ownership_strength() == target_strength_;
    const bool old_standby =
        o == nullptr || (o->at > promoted_at_ && o->last.role() != kite_msgs::ROLE_OWNER);
    if (new_owner && old_standby) {
      confirm_ms_ = std::chrono::duration<double, std::milli>(now - promoted_at_).count();
      phase_ = Phase::kObserving;
      log_->info("swap {}: '{}' is the owner ({:.0f} ms after the request)", g_opt.service,
                 g_opt.new_instance, confirm_ms_);
      return kite::service::StepResult::kContinue;
    }
    // The request is repeated (reliable, but a late-matched reader would miss it).
    if (now - last_publish_ > std::chrono::milliseconds(500)) {
      publish(g_opt.new_instance, target_strength_);
      last_publish_ = now;
    }
    if (now - promoted_at_ > seconds(g_opt.promote_timeout_s)) {
      publish(g_opt.new_instance, new_old_strength_);
      return finish(kExitNotPromoted, "not_promoted",
                    "instance '" + g_opt.new_instance + "' did not report owner with strength " +
                        std::to_string(target_strength_) + " within " +
                        std::to_string(g_opt.promote_timeout_s) + " s (strength restored to " +
                        std::to_string(new_old_strength_) + ")");
    }
    return kite::service::StepResult::kContinue;
  }

  kite::service::StepResult finish(int code, const char* result, const std::string& why) {
    g_exit = code;
    nlohmann::json j;
    j["service"] = g_opt.service;
    j["new_instance"] = g_opt.new_instance;
    j["old_instance"] = phase_ == Phase::kWaitSync ? g_opt.old_instance : old_instance_;
    j["result"] = result;
    j["reason"] = why;
    j["min_sync_cycles"] = g_opt.min_sync_cycles;
    j["wait_s"] = std::chrono::duration<double>(
                      (phase_ == Phase::kWaitSync ? Clock::now() : promoted_at_) - start_)
                      .count();
    if (const InstanceView* n = view(g_opt.new_instance)) {
      j["sync_max_diff"] = phase_ == Phase::kWaitSync ? n->max_diff_seen : sync_diff_at_promotion_;
      j["sync_field"] = n->last.sync_field().to_string();
      j["sync_cycles"] =
          phase_ == Phase::kWaitSync ? n->best_sync_cycles : sync_cycles_at_promotion_;
      j["role"] = role_name(n->last.role());
    }
    if (phase_ != Phase::kWaitSync) {
      j["strength"] = {{"from", new_old_strength_}, {"to", target_strength_}};
      j["confirm_ms"] = confirm_ms_;
      j["steering"] = {{"samples", steer_samples_},
                       {"max_interval_ms", steer_max_interval_ms_},
                       {"max_seq_jump", steer_max_seq_jump_},
                       {"fallback_cycles", fallback_},
                       {"fault_cycles", fault_}};
    }
    const std::string text = j.dump();
    std::printf("%s\n", text.c_str());
    std::fflush(stdout);
    if (!g_opt.result.empty()) std::ofstream(g_opt.result) << text << "\n";
    if (code != 0) log_->error("swap {}: {}: {}", g_opt.service, result, why);
    return code == 0 ? kite::service::StepResult::kFinished : kite::service::StepResult::kFailed;
  }

  std::shared_ptr<spdlog::logger> log_;
  std::unique_ptr<kite::dds::Participant> participant_;
  std::unique_ptr<kite::dds::HealthReader> health_r_;
  std::unique_ptr<kite::dds::SteeringCommandReader> steer_r_;
  std::unique_ptr<kite::dds::OwnershipWriter> own_w_;
  kite::dds::DataWaiter waiter_;
  Phase phase_ = Phase::kWaitSync;
  std::map<std::string, InstanceView> instances_;
  std::string old_instance_;
  Clock::time_point start_, promoted_at_, last_publish_, last_steer_at_;
  uint32_t target_strength_ = 0, new_old_strength_ = 0;
  uint64_t sync_cycles_at_promotion_ = 0;
  double sync_diff_at_promotion_ = 0.0;
  double confirm_ms_ = 0.0;
  bool have_steer_ = false;
  uint64_t last_seq_ = 0, steer_max_seq_jump_ = 0, steer_samples_ = 0, fallback_ = 0, fault_ = 0;
  double steer_max_interval_ms_ = 0.0;
};

}  // namespace

int main(int argc, char** argv) {
  kite::service::ServiceSpec spec;
  spec.name = "kite_swap";
  spec.description = "the DDS part of a checked hand-over (deploy/kite-swap)";
  spec.factory = [](const kite::service::ServiceContext& ctx) {
    return std::make_unique<SwapNode>(ctx);
  };
  spec.add_options = [](CLI::App& app) {
    kite::svc::add_runtime_options(app, &g_opt.rt);
    app.add_option("--service", g_opt.service, "the service to hand over")
        ->required()
        ->check(CLI::IsMember(
            {"sensor_acquisition", "estimator", "path_planner", "mpc_guidance", "tracking_loop"}));
    app.add_option("--new-instance", g_opt.new_instance, "the replacement's instance name")
        ->required();
    app.add_option("--old-instance", g_opt.old_instance,
                   "the owner's instance name (default: the one reporting role owner)");
    app.add_option("--min-sync-cycles", g_opt.min_sync_cycles,
                   "cycles in sync before the promotion")
        ->check(CLI::Range(uint64_t{1}, uint64_t{1000000}));
    app.add_option("--timeout", g_opt.timeout_s, "seconds for the replacement to be in sync")
        ->check(kite::cli::finite_range(0.1, 3600.0, "s"));
    app.add_option("--promote-timeout", g_opt.promote_timeout_s,
                   "seconds for the promotion to show on system/health")
        ->check(kite::cli::finite_range(0.1, 600.0, "s"));
    app.add_option("--observe", g_opt.observe_s,
                   "seconds of steering/command watched after the promotion")
        ->check(kite::cli::finite_range(0.0, 600.0, "s"));
    app.add_option("--result", g_opt.result, "write the result (JSON) here too");
  };
  const int rc = kite::service::run_service(argc, argv, spec);
  // run_service maps kFailed to 1; the swap's own codes say refused (3) or not promoted (4).
  return rc == kite::service::kExitFailure && g_exit != 0 ? g_exit : rc;
}
