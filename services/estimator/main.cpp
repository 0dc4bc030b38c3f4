// kite-estimator: state estimation and online identification (README.md), wrapping
// kite::cascade::EstimatorCore. Data-driven: every kite/measurement sample is one step;
// the steering delta applied since the previous sample is the latest steering/command.
// Writes kite/state per sample and model/parameters (reliable, transient-local) at start
// and whenever the identifier accepts a fit.
#include "cascade/estimator_core.hpp"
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

kite::svc::RuntimeOptions g_rt;

class EstimatorNode : public kite::service::Node {
 public:
  explicit EstimatorNode(const kite::service::ServiceContext& ctx) : log_(ctx.logger) {}

  std::string configure(const kite::config::SystemConfig& config) override {
    const kite::svc::CoreSettings cs = kite::svc::core_settings(config);
    core_.emplace(cs.estimator, cs.identifier, cs.cascade);
    kite::svc::apply_realtime(g_rt, *log_);
    auto p = kite::dds::Participant::create(kite::svc::dds_settings(config, g_rt), "estimator");
    if (!p) return p.error();
    participant_ = std::move(*p);
    auto m = kite::dds::MeasurementReader::create(*participant_, kite::dds::kMeasurement,
                                                  kite::dds::ReaderMode::kWait);
    if (!m) return m.error();
    meas_r_ = std::move(*m);
    auto c = kite::dds::SteeringCommandReader::create(*participant_, kite::dds::kSteeringCommand);
    if (!c) return c.error();
    cmd_r_ = std::move(*c);
    auto s = kite::dds::KiteStateWriter::create(*participant_, kite::dds::kKiteState);
    if (!s) return s.error();
    state_w_ = std::move(*s);
    auto mp = kite::dds::ModelParametersWriter::create(*participant_, kite::dds::kModelParameters);
    if (!mp) return mp.error();
    params_w_ = std::move(*mp);
    if (auto e = waiter_.add(*meas_r_); !e.empty()) return e;
    if (auto e = health_.configure(*participant_, "estimator"); !e.empty()) return e;
    health_.watch(*meas_r_);
    health_.watch(*cmd_r_);
    auto* sw = state_w_.get();
    health_.watch_writer(kite::dds::kKiteState.name, [sw] { return sw->missed_deadlines(); });
    return standby_.configure(*participant_, "estimator",
                              kite::svc::instance_settings(config, g_rt), log_,
                              kite::dds::kKiteState, sw->raw(), {sw->raw(), params_w_->raw()});
  }

  std::string activate() override {
    // The initial guess, so that the planner can plan before the first identification.
    kite::svc::to_idl(core_->initial_parameters(), &params_);
    params_w_->write(params_);
    return {};
  }

