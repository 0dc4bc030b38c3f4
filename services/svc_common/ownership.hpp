// Several instances of one service on the same topics (issue 14, docs/services.md "Standby
// and swap"), the shell side: the instance's name and ownership strength, requests on
// system/ownership applied at run time to the EXCLUSIVE output writers (set_qos), and the
// read-back of one output topic that tells owner from standby and feeds the comparison
// (kite::standby::SyncMonitor, the rule per service). The logic is in common/standby; this
// only wires DDS.
//
//   kite::svc::Standby<kite::dds::HeadingCommandReader> standby_{kite::standby::kMpcSync};
//   configure: standby_.configure(*participant_, "mpc_guidance",
//                  kite::svc::instance_settings(config, g_rt), log_, d::kHeadingCommand,
//                  cmd_w_->raw(), {cmd_w_->raw()});
//   per cycle: standby_.own(seq, values, n);                  // what it wrote
//              standby_.poll([](const auto& c, double* v) { v[0] = c.gamma_cmd(); return 1; });
//   report:    if (health_.due(st)) health_.ownership(standby_.report());
#pragma once

#include "dds/messages.hpp"
#include "dds/settings.hpp"
#include "standby/sync_monitor.hpp"

#include <fastdds/dds/publisher/DataWriter.hpp>

#include <cstdint>
#include <initializer_list>
#include <memory>
#include <string>
#include <vector>

namespace spdlog {
class logger;
}  // namespace spdlog

namespace kite::svc {

// What system/health reports about ownership (the "// ownership (issue 14)" block).
struct OwnershipReport {
  std::string instance;
  std::uint32_t strength = 0;
  standby::SyncStatus sync;
  const char* compared = "";
};

class Ownership {
 public:
  explicit Ownership(const standby::SyncRule& rule) : sync_(rule) {}

  // Creates the system/ownership reader. Returns "" or the error.
  std::string configure(dds::Participant& p, const std::string& service,
                        const dds::InstanceSettings& inst, std::shared_ptr<spdlog::logger> log);
  // A writer whose strength follows the requests (an EXCLUSIVE output topic's).
  void add_writer(eprosima::fastdds::dds::DataWriter* w) { writers_.push_back(w); }
  // The writer whose samples count as this instance's when read back (see poll()).
  void set_echo_writer(eprosima::fastdds::dds::DataWriter* w);

  // What this instance wrote for input seq (the values compared, rule of the service).
  void own(std::uint64_t seq, const double* v, std::size_t n) noexcept { sync_.own(seq, v, n); }

  // Applies the pending system/ownership requests (Standby::poll() calls it).
  void apply_requests();

  // For the health report (max_diff: since the previous call).
  OwnershipReport report();
  std::uint32_t strength() const { return strength_; }
  const std::string& instance() const { return instance_; }
  const standby::SyncStatus& status() const { return sync_.status(); }

 protected:
  standby::SyncMonitor sync_;
  std::string service_;
  std::string instance_;
  std::uint32_t strength_ = 0;
  std::shared_ptr<spdlog::logger> log_;
  std::unique_ptr<dds::OwnershipReader> req_r_;
  kite_msgs::OwnershipRequest req_;
  std::vector<eprosima::fastdds::dds::DataWriter*> writers_;
  eprosima::fastdds::dds::InstanceHandle_t echo_handle_;
  std::uint64_t requests_applied_ = 0;
};

// Ownership plus the read-back of one output topic of the service (ReaderT: the topic's
// dds::Reader alias, e.g. dds::HeadingCommandReader).
template <class ReaderT>
class Standby : public Ownership {
 public:
  using Sample = typename ReaderT::Sample;
  explicit Standby(const standby::SyncRule& rule) : Ownership(rule) {}

  // configure() plus: the writers whose strength follows the requests, and the reader of
  // `echo` (an EXCLUSIVE topic of the registry: only the strongest writer's samples) whose
  // samples count as this instance's when they come from `echo_writer`.
  std::string configure(dds::Participant& p, const std::string& service,
                        const dds::InstanceSettings& inst, std::shared_ptr<spdlog::logger> log,
                        const dds::TopicSpec& echo, eprosima::fastdds::dds::DataWriter* echo_writer,
                        std::initializer_list<eprosima::fastdds::dds::DataWriter*> writers) {
    if (auto e = Ownership::configure(p, service, inst, std::move(log)); !e.empty()) return e;
    for (auto* w : writers) add_writer(w);
    set_echo_writer(echo_writer);
    auto r = ReaderT::create(p, echo, dds::ReaderMode::kWait);
    if (!r) return r.error();
    echo_ = std::move(*r);
    return {};
  }

  // Once per cycle: applies pending ownership requests, then compares every sample read
  // back: values(sample, double* out) -> count of values (<= SyncMonitor::kMaxValues);
  // on_owner(sample) is called for each sample of ANOTHER instance (the owner), e.g. the
  // MPC's delay history.
  template <class Values, class OnOwner>
  void poll(Values values, OnOwner on_owner) {
    apply_requests();
    if (!echo_) return;
    echo_->take_each(scratch_,
                     [&](const Sample& s, const eprosima::fastdds::dds::SampleInfo& info) {
                       double v[standby::SyncMonitor::kMaxValues];
                       const std::size_t n = values(s, v);
                       const bool self = info.publication_handle == echo_handle_;
                       sync_.observed(s.header().seq(), v, n, self);
                       if (!self) on_owner(s);
                     });
  }
  template <class Values>
  void poll(Values values) {
    poll(values, [](const Sample&) {});
  }

 private:
  std::unique_ptr<ReaderT> echo_;
  Sample scratch_;
};

}  // namespace kite::svc
