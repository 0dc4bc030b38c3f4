// kite-monitor: watches a running system over DDS and reports what an operator (and the
// system tests) need: end-to-end latency (steering/command publication - measurement
// stamp), deadline misses per topic and rejected frames (from system/health), the path
// error of the true kite (sim/truth) against the reference in force, kite safety, mode
// transitions of the tracking loop. Not in the control loop; allocates freely.
//
// Outputs: --csv FILE  time series, one row per sim/truth sample (header: see kCsvHeader)
//          --events FILE  one line per event: "<wall_ns> <kind> <details>", kinds
//                   mode (steering mode change), health (service state change), start,
//                   security (DiscoveryWatch: unexpected writer, authentication or
//                   access-control failure; also in the summary's "security"),
//                   owner (a change of the writer of an EXCLUSIVE output topic, issue 14:
//                   topic, gap since the previous owner's last sample; also in the
//                   summary's "owner_changes" with the steering modes around it)
//          --summary FILE  JSON written at exit (see write_summary), and a snapshot of it
//                   (final: false) once a second, so that a monitor that is killed leaves
//                   its figures up to the last second behind (deploy/kite-run restarts the
//                   monitor and merges the summaries of its lives, the gap stated)
// Runs for --duration seconds (0: until SIGTERM).
#include "dds/data_waiter.hpp"
#include "dds/discovery_watch.hpp"
#include "dds/messages.hpp"
#include "dds/stamp.hpp"
#include "model/kinematics.hpp"
#include "service/cli_checks.hpp"
#include "service/service.hpp"
#include "standby/owner_change.hpp"
#include "stats/percentile.hpp"
#include "svc_common/runtime.hpp"

#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <string>
#include <vector>

namespace {

struct MonitorOptions {
  kite::svc::RuntimeOptions rt;
  double duration_s = 0.0;
  double settle_s = 10.0;  // [s] path error counted from this sim time on (kite-fly: eval_start_s)
  std::string csv;
  std::string events;
  std::string summary;
};
MonitorOptions g_opt;

// The columns of kite-fly's timeseries.csv (tools/kite_fly/output.cpp), so that the same
// plot scripts draw a DDS run, plus latency_us (steering/command publication - stamp).
constexpr const char* kCsvHeader =
    "t,meas_theta,meas_phi,meas_r,est_theta,est_phi,est_gamma,true_theta,true_phi,"
    "true_r,true_gamma,gamma_cmd,gamma_hat,delta,mode,ref_theta,ref_phi,"
    "path_error_rad,l_r,C0,K,t_d,v,r,K_eff_true,t_d_eff_true,qp_iterations,"
    "qp_time_us,path_id,latency_us";

// Great-circle distance between two (theta, phi) points of the unit sphere [rad].
double sphere_distance(double th1, double ph1, double th2, double ph2) {
  const double c =
      std::sin(th1) * std::sin(th2) + std::cos(th1) * std::cos(th2) * std::cos(ph1 - ph2);
  return std::acos(std::clamp(c, -1.0, 1.0));
}

const char* mode_name(uint8_t m) {
  return m == kite_msgs::STEERING_NORMAL     ? "NORMAL"
         : m == kite_msgs::STEERING_FALLBACK ? "FALLBACK"
         : m == kite_msgs::STEERING_STARTING ? "STARTING"
                                             : "FAULT";
}
const char* state_name(int s) {
  static const char* const kNames[] = {"STARTING", "RUNNING", "DEGRADED", "FAULT", "STOPPING"};
  return s >= 0 && s < 5 ? kNames[s] : "?";
}

class MonitorNode : public kite::service::Node {
 public:
  explicit MonitorNode(const kite::service::ServiceContext& ctx) : log_(ctx.logger) {}