  kite::service::StepResult step() override {
    const auto r = waiter_.wait(std::chrono::milliseconds(100));
    if (r == kite::dds::WaitResult::kData && meas_r_->take_latest(meas_idl_) > 0) {
      health_.cycle_begin();
      kite::svc::to_msg(meas_idl_, &meas_);
      if (const auto* c = cmd_r_->latest(); c != nullptr) delta_ = c->delta();
      // The receive time (monotonic) lets the core's input guard bound a stamp's lead.
      const auto rx = std::chrono::duration_cast<std::chrono::nanoseconds>(
                          std::chrono::steady_clock::now().time_since_epoch())
                          .count();
      const auto& out = core_->step(meas_, delta_, static_cast<std::uint64_t>(rx));
      if (out.state_published) {
        kite::svc::to_idl(out.state, &state_);
        state_w_->write(state_);
        double v[4];
        standby_.own(state_.header().seq(), v, state_values(state_, v));
      }
      health_.cycle_end();
      // Gaps bridged and restarts are rare events: one line each (docs/estimation.md "Gaps").
      const auto& c = core_->estimator().estimate().counters;
      if (c.bridged != bridged_ || c.resets != resets_) {
        const double gap_s = static_cast<double>(meas_.header.stamp_ns - last_stamp_ns_) * 1e-9;
        if (c.resets != resets_) {
          log_->warn("filter restarted after {:.3f} s ({} resets, {} lost predictions)", gap_s,
                     c.resets, c.lost);
        } else {
          log_->info("gap of {:.3f} s bridged by prediction ({} gaps)", gap_s, c.bridged);
        }
        bridged_ = c.bridged;
        resets_ = c.resets;
      }
      if (out.state_published) last_stamp_ns_ = meas_.header.stamp_ns;
      if (out.params_updated) {
        kite::svc::to_idl(out.params, &params_);
        params_w_->write(params_);
        log_->info(
            "identified K = {:.3f} rad/(s m), t_d = {:.3f} s, v = {:.1f} m/s, r = {:.1f} m "
            "(update {}, quality {:.2f})",
            out.params.params.K, out.params.params.t_d, out.params.params.v, out.params.params.r,
            out.params.update_count, out.params.quality);
      }
      last_rx_ = std::chrono::steady_clock::now();
      have_data_ = true;
    }
    uint8_t st = kite_msgs::SERVICE_STARTING;
    if (have_data_) {
      const bool fresh =
          std::chrono::steady_clock::now() - last_rx_ < std::chrono::milliseconds(50);
      st = !fresh                                      ? kite_msgs::SERVICE_DEGRADED
           : state_.status() == kite_msgs::ESTIMATE_OK ? kite_msgs::SERVICE_RUNNING
                                                       : kite_msgs::SERVICE_DEGRADED;
    }
    standby_.poll(state_values);
    if (health_.due(st)) {
      health_.ownership(standby_.report());
      // Rejected kite/measurement samples by reason (InputGuard), e.g. "future=10 stale=0 ...".
      core_->input_guard().format(text_, sizeof text_);
    }
    health_.poll(st, state_.header(), rejected_inputs(), 0, text_);
    return kite::service::StepResult::kContinue;
  }

  void deactivate() override { health_.stopping(state_.header()); }

  uint64_t rejected_inputs() const {
    // The guard's counts (stamp, sequence, NaN, range) and the filter's innovation outliers.
    return core_->input_guard().counts().total() +
           core_->estimator().estimate().counters.rejected_outlier;
  }

 private:
  // The values compared with the owner's (kite::standby::kEstimatorSync).
  static std::size_t state_values(const kite_msgs::KiteState& s, double* v) {
    v[0] = s.theta();
    v[1] = s.phi();
    v[2] = s.r();
    v[3] = s.gamma();
    return 4;
  }

  std::shared_ptr<spdlog::logger> log_;
  std::optional<kite::cascade::EstimatorCore> core_;
  std::unique_ptr<kite::dds::Participant> participant_;
  std::unique_ptr<kite::dds::MeasurementReader> meas_r_;
  std::unique_ptr<kite::dds::SteeringCommandReader> cmd_r_;
  std::unique_ptr<kite::dds::KiteStateWriter> state_w_;
  std::unique_ptr<kite::dds::ModelParametersWriter> params_w_;
  kite::dds::DataWaiter waiter_;
  kite::svc::HealthReporter health_;
  kite::svc::Standby<kite::dds::KiteStateReader> standby_{kite::standby::kEstimatorSync};
  kite_msgs::Measurement meas_idl_;
  kite::cascade::MeasurementMsg meas_;
  kite_msgs::KiteState state_;
  kite_msgs::ModelParameters params_;
  double delta_ = 0.0;
  char text_[160] = "";
  std::uint64_t bridged_ = 0, resets_ = 0;
  std::uint64_t last_stamp_ns_ = 0;  // [ns] stamp of the last state published
  bool have_data_ = false;
  std::chrono::steady_clock::time_point last_rx_{};
};

}  // namespace

int main(int argc, char** argv) {
  kite::service::ServiceSpec spec;
  spec.name = "estimator";
  spec.description = "kite/measurement in, kite/state and model/parameters out";
  spec.factory = [](const kite::service::ServiceContext& ctx) {
    return std::make_unique<EstimatorNode>(ctx);
  };
  spec.add_options = [](CLI::App& app) { kite::svc::add_runtime_options(app, &g_rt); };
  return kite::service::run_service(argc, argv, spec);
}
