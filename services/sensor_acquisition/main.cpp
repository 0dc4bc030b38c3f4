// kite-sensor_acquisition: the clock of the system (README.md). Receives hardware-link
// datagrams on 127.0.0.1:--udp-port, validates each with hwlink::Validator (length, magic,
// version, CRC, NaN, ranges, then the stream synchroniser: bounded jumps, the receiver's
// clock, resynchronisation to a restarted sender; section `acquisition` of the config),
// converts to SI and publishes kite/measurement with header.stamp_ns = the sensor stamp,
// header.seq = +1 per accepted frame. Every rejected frame is counted by reason
// (system/health) and logged rate-limited (one line per reason per log_interval_s).
#include "dds/messages.hpp"
#include "hwlink/convert.hpp"
#include "hwlink/validator.hpp"
#include "service/rate_limited_log.hpp"
#include "service/service.hpp"
#include "svc_common/convert.hpp"
#include "svc_common/health.hpp"
#include "svc_common/loopback_udp.hpp"
#include "svc_common/runtime.hpp"

#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include <array>
#include <chrono>
#include <cstring>
#include <optional>
#include <string>

namespace {

struct AcqOptions {
  kite::svc::RuntimeOptions rt;
  int udp_port = 47800;
};
AcqOptions g_opt;

class AcquisitionNode : public kite::service::Node {
 public:
  explicit AcquisitionNode(const kite::service::ServiceContext& ctx) : log_(ctx.logger) {}

  std::string configure(const kite::config::SystemConfig& config) override {
    const kite::hwlink::LinkSettings link = config.link_settings();
    validator_.emplace(kite::hwlink::RangeLimits{}, link);
    reject_log_.emplace(static_cast<uint64_t>(link.log_interval_s * 1e9));
    kite::svc::apply_realtime(g_opt.rt, *log_);
    if (auto e = udp_.open(g_opt.udp_port); !e.empty()) return e;
    auto p = kite::dds::Participant::create(kite::svc::dds_settings(config, g_opt.rt),
                                            "sensor_acquisition");
    if (!p) return p.error();
    participant_ = std::move(*p);
    auto w = kite::dds::MeasurementWriter::create(*participant_, kite::dds::kMeasurement);
    if (!w) return w.error();
    meas_w_ = std::move(*w);
    if (auto e = health_.configure(*participant_, "sensor_acquisition"); !e.empty()) return e;
    auto* mw = meas_w_.get();
    health_.watch_writer(kite::dds::kMeasurement.name, [mw] { return mw->missed_deadlines(); });
    text_.reserve(512);
    log_->info(
        "listening on 127.0.0.1:{}; resync: max gap {} s ({} frames), clock tolerance {} s, "
        "new epoch after {} frames",
        g_opt.udp_port, link.max_gap_s, link.max_step_frames(), link.clock_tolerance_s,
        link.resync_frames);
    return {};
  }

  kite::service::StepResult step() override {
    if (udp_.wait(100)) {  // bounded: a stop request is seen within 100 ms
      for (;;) {
        const long n = udp_.receive(buf_.data(), buf_.size());
        if (n < 0) break;  // EAGAIN: drained
        health_.cycle_begin();
        handle(static_cast<size_t>(n), now_ns());
        health_.cycle_end();
      }
    }
    log_rejections();
    report();
    return kite::service::StepResult::kContinue;
  }

  void deactivate() override {
    health_.stopping(msg_.header());
    udp_.close();
  }