  std::string configure(const kite::config::SystemConfig& config) override {
    // The security alarm: unexpected writers, authentication and access-control failures.
    auto p = kite::dds::Participant::create(kite::svc::dds_settings(config, g_opt.rt), "monitor",
                                            &watch_);
    if (!p) return p.error();
    participant_ = std::move(*p);
    namespace d = kite::dds;
    using W = d::ReaderMode;
    auto h = d::Reader<kite_msgs::Health, kite_msgs::HealthPubSubType>::create(
        *participant_, d::kHealth, W::kWait);
    if (!h) return h.error();
    health_r_ = std::move(*h);
    auto s = d::SteeringCommandReader::create(*participant_, d::kSteeringCommand, W::kWait);
    if (!s) return s.error();
    steer_r_ = std::move(*s);
    auto t = d::Reader<kite_msgs::SimTruth, kite_msgs::SimTruthPubSubType>::create(
        *participant_, d::kSimTruth, W::kWait);
    if (!t) return t.error();
    truth_r_ = std::move(*t);
    auto m = d::MeasurementReader::create(*participant_, d::kMeasurement);
    if (!m) return m.error();
    meas_r_ = std::move(*m);
    auto ks = d::KiteStateReader::create(*participant_, d::kKiteState);
    if (!ks) return ks.error();
    state_r_ = std::move(*ks);
    auto hc = d::HeadingCommandReader::create(*participant_, d::kHeadingCommand);
    if (!hc) return hc.error();
    cmd_r_ = std::move(*hc);
    auto rp = d::ReferencePathReader::create(*participant_, d::kReferencePath);
    if (!rp) return rp.error();
    path_r_ = std::move(*rp);
    auto lim = d::TrackingLimitsReader::create(*participant_, d::kTrackingLimits);
    if (!lim) return lim.error();
    limits_r_ = std::move(*lim);
    auto par = d::ModelParametersReader::create(*participant_, d::kModelParameters);
    if (!par) return par.error();
    params_r_ = std::move(*par);
    // Changes of owner (issue 14): kWait readers of their own, taken every step.
    auto os = d::KiteStateReader::create(*participant_, d::kKiteState, W::kWait);
    if (!os) return os.error();
    own_state_r_ = std::move(*os);
    auto oc = d::HeadingCommandReader::create(*participant_, d::kHeadingCommand, W::kWait);
    if (!oc) return oc.error();
    own_cmd_r_ = std::move(*oc);
    auto ol = d::TrackingLimitsReader::create(*participant_, d::kTrackingLimits, W::kWait);
    if (!ol) return ol.error();
    own_limits_r_ = std::move(*ol);
    for (d::ReaderBase* r :
         {static_cast<d::ReaderBase*>(health_r_.get()), static_cast<d::ReaderBase*>(steer_r_.get()),
          static_cast<d::ReaderBase*>(truth_r_.get())}) {
      if (auto e = waiter_.add(*r); !e.empty()) return e;
    }
    if (!g_opt.csv.empty()) {
      csv_ = std::fopen(g_opt.csv.c_str(), "w");
      if (csv_ == nullptr) return "cannot write " + g_opt.csv;
      std::fprintf(csv_, "%s\n", kCsvHeader);
    }
    if (!g_opt.events.empty()) {
      events_ = std::fopen(g_opt.events.c_str(), "w");
      if (events_ == nullptr) return "cannot write " + g_opt.events;
      setvbuf(events_, nullptr, _IOLBF, 0);
    }
    return {};
  }

  std::string activate() override {
    start_ = std::chrono::steady_clock::now();
    last_snapshot_ = start_;
    event("start", "monitor");
    return {};
  }

  kite::service::StepResult step() override {
    waiter_.wait(std::chrono::milliseconds(50));
    take_health();
    take_steering();
    take_truth();
    take_security();
    take_owners();
    const auto now = std::chrono::steady_clock::now();
    if (now - last_snapshot_ >= std::chrono::seconds(1)) {
      // The csv and events up to here, and the summary that covers them.
      if (csv_ != nullptr) std::fflush(csv_);
      if (events_ != nullptr) std::fflush(events_);
      write_summary(false);
      last_snapshot_ = now;
    }
    if (g_opt.duration_s > 0.0 && std::chrono::steady_clock::now() - start_ >
                                      std::chrono::duration<double>(g_opt.duration_s)) {
      return kite::service::StepResult::kFinished;
    }
    return kite::service::StepResult::kContinue;
  }

