#include "svc_common/ownership.hpp"

#include <spdlog/spdlog.h>

namespace kite::svc {

namespace fdds = eprosima::fastdds::dds;

std::string Ownership::configure(dds::Participant& p, const std::string& service,
                                 const dds::InstanceSettings& inst,
                                 std::shared_ptr<spdlog::logger> log) {
  service_ = service;
  instance_ = inst.instance;
  strength_ = static_cast<std::uint32_t>(inst.ownership_strength);
  log_ = std::move(log);
  auto r = dds::OwnershipReader::create(p, dds::kOwnership, dds::ReaderMode::kWait);
  if (!r) return r.error();
  req_r_ = std::move(*r);
  if (log_) {
    log_->info("instance '{}' of {}, ownership strength {}", instance_, service_, strength_);
  }
  return {};
}

void Ownership::set_echo_writer(fdds::DataWriter* w) {
  if (w != nullptr) echo_handle_ = w->get_instance_handle();
}

void Ownership::apply_requests() {
  if (!req_r_) return;
  req_r_->take_each(req_, [this](const kite_msgs::OwnershipRequest& q, const fdds::SampleInfo&) {
    if (q.service() != service_ || q.instance() != instance_) return;
    if (q.strength() > static_cast<std::uint32_t>(dds::InstanceSettings::kMaxOwnershipStrength)) {
      if (log_) {
        log_->warn("system/ownership: strength {} for {}/{} refused (allowed 0..{})", q.strength(),
                   service_, instance_, dds::InstanceSettings::kMaxOwnershipStrength);
      }
      return;
    }
    int failed = 0;
    for (fdds::DataWriter* w : writers_) {
      fdds::DataWriterQos qos = w->get_qos();
      qos.ownership_strength().value = q.strength();
      if (w->set_qos(qos) != ReturnCode_t::RETCODE_OK) ++failed;
    }
    if (log_) {
      if (failed == 0) {
        log_->info("system/ownership: strength {} -> {} on {} writers (request {})", strength_,
                   q.strength(), writers_.size(), q.header().seq());
      } else {
        log_->error("system/ownership: set_qos refused by {} of {} writers (strength {})", failed,
                    writers_.size(), q.strength());
      }
    }
    if (failed == 0) {
      strength_ = q.strength();
      ++requests_applied_;
    }
  });
}

OwnershipReport Ownership::report() {
  OwnershipReport r;
  r.instance = instance_;
  r.strength = strength_;
  r.sync = sync_.take_status();
  r.compared = sync_.rule().compared;
  return r;
}

}  // namespace kite::svc
