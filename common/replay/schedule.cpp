#include "replay/schedule.hpp"

namespace kite::replay {

Window replay_window(uint64_t file_start_ns, double start_s, double end_s) {
  Window w;
  w.origin = file_start_ns + static_cast<uint64_t>(start_s * 1e9);
  w.end = end_s < 0.0 ? UINT64_MAX : file_start_ns + static_cast<uint64_t>(end_s * 1e9);
  return w;
}

Role classify(uint64_t log_time, bool input, bool config, const Window& w) {
  if (!input) return Role::kRecordedOutput;
  if (log_time > w.end) return Role::kDropped;
  if (log_time < w.origin) return config ? Role::kConfigAtStart : Role::kDropped;
  return Role::kReplay;
}

uint64_t schedule_target(uint64_t t0, uint64_t log_time, const Window& w, double rate) {
  return t0 + static_cast<uint64_t>(static_cast<double>(log_time - w.origin) / rate);
}

}  // namespace kite::replay
