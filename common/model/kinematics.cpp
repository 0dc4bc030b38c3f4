#include "model/kinematics.hpp"

#include <cmath>

namespace kite::model {

Vec3 position(double theta, double phi, double r) {
  const double ct = std::cos(theta);
  return Vec3(r * ct * std::cos(phi), r * ct * std::sin(phi), r * std::sin(theta));
}

double heading(double theta, double theta_dot, double phi_dot, double gamma_fallback,
               double min_rate) {
  const double east = std::cos(theta) * phi_dot;
  if (std::hypot(east, theta_dot) < min_rate || !std::isfinite(east) || !std::isfinite(theta_dot)) {
    return gamma_fallback;
  }
  return std::atan2(east, theta_dot);
}

Vec2 rates(const Vec2& xi, double gamma, const ModelParams& p) {
  const double w = p.v / p.r;
  return Vec2(w * std::cos(gamma), w * std::sin(gamma) / std::cos(xi(0)));
}

Vec2 f_d(const Vec2& xi, double gamma, const ModelParams& p, double ts) {
  return xi + ts * rates(xi, gamma, p);
}

Mat2 jacobian_xi(const Vec2& xi, double gamma, const ModelParams& p, double ts) {
  // d/dtheta [1/cos(theta)] = sin(theta)/cos^2(theta); theta_dot does not depend on xi.
  const double w = ts * p.v / p.r;
  const double c = std::cos(xi(0));
  Mat2 a = Mat2::Identity();
  a(1, 0) = w * std::sin(gamma) * std::sin(xi(0)) / (c * c);
  return a;
}

Vec2 jacobian_gamma(const Vec2& xi, double gamma, const ModelParams& p, double ts) {
  const double w = ts * p.v / p.r;
  return Vec2(-w * std::sin(gamma), w * std::cos(gamma) / std::cos(xi(0)));
}

double wrap_pi(double a) {
  constexpr double kTwoPi = 2.0 * M_PI;
  double w = std::fmod(a + M_PI, kTwoPi);
  if (w <= 0.0) w += kTwoPi;
  return w - M_PI;
}

}  // namespace kite::model
