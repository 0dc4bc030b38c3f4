// kite-replay: publishes the messages of an MCAP recording on their topics, timed or in
// lockstep, and compares the outputs of a service under test with the recording
// (docs/replay.md). Wiring only: the plan, the run and the comparison are
// common/replay (engine.hpp, compare.hpp), the DDS side is dds_port.hpp, the command
// line options.cpp. Before any DDS entity the recording is verified (McapReader::verify):
// strict, a damaged file is refused (exit 3); --lenient skips and counts the damage.
// Exit codes: 0 done, 1 runtime failure or --compare difference, 2 bad option or config,
//   3 recording damaged (strict).
#include "dds/participant.hpp"
#include "replay/dds_port.hpp"
#include "replay/engine.hpp"
#include "replay/options.hpp"
#include "service/service.hpp"
#include "stats/percentile.hpp"
#include "svc_common/runtime.hpp"

#include <spdlog/spdlog.h>

#include <cstdio>
#include <fstream>
#include <memory>
#include <string>

namespace {

namespace mc = kite::mcap;
namespace rp = kite::replay;
using kite::service::StepResult;

constexpr int kExitDamaged = 3;
// The exit code a configure()/step() failure maps to (run_service returns 1 for both):
// kExitConfigError for an option error, kExitDamaged for a damaged recording.
int g_failure_exit = kite::service::kExitFailure;

class ReplayNode : public kite::service::Node {
 public:
  ReplayNode(const kite::service::ServiceContext& ctx, const rp::Options& o)
      : ctx_(ctx), o_(o), opt_(o_.replay), port_(opt_, plan_) {}

  std::string configure(const kite::config::SystemConfig& config) override {
    opt_.timing_rows = !o_.timing_csv.empty();
    g_failure_exit = kite::service::kExitConfigError;  // relations CLI ranges cannot express
    if (auto e = rp::check_options(&opt_); !e.empty()) return e;
    g_failure_exit = kite::service::kExitFailure;
    const auto r = rp::open_recording(&reader_, opt_, rp::registry_lookup, &plan_);
    for (const auto& w : plan_.warnings) ctx_.logger->warn("{}", w);
    if (r.damaged) g_failure_exit = kExitDamaged;
    if (!r.error.empty()) return r.error;
    if (!r.warning.empty()) ctx_.logger->warn("{}", r.warning);
    // Before the participant: its threads inherit priority and affinity.
    kite::svc::apply_realtime(o_.rt, *ctx_.logger);
    settings_ = kite::svc::dds_settings(config, o_.rt);  // the config's `dds` section
    if (auto e = settings_.validate(); !e.empty()) return e;
    auto p = kite::dds::Participant::create(settings_, ctx_.name);
    if (!p) return p.error();
    participant_ = std::move(*p);
    return port_.open(*participant_);
  }

