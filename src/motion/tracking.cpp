#include "motion/tracking.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace stigmergy {

TrackingError tracking_error(const Robot& r, const Command& c, double v_r, double time_s) {
  const double travelled = v_r * (time_s - c.t0_s);
  const double dx = c.x0_m + travelled * c.cos_heading - r.x_m;
  const double dy = c.y0_m + travelled * c.sin_heading - r.y_m;
  TrackingError e;
  e.e_x = r.cos_theta * dx + r.sin_theta * dy;
  e.e_y = -r.sin_theta * dx + r.cos_theta * dy;
  // sin and cos of theta_r - theta from the two unit vectors: no trigonometric call, and no wrap needed.
  e.sin_e_theta = c.sin_heading * r.cos_theta - c.cos_heading * r.sin_theta;
  e.cos_e_theta = c.cos_heading * r.cos_theta + c.sin_heading * r.sin_theta;
  return e;
}

Velocity kanayama(const TrackingGains& k, double v_r, const TrackingError& e) {
  return {v_r * e.cos_e_theta + k.k_x * e.e_x, v_r * (k.k_y * e.e_y + k.k_theta * e.sin_e_theta)};
}

Velocity saturate_wheels(Velocity u, double wheel_base_m, double max_wheel_speed_mps) {
  const double half = 0.5 * u.omega_radps * wheel_base_m;
  const double fastest = std::max(std::abs(u.v_mps + half), std::abs(u.v_mps - half));
  if (fastest > max_wheel_speed_mps) {
    const double scale = max_wheel_speed_mps / fastest;
    u.v_mps *= scale;
    u.omega_radps *= scale;
  }
  return u;
}

void integrate_arc(Robot& r, Velocity u, double dt_s) {
  const double dtheta = u.omega_radps * dt_s;
  const double theta = r.theta_rad + dtheta;
  const double c = std::cos(theta), s = std::sin(theta);
  if (std::abs(dtheta) > 1e-9) {
    const double radius = u.v_mps / u.omega_radps;
    r.x_m += radius * (s - r.sin_theta);
    r.y_m -= radius * (c - r.cos_theta);
  } else {
    // Straight to within rounding: the chord along the mean heading.
    r.x_m += u.v_mps * dt_s * 0.5 * (c + r.cos_theta);
    r.y_m += u.v_mps * dt_s * 0.5 * (s + r.sin_theta);
  }
  r.theta_rad = theta > std::numbers::pi    ? theta - 2.0 * std::numbers::pi
                : theta <= -std::numbers::pi ? theta + 2.0 * std::numbers::pi
                                             : theta;
  r.cos_theta = c;
  r.sin_theta = s;
  r.v_mps = u.v_mps;
  r.omega_radps = u.omega_radps;
}

}  // namespace stigmergy
