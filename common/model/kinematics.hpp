// Control model of the kite: paper eq. (1), (2), (3b), (3c) and its forward-Euler
// discretisation f_d (section 3.1) with analytic Jacobians (section 3.2).
//
// State xi = (theta, phi): elevation [rad] from the ground plane towards the kite and
// azimuth [rad] from the wind direction e_x. Input gamma: heading [rad], the angle from
// the kite's local north (towards the zenith) to its velocity projected on the tangent
// plane of the wind window, positive towards +phi.
#pragma once

#include <Eigen/Core>

namespace kite::model {

using Vec2 = Eigen::Matrix<double, 2, 1>;
using Vec3 = Eigen::Matrix<double, 3, 1>;
using Mat2 = Eigen::Matrix<double, 2, 2>;

// Parameters of eq. (3). They vary slowly and are identified online.
struct ModelParams {
  double K = -2.0;   // [rad/(s m)] steering gain of (3a), gamma_dot = K delta(t - t_d)
  double t_d = 0.6;  // [s] input dead time of (3a)
  double v = 25.0;   // [m/s] tangential speed v_theta_phi of (3b), (3c)
  double r = 150.0;  // [m] line length
};

// Eq. (1): p_GK_G, kite position from the ground station G in the ground frame [m].
Vec3 position(double theta, double phi, double r);

// Eq. (2) with atan2, so that all four quadrants are resolved:
// gamma = atan2(cos(theta) phi_dot, theta_dot) in (-pi, pi].
// Below `min_rate` [rad/s] of angular speed on the sphere the direction is undefined;
// then `gamma_fallback` (typically the previous estimate) is returned.
double heading(double theta, double theta_dot, double phi_dot, double gamma_fallback = 0.0,
               double min_rate = 1e-6);

// Eq. (3b), (3c): (theta_dot, phi_dot) [rad/s].
Vec2 rates(const Vec2& xi, double gamma, const ModelParams& p);

// Forward Euler of (3b), (3c) with step ts [s]: xi_{k+1} = f_d(xi_k, gamma_k).
Vec2 f_d(const Vec2& xi, double gamma, const ModelParams& p, double ts);

// A = d f_d / d xi at (xi, gamma).
Mat2 jacobian_xi(const Vec2& xi, double gamma, const ModelParams& p, double ts);

// B = d f_d / d gamma at (xi, gamma).
Vec2 jacobian_gamma(const Vec2& xi, double gamma, const ModelParams& p, double ts);

// Wraps an angle to (-pi, pi].
double wrap_pi(double a);

}  // namespace kite::model
