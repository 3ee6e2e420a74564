// The low-level controller: Kanayama et al. (1990) tracking under perfect velocity tracking, wheel
// saturation of a differential drive, and exact unicycle arcs.
#pragma once

#include "stigmergy/world.hpp"

namespace stigmergy {

struct Velocity {
  double v_mps = 0.0;
  double omega_radps = 0.0;
};

// Tracking error in the robot frame (Kanayama eq. 2): e_x ahead, e_y to the left, e_theta wrapped.
struct TrackingError {
  double e_x = 0.0, e_y = 0.0;
  double sin_e_theta = 0.0, cos_e_theta = 1.0;
};

TrackingError tracking_error(const Robot& r, const Command& c, double v_r, double time_s);

// Kanayama's stable tracking law: v = v_r cos e_theta + K_x e_x,
// omega = omega_r + v_r (K_y e_y + K_theta sin e_theta), with omega_r = 0 on a straight reference.
Velocity kanayama(const TrackingGains& k, double v_r, const TrackingError& e);

// v_R,L = v +- omega b / 2; if either exceeds the limit, scale both by the same factor (keeps curvature).
Velocity saturate_wheels(Velocity u, double wheel_base_m, double max_wheel_speed_mps);

// Exact integration of x' = v cos theta, y' = v sin theta, theta' = omega over dt (an arc, or a line).
void integrate_arc(Robot& r, Velocity u, double dt_s);

}  // namespace stigmergy
