#include "viewer/client_queue.hpp"

namespace kite::viewer {

ClientQueue::Push ClientQueue::push(Outgoing m) {
  const size_t n = m.bytes();
  Push result = Push::kQueued;
  // Evict the oldest droppable messages until the new one fits.
  while (!fits(n)) {
    auto it = q_.begin();
    while (it != q_.end() && !it->droppable) ++it;
    if (it == q_.end()) break;
    bytes_ -= it->bytes();
    q_.erase(it);
    ++dropped_;
    result = Push::kEvictedOld;
  }
  if (!fits(n)) {
    if (m.droppable) {
      ++dropped_;
      return Push::kDroppedNew;
    }
    // Only undroppable messages left: accept up to twice the bounds, then give up.
    if (q_.size() + 1 > 2 * max_messages_ || bytes_ + n > 2 * max_bytes_) return Push::kOverflow;
  }
  bytes_ += n;
  q_.push_back(std::move(m));
  ++queued_total_;
  return result;
}

Outgoing ClientQueue::pop() {
  Outgoing m = std::move(q_.front());
  q_.pop_front();
  bytes_ -= m.bytes();
  return m;
}

}  // namespace kite::viewer
