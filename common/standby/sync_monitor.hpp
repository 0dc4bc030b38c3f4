// Hot standby (issue 14, docs/services.md "Standby and swap"): a standby instance runs the
// same core on the same stamped inputs as the owner and compares what it would publish with
// what the owner published, sample by sample, matched by the header's seq (the measurement
// the sample derives from, DESIGN rule 2).
//
//   SyncMonitor sync(kMpcSync);
//   ... per own output:       sync.own(out.header.seq, values, n);
//   ... per sample read back: sync.observed(s.header().seq, values, n, from_self);
//   ... in the health report: const SyncStatus st = sync.take_status();
//
// The service reads its own output topic with an EXCLUSIVE reader (dds/topics.hpp): it sees
// only the strongest writer's samples. When those come from its own writer it is the owner
// (nothing to compare); otherwise it is a standby and each observed sample whose seq it has
// computed too is compared field by field: the difference is the largest absolute
// difference of the compared values; with tolerance 0 the values must be equal bit for bit.
// In sync: at least rule.min_cycles consecutive compared samples within the tolerance.
// Fixed capacity, no allocation after construction, no clock.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace kite::standby {

// Same order as kite_msgs::OwnershipRole (idl/health.idl).
enum class Role : std::uint8_t { kOwner = 0, kStandby = 1, kUnknown = 2 };

// The "in sync" rule of one service.
struct SyncRule {
  const char* compared;      // what is compared (reported on system/health as sync_field)
  double tolerance;          // largest allowed difference; 0: bit for bit
  std::uint32_t min_cycles;  // [samples] consecutive samples within it before "in sync"
};

// The rules of the services (docs/services.md "Standby and swap" explains each).
// estimator: its filter started at another time and its steering input is the latest
// steering/command when a measurement arrives (a race between processes), so the states
// converge but are not bit-identical: angles within 2e-3 rad, r within 2e-3 m (max abs).
inline constexpr SyncRule kEstimatorSync{"kite/state theta,phi,r,gamma [rad,m] max abs", 2e-3, 100};
// path_planner: a deterministic function of model/parameters: bit for bit, on every
// published limits sample (C0, l_r, l_m, both robustness margins).
inline constexpr SyncRule kPlannerSync{"guidance/limits c0,l_r,l_m,margins bit for bit", 0.0, 1};
// mpc_guidance: deterministic given kite/state, the path, the limits and the delay history;
// a standby's delay history is the owner's published commands (MpcCore::set_history), so a
// solve from the same state gives the same gamma_cmd bit for bit once the inputs agree.
inline constexpr SyncRule kMpcSync{"guidance/heading_command gamma_cmd [rad]", 1e-9, 100};
// tracking_loop: the Smith predictor's internal model integrates the latest heading command
// at each state sample (a race between processes); delta within 1e-3 m, the same mode.
inline constexpr SyncRule kTrackingSync{"steering/command delta [m], mode", 1e-3, 100};

struct SyncStatus {
  Role role = Role::kUnknown;
  bool in_sync = false;
  std::uint64_t sync_cycles = 0;  // [samples] consecutive compared samples within tolerance
  double max_diff = 0.0;          // largest difference since the previous take_status()
  std::uint64_t compared = 0;     // [samples] compared since start
  std::uint64_t unmatched = 0;    // [samples] observed owner samples this instance had not computed
};

class SyncMonitor {
 public:
  static constexpr std::size_t kMaxValues = 8;  // compared values per sample
  static constexpr std::size_t kDepth = 64;     // own outputs remembered (640 ms at 100 Hz)
  // An observed sample without a matching own output counts as a mismatch after this many
  // in a row (the standby computes outputs for other inputs than the owner).
  static constexpr std::uint32_t kMaxUnmatched = 20;

  explicit SyncMonitor(const SyncRule& rule) : rule_(rule) {}

  // What this instance computed (and wrote) for input `seq`. n <= kMaxValues (extra ignored).
  void own(std::uint64_t seq, const double* v, std::size_t n) noexcept;
  // A sample read back from the output topic. from_self: its writer is this instance's.
  void observed(std::uint64_t seq, const double* v, std::size_t n, bool from_self) noexcept;

  // The status now; max_diff covers the window since the previous call, which it resets.
  SyncStatus take_status() noexcept;
  const SyncStatus& status() const noexcept { return st_; }
  const SyncRule& rule() const noexcept { return rule_; }

  // The largest absolute difference of two value vectors (+inf if either holds a NaN
  // where the other does not).
  static double difference(const double* a, const double* b, std::size_t n) noexcept;
  // True when a and b agree under `rule`.
  static bool within(const SyncRule& rule, const double* a, const double* b,
                     std::size_t n) noexcept;

 private:
  struct Entry {
    std::uint64_t seq = 0;
    bool used = false;
    std::size_t n = 0;
    std::array<double, kMaxValues> v{};
  };
  void mismatch() noexcept;

  SyncRule rule_;
  std::array<Entry, kDepth> ring_{};
  std::size_t head_ = 0;
  std::uint32_t unmatched_run_ = 0;
  double window_max_ = 0.0;
  SyncStatus st_;
};

}  // namespace kite::standby
