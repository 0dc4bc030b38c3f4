// kite-sensor_acquisition: the clock of the system (README.md). Receives hardware-link
// datagrams on 127.0.0.1:--udp-port, validates each with hwlink::Validator (length, magic,
// version, CRC, NaN, ranges, duplicates, reordering), converts to SI and publishes
// kite/measurement with header.stamp_ns = the sensor stamp, header.seq = +1 per accepted
// frame. Every rejected frame is counted by reason (system/health).
#include "dds/messages.hpp"
#include "hwlink/frame.hpp"
#include "service/service.hpp"
#include "svc_common/health.hpp"
#include "svc_common/runtime.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <spdlog/spdlog.h>
#include <sys/socket.h>
#include <unistd.h>
#include <CLI/CLI.hpp>

#include <array>
#include <cerrno>
#include <cstring>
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
    kite::svc::apply_realtime(g_opt.rt, *log_);
    fd_ = socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK, 0);
    if (fd_ < 0) return std::string("socket(): ") + std::strerror(errno);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<uint16_t>(g_opt.udp_port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (bind(fd_, reinterpret_cast<const sockaddr*>(&a), sizeof(a)) != 0) {
      return "cannot bind 127.0.0.1:" + std::to_string(g_opt.udp_port) + ": " +
             std::strerror(errno);
    }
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
    log_->info("listening on 127.0.0.1:{}", g_opt.udp_port);
    return {};
  }

  kite::service::StepResult step() override {
    pollfd pfd{fd_, POLLIN, 0};
    const int rc = poll(&pfd, 1, 100);  // bounded: a stop request is seen within 100 ms
    if (rc > 0) {
      for (;;) {
        const ssize_t n = recv(fd_, buf_.data(), buf_.size(), 0);
        if (n < 0) break;  // EAGAIN: drained
        health_.cycle_begin();
        handle(static_cast<size_t>(n));
        health_.cycle_end();
      }
    }
    report();
    return kite::service::StepResult::kContinue;
  }

  void deactivate() override {
    health_.stopping(msg_.header());
    if (fd_ >= 0) close(fd_);
    fd_ = -1;
  }

 private:
  void handle(size_t n) {
    kite::hwlink::Sample s;
    const kite::hwlink::Reject r = validator_.accept(buf_.data(), n, &s);
    if (r != kite::hwlink::Reject::kNone) {
      last_problem_ = std::string("rejected frame: ") + kite::hwlink::to_string(r);
      log_->warn("{} (size {})", last_problem_, n);
      return;
    }
    ++seq_;
    msg_.header().stamp_ns(s.stamp_ns);
    msg_.header().seq(seq_);
    msg_.frame_seq(s.seq);
    msg_.theta(s.elevation_rad);
    msg_.phi(s.azimuth_rad);
    msg_.r(s.line_length_m);
    msg_.line_force(s.line_force_n);
    msg_.reel_speed(s.reel_speed_mps);
    msg_.theta_valid(true);
    msg_.phi_valid(true);
    msg_.r_valid(true);
    msg_.line_force_valid(true);
    msg_.reel_speed_valid(true);
    meas_w_->write(msg_);
    last_rx_ = std::chrono::steady_clock::now();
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
      text_ += std::to_string(validator_.rejected(r));
      text_ += ' ';
    }
    text_ += "lost=" + std::to_string(validator_.lost());
    health_.poll(state, msg_.header(), 0, validator_.rejected_total(), text_);
  }

  std::shared_ptr<spdlog::logger> log_;
  int fd_ = -1;
  std::array<uint8_t, 2048> buf_{};
  kite::hwlink::Validator validator_;
  std::unique_ptr<kite::dds::Participant> participant_;
  std::unique_ptr<kite::dds::MeasurementWriter> meas_w_;
  kite::svc::HealthReporter health_;
  kite_msgs::Measurement msg_;
  uint64_t seq_ = 0;
  std::chrono::steady_clock::time_point last_rx_{};
  std::string last_problem_;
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
