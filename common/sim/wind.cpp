#include "sim/wind.hpp"

#include <algorithm>
#include <cmath>

namespace kite::sim {

WindField::WindField(const WindSettings& s, std::uint64_t seed)
    : s_(s), gust_rng_(seed, 11), turb_rng_(seed, 12) {
  if (s.shear.model == "power") shear_ = Shear::kPower;
  if (s.shear.model == "log") {
    shear_ = Shear::kLog;
    log_den_ = std::log(s.shear.reference_height_m / s.shear.roughness_length_m);
  }
  dir_ = Vec3(std::cos(s.direction_rad), std::sin(s.direction_rad), 0.0);
  lateral_ = Vec3(-dir_.y(), dir_.x(), 0.0);
  if (s.gusts.enabled) {
    gusts_[0] = draw_gust(0.0);
    gusts_[1] = draw_gust(gusts_[0].end);
  }
  if (s.turbulence.enabled) {
    // Exact discretisation of the Gauss-Markov process on the knot grid.
    sigma_ = s.turbulence.intensity * s.speed_mps;
    turb_a_ = std::exp(-s.turbulence.knot_interval_s / s.turbulence.time_constant_s);
    turb_b_ = sigma_ * std::sqrt(1.0 - turb_a_ * turb_a_);
    knots_[0] = Vec3(sigma_ * turb_rng_.normal(), sigma_ * turb_rng_.normal(),
                     0.5 * sigma_ * turb_rng_.normal());
    knots_[1] = draw_turbulence_step(knots_[0]);
    knots_[2] = draw_turbulence_step(knots_[1]);
  } else {
    for (auto& k : knots_) k.setZero();
  }
}

WindField::Gust WindField::draw_gust(double after) {
  Gust g;
  const double gap = -s_.gusts.mean_interval_s * std::log(1.0 - gust_rng_.uniform());
  const double duration = s_.gusts.duration_s * (0.5 + gust_rng_.uniform());
  const double sign = gust_rng_.uniform() < 0.7 ? 1.0 : -1.0;  // mostly gusts, some lulls
  g.start = after + gap;
  g.end = g.start + duration;
  g.amplitude = sign * s_.gusts.amplitude_mps * (0.5 + 0.5 * gust_rng_.uniform());
  return g;
}

Vec3 WindField::draw_turbulence_step(const Vec3& prev) {
  const double n1 = turb_rng_.normal();
  const double n2 = turb_rng_.normal();
  const double n3 = turb_rng_.normal();
  return Vec3(turb_a_ * prev.x() + turb_b_ * n1, turb_a_ * prev.y() + turb_b_ * n2,
              turb_a_ * prev.z() + 0.5 * turb_b_ * n3);
}

void WindField::advance_to(double t, double /*h*/) {
  if (s_.gusts.enabled) {
    while (gusts_[0].end <= t) {
      gusts_[0] = gusts_[1];
      gusts_[1] = draw_gust(gusts_[0].end);
    }
  }
  if (s_.turbulence.enabled) {
    const double dk = s_.turbulence.knot_interval_s;
    while (t >= static_cast<double>(knot0_ + 1) * dk) {
      knots_[0] = knots_[1];
      knots_[1] = knots_[2];
      knots_[2] = draw_turbulence_step(knots_[1]);
      ++knot0_;
    }
  }
}

double WindField::gust(const Gust& g, double t) const {
  if (t <= g.start || t >= g.end) return 0.0;
  return 0.5 * g.amplitude * (1.0 - std::cos(2.0 * M_PI * (t - g.start) / (g.end - g.start)));
}

double WindField::shear_factor(double z) const {
  switch (shear_) {
    case Shear::kPower:
      return std::pow(std::max(z, s_.shear.min_height_m) / s_.shear.reference_height_m,
                      s_.shear.exponent);
    case Shear::kLog:
      return std::log(std::max(z, s_.shear.min_height_m) / s_.shear.roughness_length_m) / log_den_;
    case Shear::kNone:
      break;
  }
  return 1.0;
}

Vec3 WindField::at(double t, double z) const {
  double along = s_.speed_mps * shear_factor(z);
  if (s_.gusts.enabled) along += gust(gusts_[0], t) + gust(gusts_[1], t);
  Vec3 v = along * dir_;
  if (s_.turbulence.enabled) {
    const double u =
        std::clamp(t / s_.turbulence.knot_interval_s - static_cast<double>(knot0_), 0.0, 2.0);
    const int i = u < 1.0 ? 0 : 1;
    const double f = u - i;
    const Vec3 k = knots_[i] + f * (knots_[i + 1] - knots_[i]);
    v += k.x() * dir_ + k.y() * lateral_ + Vec3(0.0, 0.0, k.z());
  }
  return v;
}

}  // namespace kite::sim