  void deactivate() override {
    if (csv_ != nullptr) std::fclose(csv_);
    if (events_ != nullptr) std::fclose(events_);
    csv_ = events_ = nullptr;
    write_summary(true);
  }

 private:
  void event(const char* kind, const std::string& text) {
    if (events_ == nullptr) return;
    std::fprintf(events_, "%llu %s %s\n", static_cast<unsigned long long>(kite::dds::now_ns()),
                 kind, text.c_str());
  }

  void take_security() {
    for (const auto& e : watch_.take_events()) {
      log_->warn("security alarm: {} {}", e.kind, e.text);
      event("security", e.kind + " " + e.text);
      if (security_alarms_.size() < 100) security_alarms_.push_back(e.kind + " " + e.text);
    }
  }

  // Receive time of a sample [ns] (the DDS reception timestamp; now_ns() if unset): one clock
  // for the gaps and the mode window.
  static std::uint64_t rx_ns(const eprosima::fastdds::dds::SampleInfo& info) {
    const std::int64_t t = info.reception_timestamp.to_ns();
    return t > 0 ? static_cast<std::uint64_t>(t) : kite::dds::now_ns();
  }
  static kite::standby::WriterId writer_id(const eprosima::fastdds::dds::SampleInfo& info) {
    kite::standby::WriterId w{};
    for (std::size_t i = 0; i < w.size(); ++i) w[i] = info.publication_handle.value[i];
    return w;
  }
  static std::string short_id(const kite::standby::WriterId& w) {
    char b[40];
    // GUID prefix bytes 4..7 (the process in Fast DDS 2.9) and the entity id.
    std::snprintf(b, sizeof b, "%02x%02x%02x%02x.%02x%02x%02x%02x", w[4], w[5], w[6], w[7], w[12],
                  w[13], w[14], w[15]);
    return b;
  }

  struct OwnerWatch {
    const char* topic;
    kite::standby::OwnerChangeTracker tracker;
  };
  struct ChangeSeen {
    std::string topic;
    kite::standby::OwnerChange c;
    double sim_time_s = 0.0;
    bool final = false;
    kite::standby::ModeWindow::Counts modes;
  };
  // The window of steering modes of a change: from kModesBefore before the previous owner's
  // last sample to kModesAfter after the new owner's first.
  static constexpr std::uint64_t kModesBeforeNs = 500'000'000, kModesAfterNs = 1'000'000'000;

  void owner_sample(OwnerWatch& w, const eprosima::fastdds::dds::SampleInfo& info) {
    if (auto c = w.tracker.sample(writer_id(info), rx_ns(info))) {
      event("owner", std::string(w.topic) + " change " + std::to_string(c->index) + " gap_ms " +
                         std::to_string(static_cast<double>(c->gap_ns) * 1e-6) + " from " +
                         short_id(c->from) + " to " + short_id(c->to) + " sim_time " +
                         std::to_string(last_sim_time_));
      if (changes_.size() < 1000) changes_.push_back({w.topic, *c, last_sim_time_, false, {}});
    }
  }

  void take_owners() {
    own_state_r_->take_each(
        own_state_, [this](const auto&, const auto& info) { owner_sample(owners_[0], info); });
    own_cmd_r_->take_each(
        own_cmd_, [this](const auto&, const auto& info) { owner_sample(owners_[1], info); });
    own_limits_r_->take_each(
        own_limits_, [this](const auto&, const auto& info) { owner_sample(owners_[3], info); });
    // Close the mode window of the changes whose window has passed.
    const std::uint64_t now = kite::dds::now_ns();
    for (auto& ch : changes_) {
      if (ch.final) continue;
      const std::uint64_t from =
          ch.c.last_old_ns > kModesBeforeNs ? ch.c.last_old_ns - kModesBeforeNs : 0;
      ch.modes = modes_.count(from, ch.c.first_new_ns + kModesAfterNs);
      ch.final = now > ch.c.first_new_ns + kModesAfterNs + 100'000'000;
    }
  }

