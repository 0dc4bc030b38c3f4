// kite-viewer: the live view of a flight (or of a kite-replay) for an operator's browser
// and for Foxglove, over one HTTP + WebSocket port (docs in README.md beside this file).
//
// Reads: every topic of the registry (common/dds/topics.hpp) with the recorder's reader
//   QoS (replay/topic_io.hpp: no deadline requested, config topics reliable +
//   transient-local). Read-only: no writer, so it cannot disturb the flight.
// Serves: viewer.address:viewer.port (default 127.0.0.1:8765)
//   GET /...        the operator page, files of services/viewer/www
//   WebSocket /     Foxglove WebSocket protocol v1: every topic as a `cdr` channel with its
//                   bundled omgidl schema, plus a `json` twin (json/<topic>) for the page.
// Threads: DDS callbacks push each serialized sample into a bounded hub (never waiting);
//   the service thread runs the server (viewer/server.hpp) and fans out.
// Fallback: none needed; a client that cannot keep up is decimated, then dropped.
#include "dds/participant.hpp"
#include "dds/topics.hpp"
#include "recorder/embedded_idl.hpp"
#include "replay/topic_io.hpp"
#include "service/cli_checks.hpp"
#include "service/service.hpp"
#include "svc_common/runtime.hpp"
#include "viewer/server.hpp"

#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <sys/stat.h>
#include <unistd.h>

#include <climits>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

namespace {

struct ViewerOptions {
  std::string www;          // asset directory; default: beside the install or the source tree
  double duration_s = 0.0;  // 0: until stopped
  std::string summary;      // JSON with the server's counters, written at exit
  kite::svc::RuntimeOptions rt;
};

bool is_file(const std::string& p) {
  struct stat st {};
  return ::stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

std::string exe_dir() {
  char buf[PATH_MAX];
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof(buf) - 1);
  if (n <= 0) return ".";
  std::string p(buf, static_cast<size_t>(n));
  return p.substr(0, p.rfind('/'));
}

// The operator page's files: --www, else <prefix>/share/kite_guidance/viewer/www of an
// install (the binary in <prefix>/bin), else the source tree's services/viewer/www.
std::string find_www(const std::string& given, std::string* tried) {
  std::vector<std::string> candidates;
  if (!given.empty()) {
    candidates.push_back(given);
  } else {
    candidates.push_back(exe_dir() + "/../share/kite_guidance/viewer/www");
    candidates.push_back(KITE_VIEWER_WWW_DIR);
  }
  for (const auto& c : candidates) {
    if (is_file(c + "/index.html")) return c;
    *tried += (tried->empty() ? "" : ", ") + c;
  }
  return {};
}

class ViewerNode : public kite::service::Node {
 public:
  ViewerNode(const kite::service::ServiceContext& ctx, const ViewerOptions& o)
      : ctx_(ctx), opt_(o) {}

