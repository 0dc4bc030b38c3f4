// kite-recorder: records project topics into an MCAP file (docs/replay.md, docs/mcap.md).
//
// Reads: every topic of the registry (common/dds/topics.hpp), or --topics. QoS: the
//   registry QoS without a deadline (compatible with every offered deadline), deep
//   KEEP_LAST history; config topics reliable + transient-local, so the last value
//   published before the recorder started is recorded too.
// Writes: FILE (--out), one Channel per topic, Messages with log time = reception
//   [ns, CLOCK_REALTIME], publish time = header.publish_stamp_ns.
// Threads: DDS callbacks serialize each sample and push it to a queue; step() (the
//   service thread) drains the queue into the McapWriter. Each chunk is flushed when it
//   closes, and at least every --flush-s, so a killed recorder leaves a file readable to
//   its last chunk (kite-mcap recover adds the summary).
// Fallback: none needed; a failed write stops the recorder with exit 1.
#include "dds/participant.hpp"
#include "dds/stamp.hpp"
#include "dds/topics.hpp"
#include "recorder/recording_file.hpp"
#include "replay/topic_io.hpp"
#include "service/cli_checks.hpp"
#include "service/service.hpp"
#include "svc_common/runtime.hpp"

#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include <memory>
#include <string>
#include <vector>

namespace {

struct RecorderOptions {
  std::string out;
  std::vector<std::string> topics;  // empty: all
  std::string compression = "zstd";
  uint64_t chunk_size = 1024 * 1024;
  double chunk_duration_s = 1.0;
  double flush_s = 1.0;
  double duration_s = 0.0;  // 0: until stopped
  // --domain-id, --deadline-ms over the config's `dds` section; --rt-priority, --cpu,
  // --mlock as every service (services/svc_common/runtime.hpp).
  kite::svc::RuntimeOptions rt;
};

class RecorderNode : public kite::service::Node {
 public:
  RecorderNode(const kite::service::ServiceContext& ctx, const RecorderOptions& o)
      : ctx_(ctx), opt_(o) {}

  std::string configure(const kite::config::SystemConfig& config) override {
    namespace mc = kite::mcap;
    mc::WriterOptions wo;
    if (!mc::parse_compression(opt_.compression, wo.compression)) {
      return "--compression '" + opt_.compression + "': allowed none, lz4, zstd";
    }
    wo.chunk_size = opt_.chunk_size;
    wo.chunk_duration_ns = static_cast<uint64_t>(opt_.chunk_duration_s * 1e9);
    wo.library = "kite_mcap 0.1; " + ctx_.name + " " + ctx_.version;
    if (auto e = wo.validate(); !e.empty()) return e;
    if (!(opt_.flush_s > 0.0)) return "--flush-s must be > 0";

    std::vector<const kite::dds::TopicSpec*> specs;
    if (opt_.topics.empty()) {
      for (const auto& t : kite::dds::kAllTopics) specs.push_back(&t);
    } else {
      for (const auto& name : opt_.topics) {
        const auto* t = kite::dds::find_topic(name.c_str());
        if (t == nullptr) {
          return "--topics: '" + name + "' is not a project topic (common/dds/topics.hpp)";
        }
        specs.push_back(t);
      }
    }
    // Before the participant: its threads inherit priority and affinity.
    kite::svc::apply_realtime(opt_.rt, *ctx_.logger);
    // The participant as every service builds it: the config's `dds` section (allowed
    // addresses, peers, discovery server, shared memory, data-sharing, lease), with
    // --domain-id / --deadline-ms over it.
    settings_ = kite::svc::dds_settings(config, opt_.rt);
    if (auto e = settings_.validate(); !e.empty()) return e;

    std::string topic_list;
    for (const auto* t : specs) {
      topic_list += (topic_list.empty() ? "" : ",") + std::string(t->name);
    }
    mc::KeyValueMap run{{"recorder", ctx_.name + " " + ctx_.version},
                        {"config", ctx_.config_path},
                        {"topics", topic_list},
                        {"start_ns", std::to_string(kite::dds::now_ns())}};
    if (auto s = file_.open(opt_.out, wo, run); !s.ok()) return "--out: " + s.message;

    auto p = kite::dds::Participant::create(settings_, ctx_.name);
    if (!p) return p.error();
    participant_ = std::move(*p);
    for (const auto* t : specs) {
      const uint16_t ch = file_.add_topic(*t, t->name, settings_);
      if (ch == 0) return file_.error();
      const auto* ops = kite::replay::find_type_ops(t->type_name);
      if (ops == nullptr) return std::string("no type support for ") + t->type_name;
      auto r = ops->make_reader(
          *participant_, *t, [this, ch](const kite::replay::SampleView& v) { queue_.push(ch, v); });
      if (!r) return r.error();
      readers_.push_back(std::move(*r));
    }
    ctx_.logger->info("recording {} topic(s) into {} ({}, chunks {} B / {} s)", specs.size(),
                      opt_.out, opt_.compression, opt_.chunk_size, opt_.chunk_duration_s);
    return {};
  }

