// LatestBox<T>: single-slot, lock-free hand-over of the latest value from one producer
// (a DDS callback) to one consumer (the service loop). A triple buffer: three
// preallocated slots; the producer copies into its back slot and swaps it with the
// middle one; the consumer swaps the middle slot into its front slot when fresh. Neither
// side ever waits for the other, and nothing allocates after setup as long as T's copy
// assignment reuses capacity: true for the generated kite_msgs types (std::vector
// sequences and fixed_string bounded strings) once prepare() has reserved their bound.
// Values are never torn: the consumer owns its front slot until its next update().
//
// Exactly one producer thread and one consumer thread at a time (serialise producers
// yourself if several callback threads may publish; Reader<T> does).
//
//   kite::dds::LatestBox<kite_msgs::ReferencePath> box;
//   box.prepare([](kite_msgs::ReferencePath& p) { p.points().reserve(4096); });  // setup
//   box.publish(sample);                          // producer (callback)
//   if (box.update()) use(box.value());           // consumer (loop): true when new
#pragma once

#include <atomic>
#include <cstdint>

namespace kite::dds {

template <class T>
class LatestBox {
 public:
  LatestBox() = default;
  explicit LatestBox(const T& initial) : slots_{initial, initial, initial} {}
  LatestBox(const LatestBox&) = delete;
  LatestBox& operator=(const LatestBox&) = delete;

  // Setup only (no producer or consumer running): applies f to every slot, e.g. to
  // reserve sequence capacity.
  template <class F>
  void prepare(F&& f) {
    for (T& s : slots_) f(s);
  }

  // Producer: copies v in and makes it the latest value. Wait-free.
  void publish(const T& v) {
    slots_[back_] = v;
    commit();
  }
  // Producer, zero-copy variant: fill producer_slot() in place, then commit().
  T& producer_slot() { return slots_[back_]; }
  void commit() {
    const uint8_t prev =
        middle_.exchange(static_cast<uint8_t>(back_ | kFresh), std::memory_order_acq_rel);
    back_ = prev & kIndex;
    published_.fetch_add(1, std::memory_order_relaxed);
  }

  // Consumer: takes the latest value if a new one was published since the last call.
  // Returns true if value() changed. Wait-free.
  bool update() {
    if ((middle_.load(std::memory_order_acquire) & kFresh) == 0) return false;
    const uint8_t prev = middle_.exchange(front_, std::memory_order_acq_rel);
    front_ = prev & kIndex;
    has_value_ = true;
    return true;
  }
  // Consumer: the value taken by the last successful update() (T{} / initial before).
  const T& value() const { return slots_[front_]; }
  // Consumer: false until the first successful update().
  bool has_value() const { return has_value_; }
  // Any thread: number of publish()/commit() calls so far.
  uint64_t published() const { return published_.load(std::memory_order_relaxed); }

 private:
  static constexpr uint8_t kIndex = 0x3;
  static constexpr uint8_t kFresh = 0x4;
  T slots_[3]{};
  uint8_t back_ = 0;                // producer-owned
  std::atomic<uint8_t> middle_{1};  // shared: index | kFresh
  uint8_t front_ = 2;               // consumer-owned
  bool has_value_ = false;          // consumer-owned
  std::atomic<uint64_t> published_{0};
};

}  // namespace kite::dds