  std::string configure(const kite::config::SystemConfig& config) override {
    namespace kv = kite::viewer;
    const kv::ViewerSettings& vs = config.viewer;
    if (auto e = vs.validate(); !e.empty()) return e;
    if (!kv::is_local_address(vs.address)) {
      return "viewer.address = " + vs.address +
             ": not an address of this host (refused: the viewer serves only where it runs)";
    }
    std::string tried;
    const std::string www = find_www(opt_.www, &tried);
    if (www.empty()) return "no operator page (index.html) in " + tried + " (--www DIR)";

    std::vector<kv::TopicChannels> topics;
    uint32_t i = 0;
    for (const auto& t : kite::dds::kAllTopics) {
      const char* file = kite::recorder::idl_file_of(t.type_name);
      const char* idl = file != nullptr ? kite::recorder::embedded_idl(file) : nullptr;
      if (idl == nullptr) return std::string("no embedded IDL for ") + t.type_name;
      kv::TopicChannels tc;
      tc.cdr = {1 + i, t.name, "cdr", t.type_name, idl, "omgidl"};
      nlohmann::json js{{"type", "object"},
                        {"title", t.type_name},
                        {"description", std::string("kite-viewer: the CDR sample of ") + t.name +
                                            " decoded by its omgidl schema"}};
      tc.json = {101 + i,     std::string("json/") + t.name, "json", t.type_name, js.dump(),
                 "jsonschema"};
      tc.periodic = t.kind == kite::dds::TopicKind::kPeriodic;
      kite::mcap::Schema schema;
      schema.name = t.type_name;
      schema.encoding = "omgidl";
      schema.data.assign(idl, idl + std::char_traits<char>::length(idl));
      if (auto s = tc.decoder.init(schema, "cdr"); !s.ok()) {
        return std::string("schema of ") + t.name + ": " + s.message;
      }
      topics.push_back(std::move(tc));
      ++i;
    }
    server_ = std::make_unique<kv::Server>(vs, www, std::move(topics), ctx_.logger);
    // Listen before any DDS entity: a port in use fails here, cleanly.
    if (auto e = server_->start(); !e.empty()) return e;

    settings_ = kite::svc::dds_settings(config, opt_.rt);
    if (auto e = settings_.validate(); !e.empty()) return e;
    kite::svc::apply_realtime(opt_.rt, *ctx_.logger);
    auto p = kite::dds::Participant::create(settings_, ctx_.name);
    if (!p) return p.error();
    participant_ = std::move(*p);
    uint16_t index = 0;
    for (const auto& t : kite::dds::kAllTopics) {
      const auto* ops = kite::replay::find_type_ops(t.type_name);
      if (ops == nullptr) return std::string("no type support for ") + t.type_name;
      kv::Hub* hub = &server_->hub();
      auto r = ops->make_reader(*participant_, t, [hub, index](const kite::replay::SampleView& v) {
        hub->push(index, v);
      });
      if (!r) return r.error();
      readers_.push_back(std::move(*r));
      ++index;
    }
    ctx_.logger->info("operator page: http://{}:{}/  Foxglove: ws://{}:{} (pages from {})",
                      vs.address, vs.port, vs.address, vs.port, www);
    return {};
  }

  std::string activate() override {
    start_ = std::chrono::steady_clock::now();
    return {};
  }

  kite::service::StepResult step() override {
    server_->run_for(std::chrono::milliseconds(50));
    if (opt_.duration_s > 0.0 && std::chrono::steady_clock::now() - start_ >
                                     std::chrono::duration<double>(opt_.duration_s)) {
      return kite::service::StepResult::kFinished;
    }
    return kite::service::StepResult::kContinue;
  }

  void deactivate() override {
    readers_.clear();
    participant_.reset();
    if (!server_) return;
    const auto s = server_->stats();
    server_->stop();
    ctx_.logger->info(
        "clients {} (closed stalled {}, overflow {}), messages sent {}, decimated {}, hub dropped "
        "{} of {}",
        s.clients_total, s.clients_closed_stalled, s.clients_closed_overflow, s.messages_sent,
        s.messages_dropped, s.hub_dropped, server_->hub().pushed());
    if (!opt_.summary.empty()) {
      nlohmann::json j{{"clients_total", s.clients_total},
                       {"clients_closed_stalled", s.clients_closed_stalled},
                       {"clients_closed_overflow", s.clients_closed_overflow},
                       {"messages_sent", s.messages_sent},
                       {"messages_decimated", s.messages_dropped},
                       {"hub_dropped", s.hub_dropped},
                       {"hub_pushed", server_->hub().pushed()}};
      std::ofstream(opt_.summary) << j.dump(2) << "\n";
    }
  }

 private:
  kite::service::ServiceContext ctx_;
  ViewerOptions opt_;
  kite::dds::DdsSettings settings_;
  std::unique_ptr<kite::viewer::Server> server_;
  std::unique_ptr<kite::dds::Participant> participant_;
  std::vector<std::unique_ptr<kite::replay::SampleReader>> readers_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace

int main(int argc, char** argv) {
  auto opt = std::make_shared<ViewerOptions>();
  kite::service::ServiceSpec spec;
  spec.name = "viewer";
  spec.description = "live view: operator page and Foxglove WebSocket (read-only)";
  spec.add_options = [opt](CLI::App& app) {
    app.add_option("--www", opt->www, "directory of the operator page (default: installed/source)");
    app.add_option("--duration-s", opt->duration_s, "[s] stop after this long (0: on signal)")
        ->check(kite::cli::finite_range(0.0, 1e6, "s"));
    app.add_option("--summary", opt->summary, "JSON with the server's counters, written at exit");
    kite::svc::add_runtime_options(app, &opt->rt);
  };
  spec.factory = [opt](const kite::service::ServiceContext& ctx) {
    return std::make_unique<ViewerNode>(ctx, *opt);
  };
  return kite::service::run_service(argc, argv, spec);
}
