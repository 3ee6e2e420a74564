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

namespace {

// cos and sin of a small angle by their Taylor series, exact to rounding for |h| <= 0.1 (the first term
// left out is below 1e-19): one step's half turn is at most about 0.025 rad, and this is several times
// cheaper than a libm call in the innermost loop.
constexpr double kSmallAngle = 0.1;

// cos h and sin(h)/h by Horner's rule on their Taylor coefficients (multiplications only).
void small_cos_sinc(double h, double& c, double& sinc) {
  constexpr double c2 = 1.0 / 2, c4 = 1.0 / 24, c6 = 1.0 / 720, c8 = 1.0 / 40320, c10 = 1.0 / 3628800;
  constexpr double s2 = 1.0 / 6, s4 = 1.0 / 120, s6 = 1.0 / 5040, s8 = 1.0 / 362880, s10 = 1.0 / 39916800;
  const double h2 = h * h;
  c = 1.0 - h2 * (c2 - h2 * (c4 - h2 * (c6 - h2 * (c8 - h2 * c10))));
  sinc = 1.0 - h2 * (s2 - h2 * (s4 - h2 * (s6 - h2 * (s8 - h2 * s10))));
}

}  // namespace

void integrate_arc(Robot& r, Velocity u, double dt_s) {
  // An arc of turn 2h has the chord v dt sin(h)/h along the heading turned by h: one formula for lines,
  // arcs and turns on the spot, with no division by omega.
  const double h = 0.5 * u.omega_radps * dt_s;
  double ch = 1.0, sinc = 1.0;
  if (std::abs(h) <= kSmallAngle) {
    small_cos_sinc(h, ch, sinc);
  } else {
    ch = std::cos(h);
    sinc = std::sin(h) / h;
  }
  const double sh = sinc * h;
  const double chord = u.v_mps * dt_s * sinc;
  const double mid_c = r.cos_theta * ch - r.sin_theta * sh;
  const double mid_s = r.sin_theta * ch + r.cos_theta * sh;
  r.x_m += chord * mid_c;
  r.y_m += chord * mid_s;
  // The heading turns by 2h: rotate the unit vector once more by h, then pull its length back to 1
  // (one Newton step), so that rounding never lets it drift.
  double c = mid_c * ch - mid_s * sh;
  double s = mid_s * ch + mid_c * sh;
  const double norm = 1.5 - 0.5 * (c * c + s * s);
  c *= norm;
  s *= norm;
  const double theta = r.theta_rad + 2.0 * h;
  r.theta_rad = theta > std::numbers::pi    ? theta - 2.0 * std::numbers::pi
                : theta <= -std::numbers::pi ? theta + 2.0 * std::numbers::pi
                                             : theta;
  r.cos_theta = c;
  r.sin_theta = s;
  r.v_mps = u.v_mps;
  r.omega_radps = u.omega_radps;
}

}  // namespace stigmergy
