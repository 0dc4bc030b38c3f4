// Health reporting of a service shell on system/health (idl/health.idl): state, missed
// deadlines per topic, cycle time p50/p99/max over the report window, rejected counts.
//
//   HealthReporter health;
//   health.configure(participant, "estimator", 0.5);          // setup: 2 Hz
//   health.watch(*meas_reader);                               // reader-side deadlines
//   health.watch_writer("kite/state", [w] { return w->missed_deadlines(); });
//   ... per cycle: health.cycle_begin(); core.step(); health.cycle_end();
//   health.poll(state, header, "");                           // publishes when due
//
// Cycle times are kept in a fixed ring (no allocation in the loop); the percentiles are
// computed when a report is due (every 0.5 s by default, outside the hot path).
#pragma once

#include "dds/messages.hpp"
#include "svc_common/ownership.hpp"

#include <array>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace kite::svc {

// Step-duration statistics over a window. Fixed capacity; older samples are overwritten.
class CycleStats {
 public:
  static constexpr int kCapacity = 2048;
  void add(std::uint32_t us) noexcept;
  // p50, p99, max of the window [us]; clears the window.
  void take(std::uint32_t* p50, std::uint32_t* p99, std::uint32_t* max) noexcept;
  std::uint64_t total() const noexcept { return total_; }

 private:
  std::array<std::uint32_t, kCapacity> buf_{};
  std::array<std::uint32_t, kCapacity> sorted_{};
  int n_ = 0;
  int head_ = 0;
  std::uint64_t total_ = 0;
};

class HealthReporter {
 public:
  // Creates the system/health writer. Returns "" or the error.
  std::string configure(dds::Participant& p, const std::string& service, double period_s = 0.5);
  // Counts this reader's requested-deadline misses under its topic name.
  void watch(const dds::ReaderBase& reader);
  // Offered-deadline misses of a writer (or any counter) under `topic`.
  void watch_writer(const std::string& topic, std::function<std::uint64_t()> missed);

  void cycle_begin() noexcept { t0_ = std::chrono::steady_clock::now(); }
  void cycle_end() noexcept;

  // True when poll(state, ...) would publish now (period elapsed or state changed): lets a
  // shell build an expensive report text only then, not every cycle.
  bool due(std::uint8_t state) const {
    return writer_ && (std::chrono::steady_clock::now() >= next_ || state != last_state_);
  }
  // Publishes a report if one is due (or `force`). `latest`: the latest measurement
  // header processed. `text`: the latest problem ("" when fine).
  void poll(std::uint8_t state, const kite_msgs::Header& latest, std::uint64_t rejected_inputs,
            std::uint64_t rejected_frames, const std::string& text, bool force = false);
  // The ownership block of the next reports (issue 14). Without a call: instance "",
  // role ROLE_UNKNOWN, strength 0.
  void ownership(const OwnershipReport& r);
  // Publishes a final SERVICE_STOPPING report.
  void stopping(const kite_msgs::Header& latest);

  std::uint64_t cycles() const { return cycles_; }

 private:
  struct Watched {
    std::string topic;
    std::function<std::uint64_t()> missed;
  };
  std::unique_ptr<dds::Writer<kite_msgs::Health, kite_msgs::HealthPubSubType>> writer_;
  std::string service_;
  std::chrono::steady_clock::duration period_{};
  std::chrono::steady_clock::time_point next_{};
  std::chrono::steady_clock::time_point t0_{};
  std::vector<Watched> watched_;
  CycleStats stats_;
  std::uint64_t cycles_ = 0;
  kite_msgs::Health msg_;
  std::uint8_t last_state_ = 255;
};

}  // namespace kite::svc
