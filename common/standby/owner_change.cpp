#include "standby/owner_change.hpp"

#include <algorithm>

namespace kite::standby {

std::optional<OwnerChange> OwnerChangeTracker::sample(const WriterId& writer,
                                                      std::uint64_t rx_ns) noexcept {
  const std::uint64_t t = std::max(rx_ns, last_ns_);
  if (!have_) {
    have_ = true;
    owner_ = writer;
    last_ns_ = t;
    return std::nullopt;
  }
  if (writer == owner_) {
    last_ns_ = t;
    return std::nullopt;
  }
  OwnerChange c;
  c.from = owner_;
  c.to = writer;
  c.last_old_ns = last_ns_;
  c.first_new_ns = t;
  c.gap_ns = t - last_ns_;
  c.index = ++changes_;
  max_gap_ns_ = std::max(max_gap_ns_, c.gap_ns);
  owner_ = writer;
  last_ns_ = t;
  return c;
}

void ModeWindow::add(std::uint64_t rx_ns, std::uint8_t mode) noexcept {
  ring_[head_] = Entry{rx_ns, mode < kModes ? mode : static_cast<std::uint8_t>(2)};
  head_ = (head_ + 1) % kCapacity;
  n_ = std::min(n_ + 1, kCapacity);
}

ModeWindow::Counts ModeWindow::count(std::uint64_t from_ns, std::uint64_t to_ns) const noexcept {
  Counts c;
  for (std::size_t k = 0; k < n_; ++k) {
    const Entry& e = ring_[(head_ + kCapacity - 1 - k) % kCapacity];
    if (e.rx_ns < from_ns || e.rx_ns > to_ns) continue;
    ++c.by_mode[e.mode];
    ++c.total;
  }
  return c;
}

std::uint64_t ModeWindow::oldest_ns() const noexcept {
  if (n_ == 0) return 0;
  return ring_[(head_ + kCapacity - n_) % kCapacity].rx_ns;
}

}  // namespace kite::standby
