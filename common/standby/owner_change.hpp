// Changes of owner on a topic (issue 14): the monitor feeds every sample of an EXCLUSIVE
// topic with its writer (SampleInfo::publication_handle) and its receive time; a sample from
// another writer than the previous one is a change of owner, whose gap is the time since the
// previous owner's last sample. Pure: times are passed in (monotonic ns).
//
//   OwnerChangeTracker t;
//   if (auto c = t.sample(writer_id, rx_ns)) log(c->gap_ns);
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>

namespace kite::standby {

// A writer's identity: the 16 bytes of its GUID (the instance handle of its publication).
using WriterId = std::array<std::uint8_t, 16>;

struct OwnerChange {
  WriterId from{};                 // the previous owner
  WriterId to{};                   // the new owner
  std::uint64_t last_old_ns = 0;   // [ns] receive time of the previous owner's last sample
  std::uint64_t first_new_ns = 0;  // [ns] receive time of the new owner's first sample
  std::uint64_t gap_ns = 0;        // [ns] first_new_ns - last_old_ns
  std::uint32_t index = 0;         // [-] 1 for the first change on this topic, ...
};

class OwnerChangeTracker {
 public:
  // One sample from `writer`, received at rx_ns. Returns the change when the writer differs
  // from the previous sample's (never for the first sample). rx_ns older than the previous
  // sample's counts as the previous time (no negative gap).
  std::optional<OwnerChange> sample(const WriterId& writer, std::uint64_t rx_ns) noexcept;

  std::uint32_t changes() const noexcept { return changes_; }
  std::uint64_t max_gap_ns() const noexcept { return max_gap_ns_; }
  bool has_owner() const noexcept { return have_; }
  const WriterId& owner() const noexcept { return owner_; }

 private:
  bool have_ = false;
  WriterId owner_{};
  std::uint64_t last_ns_ = 0;
  std::uint32_t changes_ = 0;
  std::uint64_t max_gap_ns_ = 0;
};

// The steering modes around a change of owner: steering/command samples by receive time in
// a fixed ring (kCapacity samples, 20 s at 100 Hz), counted over a time window.
class ModeWindow {
 public:
  static constexpr std::size_t kCapacity = 2048;
  static constexpr std::size_t kModes = 4;  // STEERING_NORMAL, FALLBACK, FAULT, STARTING
  struct Counts {
    std::array<std::uint64_t, kModes> by_mode{};  // an unknown mode counts as FAULT (2)
    std::uint64_t total = 0;
  };
  void add(std::uint64_t rx_ns, std::uint8_t mode) noexcept;
  // Samples received in [from_ns, to_ns]; only those still in the ring.
  Counts count(std::uint64_t from_ns, std::uint64_t to_ns) const noexcept;
  // The oldest receive time still in the ring (0 when empty).
  std::uint64_t oldest_ns() const noexcept;

 private:
  struct Entry {
    std::uint64_t rx_ns = 0;
    std::uint8_t mode = 0;
  };
  std::array<Entry, kCapacity> ring_{};
  std::size_t head_ = 0;
  std::size_t n_ = 0;
};

}  // namespace kite::standby
