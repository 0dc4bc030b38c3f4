// Dead time of the steering actuator: a fixed-capacity ring buffer written once per
// integration sub-step and read back a (possibly growing) delay later, with linear
// interpolation between samples. Capacity is allocated at setup; push/read never allocate.
#pragma once

#include <algorithm>
#include <cassert>
#include <cmath>
#include <vector>

namespace kite::sim {

class DelayLine {
 public:
  DelayLine() = default;
  // capacity: number of samples kept (>= max delay / sample period + 2); fill: initial value.
  DelayLine(int capacity, double fill) : buf_(static_cast<size_t>(std::max(capacity, 2)), fill) {}

  void push(double v) {
    head_ = (head_ + 1) % size();
    buf_[static_cast<size_t>(head_)] = v;
  }

  // Value pushed `delay_samples` pushes ago (0: the latest), interpolated; clamped to the
  // oldest sample kept.
  double read(double delay_samples) const {
    const double d = std::clamp(delay_samples, 0.0, static_cast<double>(size() - 2));
    const int i = static_cast<int>(std::floor(d));
    const double f = d - i;
    const double a = at(i);
    const double b = at(i + 1);
    return a + f * (b - a);
  }

  int size() const { return static_cast<int>(buf_.size()); }

 private:
  double at(int back) const {
    assert(back >= 0 && back < size());
    return buf_[static_cast<size_t>((head_ - back + size()) % size())];
  }
  std::vector<double> buf_;
  int head_ = 0;
};

}  // namespace kite::sim