 private:
  // The receiver's clock of the link: monotonic, so that a step of the wall clock is not
  // taken for a forged stamp (only differences are used).
  static uint64_t now_ns() {
    return static_cast<uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                     std::chrono::steady_clock::now().time_since_epoch())
                                     .count());
  }

  void handle(size_t n, uint64_t rx_ns) {
    kite::hwlink::Sample s;
    const kite::hwlink::Reject r = validator_->accept(buf_.data(), n, rx_ns, &s);
    if (r != kite::hwlink::Reject::kNone) {
      reject_log_->note(static_cast<size_t>(r));
      return;
    }
    if (s.new_epoch) reject_log_->note(kEpochEvent);
    kite::hwlink::to_measurement(s, ++seq_, &meas_);
    kite::svc::to_idl(meas_, &msg_);
    meas_w_->write(msg_);
    last_rx_ = std::chrono::steady_clock::now();
  }

  // At most one line per reason per acquisition.log_interval_s, with the counts since the
  // previous one (913 KB of log in 10 s of flood before, one line per frame).
  void log_rejections() {
    reject_log_->flush(now_ns(), [this](size_t reason, uint64_t n, uint64_t total,
                                        uint64_t span_ns) {
      // span 0: the first line of this reason; else the time since its previous line.
      const double span_s = static_cast<double>(span_ns) * 1e-9;
      if (reason == kEpochEvent) {
        log_->warn(
            "link resynchronised: new sender epoch adopted ({} since the last such line {:.1f} s "
            "ago, {} in all); longest blind interval {:.0f} ms",
            n, span_s, total, static_cast<double>(validator_->sync().longest_gap_ns()) * 1e-6);
        return;
      }
      log_->warn("rejected frames: {} x {} since the last such line {:.1f} s ago ({} in all)", n,
                 kite::hwlink::to_string(static_cast<kite::hwlink::Reject>(reason)), span_s, total);
    });
  }

  void report() {
    using kite::hwlink::Reject;
    const auto now = std::chrono::steady_clock::now();
    uint8_t state = kite_msgs::SERVICE_STARTING;
    if (seq_ > 0) {
      state = now - last_rx_ < std::chrono::milliseconds(100) ? kite_msgs::SERVICE_RUNNING
                                                              : kite_msgs::SERVICE_DEGRADED;
    }
    if (!health_.due(state)) return;  // the text only when a report goes out (2 Hz)
    // Per-reason counts in the text, e.g. "crc=1 length=1 ..." (the tests parse it).
    text_.clear();
    for (int i = 1; i < static_cast<int>(Reject::kCount); ++i) {
      const auto r = static_cast<Reject>(i);
      text_ += kite::hwlink::to_string(r);
      text_ += '=';
      text_ += std::to_string(validator_->rejected(r));
      text_ += ' ';
    }
    const auto& sync = validator_->sync();
    text_ += "lost=" + std::to_string(validator_->lost());
    text_ += " epochs=" + std::to_string(sync.epochs());
    text_ += " longest_gap_ms=" + std::to_string(sync.longest_gap_ns() / 1000000);
    health_.poll(state, msg_.header(), 0, validator_->rejected_total(), text_);
  }

  std::shared_ptr<spdlog::logger> log_;
  kite::svc::LoopbackUdpReceiver udp_;
  std::array<uint8_t, 2048> buf_{};
  static constexpr size_t kEpochEvent = kite::hwlink::kRejectCount;  // log slot: new epoch
  std::optional<kite::hwlink::Validator> validator_;
  std::optional<kite::service::RateLimitedCounts<kite::hwlink::kRejectCount + 1>> reject_log_;
  kite::cascade::MeasurementMsg meas_;
  std::unique_ptr<kite::dds::Participant> participant_;
  std::unique_ptr<kite::dds::MeasurementWriter> meas_w_;
  kite::svc::HealthReporter health_;
  kite_msgs::Measurement msg_;
  uint64_t seq_ = 0;
  std::chrono::steady_clock::time_point last_rx_{};
  std::string text_;
};

}  // namespace

int main(int argc, char** argv) {
  kite::service::ServiceSpec spec;
  spec.name = "sensor_acquisition";
  spec.description = "hardware-link frames in, validated kite/measurement out (the clock)";
  spec.factory = [](const kite::service::ServiceContext& ctx) {
    return std::make_unique<AcquisitionNode>(ctx);
  };
  spec.add_options = [](CLI::App& app) {
    kite::svc::add_runtime_options(app, &g_opt.rt);
    app.add_option("--udp-port", g_opt.udp_port, "UDP port to listen on (127.0.0.1)")
        ->check(CLI::Range(1024, 65535))
        ->capture_default_str();
  };
  return kite::service::run_service(argc, argv, spec);
}
