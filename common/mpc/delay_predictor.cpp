#include "mpc/delay_predictor.hpp"

#include "mpc/wrap.hpp"

#include <algorithm>

namespace kite::mpc {

void CommandHistory::configure(int capacity) {
  buf_.assign(static_cast<std::size_t>(std::max(capacity, 1)), 0.0);
  head_ = 0;
  size_ = 1;
}

void CommandHistory::reset(double gamma) {
  std::fill(buf_.begin(), buf_.end(), gamma);
  head_ = 0;
  size_ = capacity();
}

void CommandHistory::push(double gamma) {
  head_ = (head_ + 1) % capacity();
  buf_[static_cast<std::size_t>(head_)] = gamma;
  size_ = std::min(size_ + 1, capacity());
}

void CommandHistory::replace_newest(double gamma) { buf_[static_cast<std::size_t>(head_)] = gamma; }

bool CommandHistory::pop_newest() {
  if (size_ <= 1) return false;
  head_ = (head_ - 1 + capacity()) % capacity();
  --size_;
  return true;
}

double CommandHistory::back(int i) const {
  const int j = std::clamp(i, 0, size_ - 1);
  return buf_[static_cast<std::size_t>((head_ - j + capacity()) % capacity())];
}

model::Vec2 predict_delay(const model::Vec2& xi_k, const CommandHistory& history, int d,
                          const model::ModelParams& params, double ts, model::Vec2* points) {
  model::Vec2 xi = xi_k;
  if (points != nullptr) points[0] = xi;
  for (int j = 0; j < d; ++j) {
    // gamma_{k+j} = gamma_cmd_{k+j-d} = back(d - 1 - j).
    xi = model::f_d(xi, history.back(d - 1 - j), params, ts);
    xi(1) = wrap_angle(xi(1));
    if (points != nullptr) points[j + 1] = xi;
  }
  return xi;
}

}  // namespace kite::mpc