  std::string activate() override {
    if (auto missing = port_.wait_matched(); !missing.empty()) {
      const std::string m = "after " + std::to_string(opt_.wait_match_s) + " s: " + missing;
      if (opt_.lockstep) return "lockstep " + m;
      ctx_.logger->warn("{} (replaying anyway)", m);
    }
    port_.pause_us(100'000);  // the readers' first heartbeats settle: the first sample is kept
    return {};
  }

  StepResult step() override {
    run_ = rp::run_replay(reader_, plan_, opt_, port_);
    for (const auto& [topic, seq] : run_.timeout_events) {
      ctx_.logger->warn("lockstep: no output within {} s for '{}' seq {}", opt_.lockstep_timeout_s,
                        topic, seq);
    }
    if (!run_.failure.empty()) {
      if (run_.damaged) g_failure_exit = kExitDamaged;
      ctx_.logger->error("{}", run_.failure);
      return StepResult::kFailed;
    }
    port_.drain();
    if (const auto t = rp::summarize_timing(run_.errors_ns); t.n > 0) {
      ctx_.logger->info(
          "timing error [ms] (write - schedule, n={}): p50 {:.3f} p99 {:.3f} max {:.3f}", t.n,
          t.p50_ms, t.p99_ms, t.max_ms);
      std::fputs(rp::timing_lines(t).c_str(), stdout);
    }
    if (!o_.timing_csv.empty()) std::ofstream(o_.timing_csv) << rp::timing_csv(run_, plan_);
    for (const auto& [id, n] : run_.counts) {
      ctx_.logger->info("'{}': {} written", plan_.inputs[id].topic, n.written);
      if (n.skipped > 0) {
        ctx_.logger->warn("'{}': {} messages skipped (payload does not deserialize)",
                          plan_.inputs[id].topic, n.skipped);
      }
    }
    if (reader_.damage_report().damaged()) {
      ctx_.logger->warn("{}: replayed leniently over damage: {}", opt_.file,
                        reader_.damage_report().describe(reader_.channels()));
    }
    return finish() ? StepResult::kFinished : StepResult::kFailed;
  }

  void deactivate() override {
    port_.close();
    participant_.reset();
  }

 private:
  // --out and --compare. Returns false if the comparison failed.
  bool finish() {
    const rp::DdsPort::Received samples = port_.received();
    std::map<std::string, std::vector<const std::vector<uint8_t>*>> replayed;
    for (const auto& [name, smp] : samples) replayed[name].push_back(&smp.data);
    std::vector<std::pair<std::string, size_t>> counts;
    for (const auto& t : opt_.outputs) {
      counts.emplace_back(t, replayed[t].size());
      ctx_.logger->info("output '{}': {} received", t, counts.back().second);
    }
    std::fputs(rp::output_lines(counts, opt_.lockstep, run_.timeouts).c_str(), stdout);
    std::fflush(stdout);
    if (!opt_.out.empty()) {
      if (auto e = port_.write_out(opt_.out, ctx_.version, settings_); !e.empty()) {
        ctx_.logger->error("{}", e);
        return false;
      }
    }
    if (!opt_.compare) return true;
    const rp::CompareReport c = rp::compare_topics(reader_, opt_.outputs, run_.recorded, replayed,
                                                   run_.triggered, opt_.compare_ignore);
    for (const auto& w : c.warnings) ctx_.logger->warn("{}", w);
    for (const auto& [t, d] : c.differences) {
      ctx_.logger->error(
          "compare '{}' seq {}: differs from the recording (sizes {} / {}, first byte {})", t,
          d.seq, d.recorded_size, d.replayed_size, d.first_byte);
    }
    const auto& r = c.total;
    std::fputs(rp::compare_lines(r).c_str(), stdout);
    std::fflush(stdout);
    ctx_.logger->info("compare: {} equal, {} differ, {} missing, {} not in the recording", r.equal,
                      r.differ, r.missing, r.unmatched);
    return r.passed();
  }

  kite::service::ServiceContext ctx_;
  rp::Options o_;
  rp::ReplayOptions& opt_;
  kite::dds::DdsSettings settings_;
  mc::McapReader reader_;
  rp::Plan plan_;
  rp::DdsPort port_;
  std::unique_ptr<kite::dds::Participant> participant_;
  rp::RunResult run_;
};

}  // namespace

int main(int argc, char** argv) {
  auto o = std::make_shared<rp::Options>();
  kite::service::ServiceSpec spec;
  spec.name = "replay";
  spec.description = "publish a recording's topics with the original timing, or in lockstep";
  spec.add_options = [o](CLI::App& app) { rp::add_replay_options(app, o.get()); };
  spec.factory = [o](const kite::service::ServiceContext& ctx) {
    return std::make_unique<ReplayNode>(ctx, *o);
  };
  const int rc = kite::service::run_service(argc, argv, spec);
  return rc == kite::service::kExitFailure ? g_failure_exit : rc;
}