  std::string activate() override {
    start_ns_ = kite::dds::now_ns();
    last_flush_ns_ = start_ns_;
    return {};
  }

  kite::service::StepResult step() override {
    using kite::service::StepResult;
    bool failed = false;
    queue_.drain(std::chrono::milliseconds(50), [&](const kite::recorder::QueuedSample& s) {
      if (failed) return;
      if (auto st = file_.write(s); !st.ok()) {
        ctx_.logger->error("write failed: {}", st.message);
        failed = true;
      }
    });
    if (failed) return StepResult::kFailed;
    const uint64_t now = kite::dds::now_ns();
    if (now - last_flush_ns_ >= static_cast<uint64_t>(opt_.flush_s * 1e9)) {
      last_flush_ns_ = now;
      if (auto st = file_.flush(); !st.ok()) {
        ctx_.logger->error("flush failed: {}", st.message);
        return StepResult::kFailed;
      }
    }
    if (opt_.duration_s > 0.0 && now - start_ns_ >= static_cast<uint64_t>(opt_.duration_s * 1e9)) {
      return StepResult::kFinished;
    }
    return StepResult::kContinue;
  }

  void deactivate() override {
    // Readers first, so no callback pushes while the last samples are written.
    std::vector<uint64_t> lost;
    for (const auto& r : readers_) lost.push_back(r->lost());
    readers_.clear();
    queue_.drain(std::chrono::nanoseconds(0),
                 [&](const kite::recorder::QueuedSample& s) { (void)file_.write(s); });
    participant_.reset();
    const auto& stats = file_.writer().statistics();
    const uint64_t messages = stats.message_count;
    uint64_t lost_total = 0;
    for (uint64_t l : lost) lost_total += l;
    if (auto st = file_.close(); !st.ok()) {
      ctx_.logger->error("close failed: {}", st.message);
      return;
    }
    ctx_.logger->info("recorded {} messages into {} (queue high water {}, DDS-reported lost {})",
                      messages, opt_.out, queue_.high_water(), lost_total);
  }

 private:
  kite::service::ServiceContext ctx_;
  RecorderOptions opt_;
  kite::dds::DdsSettings settings_;
  kite::recorder::RecordingFile file_;
  kite::recorder::SampleQueue queue_;
  std::unique_ptr<kite::dds::Participant> participant_;
  std::vector<std::unique_ptr<kite::replay::SampleReader>> readers_;
  uint64_t start_ns_ = 0;
  uint64_t last_flush_ns_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  auto opt = std::make_shared<RecorderOptions>();
  kite::service::ServiceSpec spec;
  spec.name = "recorder";
  spec.description = "record project topics into an MCAP file";
  spec.add_options = [opt](CLI::App& app) {
    app.add_option("-o,--out", opt->out, "MCAP file to write")->required();
    app.add_option("--topics", opt->topics, "Topics to record (default: all of the registry)")
        ->delimiter(',');
    app.add_option("--compression", opt->compression, "Chunk compression: none, lz4, zstd")
        ->capture_default_str();
    // Bounds of kite::mcap::WriterOptions (common/mcap/writer.hpp).
    app.add_option("--chunk-size", opt->chunk_size, "[bytes] uncompressed chunk size")
        ->check(CLI::Range(std::uint64_t{1024}, std::uint64_t{1} << 30))
        ->capture_default_str();
    app.add_option("--chunk-duration-s", opt->chunk_duration_s, "[s] log-time span of a chunk")
        ->check(kite::cli::finite_range(0.0, 3600.0, "s"))
        ->capture_default_str();
    app.add_option("--flush-s", opt->flush_s, "[s] close the open chunk at least this often")
        ->check(kite::cli::finite_range(0.001, 3600.0, "s"))
        ->capture_default_str();
    app.add_option("--duration-s", opt->duration_s, "[s] stop after this long (0: on signal)")
        ->check(kite::cli::finite_range(0.0, 1e6, "s"))
        ->capture_default_str();
    kite::svc::add_runtime_options(app, &opt->rt);
  };
  spec.factory = [opt](const kite::service::ServiceContext& ctx) {
    return std::make_unique<RecorderNode>(ctx, *opt);
  };
  return kite::service::run_service(argc, argv, spec);
}
