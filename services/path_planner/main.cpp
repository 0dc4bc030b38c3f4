// kite-path_planner: reference path and tracking limits (README.md), wrapping
// kite::cascade::PlannerCore. Event-driven: every new model/parameters sample (reliable,
// transient-local) is one plan; the result goes out on guidance/limits and
// guidance/reference_path (both reliable, transient-local, so a restarted consumer has
// them at once). On a refused plan the previous path and limits stay in force.
#include "cascade/planner_core.hpp"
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
#include <thread>

namespace {

kite::svc::RuntimeOptions g_rt;

class PlannerNode : public kite::service::Node {
 public:
  explicit PlannerNode(const kite::service::ServiceContext& ctx) : log_(ctx.logger) {}

  std::string configure(const kite::config::SystemConfig& config) override {
    const kite::svc::CoreSettings cs = kite::svc::core_settings(config);
    core_.emplace(cs.planner, cs.robust, cs.grid, cs.cascade);
    kite::svc::apply_realtime(g_rt, *log_);
    auto p = kite::dds::Participant::create(kite::svc::dds_settings(config, g_rt), "path_planner");
    if (!p) return p.error();
    participant_ = std::move(*p);
    auto r = kite::dds::ModelParametersReader::create(*participant_, kite::dds::kModelParameters);
    if (!r) return r.error();
    params_r_ = std::move(*r);
    auto l = kite::dds::TrackingLimitsWriter::create(*participant_, kite::dds::kTrackingLimits);
    if (!l) return l.error();
    limits_w_ = std::move(*l);
    auto w = kite::dds::ReferencePathWriter::create(*participant_, kite::dds::kReferencePath);
    if (!w) return w.error();
    path_w_ = std::move(*w);
    kite::svc::reserve_bounds(path_);
    if (auto e = health_.configure(*participant_, "path_planner"); !e.empty()) return e;
    return standby_.configure(
        *participant_, "path_planner", kite::svc::instance_settings(config, g_rt), log_,
        kite::dds::kTrackingLimits, limits_w_->raw(), {limits_w_->raw(), path_w_->raw()});
  }

  kite::service::StepResult step() override {
    bool fresh = false;
    const kite_msgs::ModelParameters* in = params_r_->latest(&fresh);
    if (in != nullptr && fresh) {
      health_.cycle_begin();
      kite::svc::to_msg(*in, &params_);
      // The receive time (monotonic) lets the core's input guard bound a stamp's lead.
      const auto& out = core_->step(
          params_,
          static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                         std::chrono::steady_clock::now().time_since_epoch())
                                         .count()));
      if (out.limits_updated) {
        kite::svc::to_idl(out.limits, &limits_);
        limits_w_->write(limits_);
        double v[5];
        standby_.own(limits_.header().seq(), v, limit_values(limits_, v));
      }
      if (out.path_updated) {
        kite::svc::to_idl(out.path, &path_);
        path_w_->write(path_);
      }
      health_.cycle_end();
      if (!out.error.empty()) {
        problem_ = out.error;
        log_->warn("plan refused: {}", out.error);
      } else {
        problem_.clear();
        log_->info(
            "planned path {} ({} points, omega {:.3f} rad/s) for K = {:.3f}, t_d = {:.3f}: "
            "C0 = {:.3f} m/rad, l_r = {:.3f} rad/s",
            out.path.path_id, out.path.path.size(), out.path.path.omega, params_.params.K,
            params_.params.t_d, out.limits.c0, out.limits.l_r);
      }
      header_ = in->header();
      planned_ = planned_ || out.path_updated;
    }
    const uint8_t st = !planned_          ? kite_msgs::SERVICE_STARTING
                       : problem_.empty() ? kite_msgs::SERVICE_RUNNING
                                          : kite_msgs::SERVICE_DEGRADED;
    standby_.poll(limit_values);
    if (health_.due(st)) {
      health_.ownership(standby_.report());
      // Rejected model/parameters samples by reason (InputGuard) after the latest problem.
      char counts[160];
      kite::guard::format(core_->input_guard().counts(), counts, sizeof counts);
      report_ = problem_.empty() ? std::string(counts) : problem_ + "; " + counts;
    }
    health_.poll(st, header_, core_->input_guard().counts().total(), 0, report_);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));  // slow topic: polled
    return kite::service::StepResult::kContinue;
  }

  std::string report_;

  void deactivate() override {
    health_.stopping(header_);
    // Endpoints before the participant, explicitly (teardown order of the large
    // reliable reference-path writer matters).
    path_w_.reset();
    limits_w_.reset();
    params_r_.reset();
  }

 private:
  // The values compared with the owner's (kite::standby::kPlannerSync).
  static std::size_t limit_values(const kite_msgs::TrackingLimits& l, double* v) {
    v[0] = l.c0();
    v[1] = l.l_r();
    v[2] = l.l_m();
    v[3] = l.robust_stability_margin();
    v[4] = l.robust_performance_margin();
    return 5;
  }

  std::shared_ptr<spdlog::logger> log_;
  std::optional<kite::cascade::PlannerCore> core_;
  std::unique_ptr<kite::dds::Participant> participant_;
  std::unique_ptr<kite::dds::ModelParametersReader> params_r_;
  std::unique_ptr<kite::dds::TrackingLimitsWriter> limits_w_;
  std::unique_ptr<kite::dds::ReferencePathWriter> path_w_;
  kite::svc::HealthReporter health_;
  kite::svc::Standby<kite::dds::TrackingLimitsReader> standby_{kite::standby::kPlannerSync};
  kite::cascade::ModelParametersMsg params_;
  kite_msgs::TrackingLimits limits_;
  kite_msgs::ReferencePath path_;
  kite_msgs::Header header_;
  std::string problem_;
  bool planned_ = false;
};

}  // namespace

int main(int argc, char** argv) {
  kite::service::ServiceSpec spec;
  spec.name = "path_planner";
  spec.description = "model/parameters in, guidance/reference_path and guidance/limits out";
  spec.factory = [](const kite::service::ServiceContext& ctx) {
    return std::make_unique<PlannerNode>(ctx);
  };
  spec.add_options = [](CLI::App& app) { kite::svc::add_runtime_options(app, &g_rt); };
  return kite::service::run_service(argc, argv, spec);
}