  void take_health() {
    kite_msgs::Health h;
    eprosima::fastdds::dds::SampleInfo info;
    while (health_r_->raw()->take_next_sample(&h, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      // Several instances of a service (issue 14): one entry per instance.
      const std::string svc = h.instance().size() == 0
                                  ? h.service().to_string()
                                  : h.service().to_string() + "." + h.instance().to_string();
      auto& s = services_[svc];
      s.role = h.role() == kite_msgs::ROLE_OWNER     ? "owner"
               : h.role() == kite_msgs::ROLE_STANDBY ? "standby"
                                                     : "unknown";
      s.strength = h.ownership_strength();
      s.in_sync = h.in_sync();
      s.sync_cycles = h.sync_cycles();
      s.sync_max_diff = std::max(s.sync_max_diff, h.sync_max_diff());
      s.sync_field = h.sync_field().to_string();
      if (h.role() == kite_msgs::ROLE_STANDBY) {  // what it said while it was a standby
        s.standby_reports++;
        s.standby_in_sync_reports += h.in_sync() ? 1 : 0;
        s.standby_sync_cycles_max = std::max<uint64_t>(s.standby_sync_cycles_max, h.sync_cycles());
        s.standby_max_diff = std::max(s.standby_max_diff, h.sync_max_diff());
      }
      const int st = static_cast<int>(h.state());
      if (st != s.state) event("health", svc + " " + state_name(st) + " " + h.text().to_string());
      s.state = st;
      s.reports++;
      s.text = h.text().to_string();
      s.rejected_frames = std::max<uint64_t>(s.rejected_frames, h.rejected_frames());
      s.rejected_inputs = std::max<uint64_t>(s.rejected_inputs, h.rejected_inputs());
      s.cycle_p99_us = std::max<uint32_t>(s.cycle_p99_us, h.cycle_time_p99_us());
      s.cycle_max_us = std::max<uint32_t>(s.cycle_max_us, h.cycle_time_max_us());
      if (h.cycle_time_p50_us() > 0) s.cycle_p50_us = h.cycle_time_p50_us();
      for (const auto& d : h.deadlines()) {
        auto& v = s.deadlines[d.topic().to_string()];
        if (d.missed_deadlines() > v) {
          // When in the run the misses happened (to 0.5 s, the health period).
          event("deadline", svc + " " + d.topic().to_string() + " " +
                                std::to_string(d.missed_deadlines()) + " sim_time " +
                                std::to_string(last_sim_time_));
        }
        v = std::max<uint64_t>(v, d.missed_deadlines());
      }
      if (svc == "sensor_acquisition") frames_text_ = s.text;
      s.security_enabled = h.security_enabled();
      if (h.unexpected_writers() > s.unexpected_writers ||
          h.unknown_topic_writers() > s.unknown_topic_writers ||
          h.authentication_failures() > s.authentication_failures ||
          h.security_errors() > s.security_errors) {
        // Another participant's own alarm (its DiscoveryWatch), beside the monitor's.
        const std::string t =
            svc + " unexpected_writers " + std::to_string(h.unexpected_writers()) +
            " unknown_topic_writers " + std::to_string(h.unknown_topic_writers()) +
            " authentication_failures " + std::to_string(h.authentication_failures()) +
            " security_errors " + std::to_string(h.security_errors());
        log_->warn("security alarm (system/health): {}", t);
        event("security", "health " + t);
      }
      s.unexpected_writers = std::max<uint64_t>(s.unexpected_writers, h.unexpected_writers());
      s.unknown_topic_writers =
          std::max<uint64_t>(s.unknown_topic_writers, h.unknown_topic_writers());
      s.authentication_failures =
          std::max<uint64_t>(s.authentication_failures, h.authentication_failures());
      s.security_errors = std::max<uint64_t>(s.security_errors, h.security_errors());
    }
  }

  void take_steering() {
    kite_msgs::SteeringCommand c;
    eprosima::fastdds::dds::SampleInfo info;
    while (steer_r_->raw()->take_next_sample(&c, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      owner_sample(owners_[2], info);
      modes_.add(rx_ns(info), c.mode());
      if (c.mode() != last_mode_) {
        // Stamps of what the tracking loop had (as seen here): the tests check the
        // fallback latency from stamps, not from the wall clock.
        const auto* hc = cmd_r_->latest();
        const auto* ks = state_r_->latest();
        const auto* ms = meas_r_->latest();
        event("mode", std::string(mode_name(c.mode())) + " stamp " +
                          std::to_string(c.header().stamp_ns()) + " delta " +
                          std::to_string(c.delta()) + " cmd_stamp " +
                          std::to_string(hc ? hc->header().stamp_ns() : 0) + " state_stamp " +
                          std::to_string(ks ? ks->header().stamp_ns() : 0) + " meas_stamp " +
                          std::to_string(ms ? ms->header().stamp_ns() : 0));
        last_mode_ = c.mode();
      }
      mode_counts_[c.mode() < kModes ? c.mode() : kite_msgs::STEERING_FAULT]++;
      last_steer_ = c;
      have_steer_ = true;
      if (c.mode() != kite_msgs::STEERING_FAULT && c.header().stamp_ns() > 0 &&
          c.header().publish_stamp_ns() >= c.header().stamp_ns()) {
        const double us =
            static_cast<double>(c.header().publish_stamp_ns() - c.header().stamp_ns()) * 1e-3;
        latency_us_.push_back(us);
        last_latency_us_ = us;
      }
    }
  }

  void take_truth() {
    kite_msgs::SimTruth t;
    eprosima::fastdds::dds::SampleInfo info;
    while (truth_r_->raw()->take_next_sample(&t, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      on_truth(t);
    }
  }

  void on_truth(const kite_msgs::SimTruth& t) {
    bool fresh = false;
    const auto* path = path_r_->latest(&fresh);
    if (path != nullptr && fresh && first_path_s_ < 0.0) first_path_s_ = t.sim_time();
    const auto* meas = meas_r_->latest();
    const auto* state = state_r_->latest();
    const auto* cmd = cmd_r_->latest();
    const auto* lim = limits_r_->latest();
    const auto* par = params_r_->latest();
    // Path error: distance to the nearest reference point on the sphere [rad].
    double err = std::nan("");
    double ref_th = std::nan(""), ref_ph = std::nan("");
    if (path != nullptr && !path->points().empty()) {
      double best = 1e9;
      for (const auto& p : path->points()) {
        const double dd = sphere_distance(t.theta(), t.phi(), p.theta(), p.phi());
        if (dd < best) {
          best = dd;
          ref_th = p.theta();
          ref_ph = p.phi();
        }
      }
      err = best;
      if (t.sim_time() >= g_opt.settle_s) {  // as kite-fly's eval_start_s
        err_sq_ += err * err;
        err_max_ = std::max(err_max_, err);
        ++err_n_;
      }
    }
    min_theta_ = std::min(min_theta_, t.theta());
    if (t.theta() <= 0.0 || t.p_GK_G_z() <= 0.0) crashed_ = true;
    // Figure-eight: azimuth sign changes in both directions.
    if (t.sim_time() > 5.0) {
      if (last_phi_ > 0.0 && t.phi() <= 0.0) ++crossings_neg_;
      if (last_phi_ < 0.0 && t.phi() >= 0.0) ++crossings_pos_;
    }
    last_phi_ = t.phi();
    last_sim_time_ = t.sim_time();
    if (truth_samples_ == 0) first_sim_time_ = t.sim_time();
    ++truth_samples_;
    if (csv_ == nullptr) return;
    const double nan = std::nan("");
    std::fprintf(
        csv_,
        "%.2f,%.6f,%.6f,%.4f,%.6f,%.6f,%.6f,%.6f,%.6f,%.4f,%.6f,%.6f,%.6f,%.5f,%d,"
        "%.6f,%.6f,%.6f,%.5f,%.5f,%.5f,%.4f,%.3f,%.3f,%.5f,%.4f,%u,%u,%u,%.1f\n",
        t.sim_time(), meas ? meas->theta() : nan, meas ? meas->phi() : nan, meas ? meas->r() : nan,
        state ? state->theta() : nan, state ? state->phi() : nan, state ? state->gamma() : nan,
        t.theta(), t.phi(), t.r(), t.gamma(), have_steer_ ? last_steer_.gamma_cmd() : nan,
        have_steer_ ? last_steer_.gamma_predicted() : nan, have_steer_ ? last_steer_.delta() : nan,
        have_steer_ ? last_steer_.mode() : -1, ref_th, ref_ph, err, lim ? lim->l_r() : nan,
        lim ? lim->c0() : nan, par ? par->params().K() : nan, par ? par->params().t_d() : nan,
        par ? par->params().v() : nan, par ? par->params().r() : nan, t.k_effective(),
        t.t_d_effective(), cmd ? cmd->solver().iterations() : 0U,
        cmd ? cmd->solver().solve_time_us() : 0U, path ? path->path_id() : 0U, last_latency_us_);
  }

  // final: written at exit; false: a snapshot during the run. Written to a temporary file
  // and renamed, so that a reader (or a kill) never sees half a file.
  void write_summary(bool final) {
    if (g_opt.summary.empty()) return;
    nlohmann::json j;
    j["latency_us"] = {
        {"p50", kite::stats::percentile(latency_us_, 0.5)},
        {"p99", kite::stats::percentile(latency_us_, 0.99)},
        {"max",
         latency_us_.empty() ? 0.0 : *std::max_element(latency_us_.begin(), latency_us_.end())},
        {"samples", latency_us_.size()}};
    nlohmann::json dl = nlohmann::json::object();
    nlohmann::json svcs = nlohmann::json::object();
    uint64_t frames = 0;
    for (const auto& [name, s] : services_) {
      for (const auto& [topic, n] : s.deadlines) {
        dl[topic] = dl.value(topic, uint64_t{0}) + n;
      }
      if (name == "sensor_acquisition") frames = s.rejected_frames;
      svcs[name] = {{"state", state_name(s.state)},
                    {"reports", s.reports},
                    {"text", s.text},
                    {"cycle_p50_us", s.cycle_p50_us},
                    {"cycle_p99_us", s.cycle_p99_us},
                    {"cycle_max_us", s.cycle_max_us},
                    {"rejected_inputs", s.rejected_inputs},
                    {"deadlines", s.deadlines},
                    {"security",
                     {{"enabled", s.security_enabled},
                      {"unexpected_writers", s.unexpected_writers},
                      {"unknown_topic_writers", s.unknown_topic_writers},
                      {"authentication_failures", s.authentication_failures},
                      {"security_errors", s.security_errors}}},
                    {"role", s.role},
                    {"ownership_strength", s.strength},
                    {"in_sync", s.in_sync},
                    {"sync_cycles", s.sync_cycles},
                    {"sync_max_diff", s.sync_max_diff},
                    {"sync_field", s.sync_field},
                    {"standby_reports", s.standby_reports},
                    {"standby_in_sync_reports", s.standby_in_sync_reports},
                    {"standby_sync_cycles_max", s.standby_sync_cycles_max},
                    {"standby_max_diff", s.standby_max_diff}};
    }
    // Changes of owner (issue 14): gap since the previous owner's last sample as received
    // here; the steering modes from 0.5 s before that sample to 1 s after the new owner's
    // first ("final": the window has passed).
    nlohmann::json oc = nlohmann::json::array();
    for (const auto& ch : changes_) {
      oc.push_back({{"topic", ch.topic},
                    {"index", ch.c.index},
                    {"gap_ms", static_cast<double>(ch.c.gap_ns) * 1e-6},
                    {"from", short_id(ch.c.from)},
                    {"to", short_id(ch.c.to)},
                    {"sim_time_s", ch.sim_time_s},
                    {"window_final", ch.final},
                    {"modes",
                     {{"normal", ch.modes.by_mode[kite_msgs::STEERING_NORMAL]},
                      {"fallback", ch.modes.by_mode[kite_msgs::STEERING_FALLBACK]},
                      {"fault", ch.modes.by_mode[kite_msgs::STEERING_FAULT]},
                      {"starting", ch.modes.by_mode[kite_msgs::STEERING_STARTING]}}}});
    }
    j["owner_changes"] = oc;
    j["deadline_missed"] = dl;
    j["frames_rejected"] = frames;
    j["frames_rejected_by_reason"] = frames_text_;
    j["path_error_rms_rad"] = err_n_ > 0 ? std::sqrt(err_sq_ / static_cast<double>(err_n_)) : -1.0;
    j["path_error_max_rad"] = err_n_ > 0 ? err_max_ : -1.0;
    j["path_error_samples"] = err_n_;
    j["min_elevation_rad"] = truth_samples_ > 0 ? min_theta_ : 0.0;
    j["crashed"] = crashed_;
    j["sim_time_s"] = last_sim_time_;
    j["first_sim_time_s"] = first_sim_time_;
    j["final"] = final;
    j["truth_samples"] = truth_samples_;
    j["azimuth_crossings"] = {{"to_negative", crossings_neg_}, {"to_positive", crossings_pos_}};
    j["steering_modes"] = {{"normal", mode_counts_[kite_msgs::STEERING_NORMAL]},
                           {"fallback", mode_counts_[kite_msgs::STEERING_FALLBACK]},
                           {"fault", mode_counts_[kite_msgs::STEERING_FAULT]},
                           {"starting", mode_counts_[kite_msgs::STEERING_STARTING]}};
    j["services"] = svcs;
    const auto sc = watch_.counts();
    j["security"] = {{"writers_seen", sc.writers_seen},
                     {"unexpected_writers", sc.unexpected_writers},
                     {"unknown_topics", sc.unknown_topics},
                     {"authentication_failures", sc.authentication_failures},
                     {"security_errors", sc.security_errors},
                     {"alarms", security_alarms_}};
    const std::string tmp = g_opt.summary + ".tmp";
    {
      std::ofstream f(tmp);
      f << j.dump(2) << "\n";
      if (!f) return;
    }
    std::rename(tmp.c_str(), g_opt.summary.c_str());
  }

  struct ServiceSeen {
    int state = -1;
    uint64_t reports = 0;
    std::string text;
    uint64_t rejected_frames = 0;
    uint64_t rejected_inputs = 0;
    uint32_t cycle_p50_us = 0, cycle_p99_us = 0, cycle_max_us = 0;
    std::map<std::string, uint64_t> deadlines;
    // system/health "security (issue 13)" block: maxima seen.
    bool security_enabled = false;
    uint64_t unexpected_writers = 0, unknown_topic_writers = 0, authentication_failures = 0,
             security_errors = 0;
    std::string role = "unknown";
    uint32_t strength = 0;
    bool in_sync = false;
    uint64_t sync_cycles = 0;
    double sync_max_diff = 0.0;  // largest over the run
    std::string sync_field;
    uint64_t standby_reports = 0;          // reports with role standby
    uint64_t standby_in_sync_reports = 0;  // of those, in sync
    uint64_t standby_sync_cycles_max = 0;
    double standby_max_diff = 0.0;  // largest difference reported as a standby
  };

  std::shared_ptr<spdlog::logger> log_;
  kite::dds::DiscoveryWatch watch_;  // declared before participant_: outlives it
  std::unique_ptr<kite::dds::Participant> participant_;
  std::unique_ptr<kite::dds::Reader<kite_msgs::Health, kite_msgs::HealthPubSubType>> health_r_;
  std::unique_ptr<kite::dds::SteeringCommandReader> steer_r_;
  std::unique_ptr<kite::dds::Reader<kite_msgs::SimTruth, kite_msgs::SimTruthPubSubType>> truth_r_;
  std::unique_ptr<kite::dds::MeasurementReader> meas_r_;
  std::unique_ptr<kite::dds::KiteStateReader> state_r_;
  std::unique_ptr<kite::dds::HeadingCommandReader> cmd_r_;
  std::unique_ptr<kite::dds::ReferencePathReader> path_r_;
  std::unique_ptr<kite::dds::TrackingLimitsReader> limits_r_;
  std::unique_ptr<kite::dds::ModelParametersReader> params_r_;
  std::unique_ptr<kite::dds::KiteStateReader> own_state_r_;
  std::unique_ptr<kite::dds::HeadingCommandReader> own_cmd_r_;
  std::unique_ptr<kite::dds::TrackingLimitsReader> own_limits_r_;
  kite_msgs::KiteState own_state_;
  kite_msgs::HeadingCommand own_cmd_;
  kite_msgs::TrackingLimits own_limits_;
  OwnerWatch owners_[4] = {{kite::dds::kKiteState.name, {}},
                           {kite::dds::kHeadingCommand.name, {}},
                           {kite::dds::kSteeringCommand.name, {}},
                           {kite::dds::kTrackingLimits.name, {}}};
  std::vector<ChangeSeen> changes_;
  kite::standby::ModeWindow modes_;
  kite::dds::DataWaiter waiter_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_snapshot_;
  std::FILE* csv_ = nullptr;
  std::FILE* events_ = nullptr;
  std::vector<std::string> security_alarms_;
  std::map<std::string, ServiceSeen> services_;
  std::string frames_text_;
  std::vector<double> latency_us_;
  double last_latency_us_ = 0.0;
  kite_msgs::SteeringCommand last_steer_;
  bool have_steer_ = false;
  uint8_t last_mode_ = 255;
  static constexpr std::size_t kModes = 4;  // STEERING_* values; an unknown one counts as fault
  uint64_t mode_counts_[kModes] = {0, 0, 0, 0};
  double first_path_s_ = -1.0;
  double err_sq_ = 0.0, err_max_ = 0.0;
  uint64_t err_n_ = 0;
  double min_theta_ = 10.0;
  bool crashed_ = false;
  double last_phi_ = 0.0;
  double last_sim_time_ = 0.0;
  double first_sim_time_ = -1.0;  // [s] sim time of this monitor's first sim/truth sample
  uint64_t truth_samples_ = 0;
  uint64_t crossings_neg_ = 0, crossings_pos_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  kite::service::ServiceSpec spec;
  spec.name = "monitor";
  spec.description = "observer: latency, deadlines, rejected frames, path error, modes";
  spec.factory = [](const kite::service::ServiceContext& ctx) {
    return std::make_unique<MonitorNode>(ctx);
  };
  spec.add_options = [](CLI::App& app) {
    kite::svc::add_runtime_options(app, &g_opt.rt);
    app.add_option("--duration", g_opt.duration_s, "seconds to run, 0 = until SIGTERM")
        ->check(kite::cli::finite_range(0.0, 1e6, "s"));
    app.add_option("--settle", g_opt.settle_s,
                   "path error counted from this sim time on [s] (as kite-fly)")
        ->check(kite::cli::finite_range(0.0, 1e6, "s"));
    app.add_option("--csv", g_opt.csv, "time series CSV");
    app.add_option("--events", g_opt.events, "event log");
    app.add_option("--summary", g_opt.summary, "summary JSON written at exit");
  };
  return kite::service::run_service(argc, argv, spec);
}
