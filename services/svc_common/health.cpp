#include "svc_common/health.hpp"

#include <algorithm>

namespace kite::svc {

void CycleStats::add(std::uint32_t us) noexcept {
  buf_[static_cast<std::size_t>(head_)] = us;
  head_ = (head_ + 1) % kCapacity;
  n_ = std::min(n_ + 1, kCapacity);
  ++total_;
}

void CycleStats::take(std::uint32_t* p50, std::uint32_t* p99, std::uint32_t* max) noexcept {
  if (n_ == 0) {
    *p50 = *p99 = *max = 0;
    return;
  }
  std::copy(buf_.begin(), buf_.begin() + n_, sorted_.begin());
  auto* b = sorted_.data();
  std::sort(b, b + n_);
  *p50 = b[(n_ - 1) / 2];
  *p99 = b[std::min(n_ - 1, (n_ * 99) / 100)];
  *max = b[n_ - 1];
  n_ = 0;
  head_ = 0;
}

std::string HealthReporter::configure(dds::Participant& p, const std::string& service,
                                      double period_s) {
  service_ = service;
  period_ = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(period_s));
  auto w = dds::Writer<kite_msgs::Health, kite_msgs::HealthPubSubType>::create(p, dds::kHealth);
  if (!w) return w.error();
  writer_ = std::move(*w);
  msg_.service(service);
  msg_.deadlines().reserve(16);
  msg_.role(kite_msgs::ROLE_UNKNOWN);
  next_ = std::chrono::steady_clock::now();
  return {};
}

void HealthReporter::watch(const dds::ReaderBase& reader) {
  const dds::ReaderBase* r = &reader;
  watched_.push_back({reader.spec().name, [r] { return r->missed_deadlines(); }});
}

void HealthReporter::watch_writer(const std::string& topic, std::function<std::uint64_t()> missed) {
  watched_.push_back({topic, std::move(missed)});
}

void HealthReporter::cycle_end() noexcept {
  const auto dt = std::chrono::steady_clock::now() - t0_;
  stats_.add(static_cast<std::uint32_t>(
      std::chrono::duration_cast<std::chrono::microseconds>(dt).count()));
  ++cycles_;
}

void HealthReporter::poll(std::uint8_t state, const kite_msgs::Header& latest,
                          std::uint64_t rejected_inputs, std::uint64_t rejected_frames,
                          const std::string& text, bool force) {
  if (!writer_) return;
  const auto now = std::chrono::steady_clock::now();
  // Reports at the period and at once on a state change (tests watch transitions).
  if (!force && now < next_ && state == last_state_) return;
  next_ = now + period_;
  last_state_ = state;
  msg_.header().stamp_ns(latest.stamp_ns());
  msg_.header().seq(latest.seq());
  msg_.state(static_cast<kite_msgs::ServiceState>(state));
  msg_.deadlines().resize(std::min<std::size_t>(watched_.size(), 16));
  for (std::size_t i = 0; i < msg_.deadlines().size(); ++i) {
    msg_.deadlines()[i].topic(watched_[i].topic);
    msg_.deadlines()[i].missed_deadlines(watched_[i].missed());
  }
  msg_.cycles(cycles_);
  std::uint32_t p50 = 0, p99 = 0, mx = 0;
  stats_.take(&p50, &p99, &mx);
  msg_.cycle_time_p50_us(p50);
  msg_.cycle_time_p99_us(p99);
  msg_.cycle_time_max_us(mx);
  msg_.rejected_inputs(rejected_inputs);
  msg_.rejected_frames(rejected_frames);
  msg_.text(text.size() > 255 ? text.substr(0, 255) : text);
  writer_->write(msg_);
}

void HealthReporter::ownership(const OwnershipReport& r) {
  msg_.instance(r.instance.size() > 63 ? r.instance.substr(0, 63) : r.instance);
  msg_.ownership_strength(r.strength);
  msg_.role(static_cast<kite_msgs::OwnershipRole>(r.sync.role));
  msg_.in_sync(r.sync.in_sync);
  msg_.sync_cycles(r.sync.sync_cycles);
  msg_.sync_max_diff(r.sync.max_diff);
  msg_.sync_field(r.compared);
}

void HealthReporter::stopping(const kite_msgs::Header& latest) {
  poll(kite_msgs::SERVICE_STOPPING, latest, msg_.rejected_inputs(), msg_.rejected_frames(),
       "stopping", true);
}

}  // namespace kite::svc
