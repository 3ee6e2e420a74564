// The U-shaped gripper and its microswitch (paper section 2; SPEC 2).
#include <algorithm>
#include <cmath>
#include <limits>

#include "sense/gripper_clearance.hpp"
#include "stigmergy/sensors.hpp"

namespace stigmergy {

NearestPuck nearest_floor_puck(const World& w, double x_m, double y_m, double reach_m) {
  NearestPuck best{-1, reach_m * reach_m};
  w.puck_grid.for_each_near(x_m, y_m, reach_m, [&](int p) {
    const double dx = w.puck_x[p] - x_m, dy = w.puck_y[p] - y_m;
    const double d2 = dx * dx + dy * dy;
    // Nearest first; equal distances (a stack) go to the lowest index, whatever the cell's order.
    if (d2 < best.d2 || (d2 == best.d2 && (best.puck < 0 || p < best.puck))) {
      best.puck = p;
      best.d2 = d2;
    }
    return true;
  });
  return best;
}

double mouth_capture_reach(const World& w, const Robot& r) {
  const Derived& d = w.derived;
  const ScoopFrame& f = r.scoop_frame;
  const double dx = r.x_m - f.x_m, dy = r.y_m - f.y_m;
  const double cx = r.cos_theta - f.cos_theta, cy = r.sin_theta - f.sin_theta;
  const double travel2 = dx * dx + dy * dy, chord2 = cx * cx + cy * cy;
  // Every step the wheels can make: the reach the gripper clearance keeps clear (no square root).
  if (travel2 <= d.step_travel_m * d.step_travel_m && chord2 <= d.step_turn_chord * d.step_turn_chord)
    return d.capture_reach_m;
  // A turn of 29 degrees or more within one step (a hand-made pose, never the wheels): any puck at all.
  if (!(chord2 < 0.25)) return d.max_reach_m;
  return std::max(d.scoop_tolerance_m, mouth_reach(d, std::sqrt(travel2), std::sqrt(chord2))) + kMouthRounding_m;
}

int puck_through_mouth(const World& w, const Robot& r, double gx, double gy, double reach_m) {
  return scan_mouth(w, r, gx, gy, reach_m, 0.0).puck;
}

MouthScan scan_mouth(const World& w, const Robot& r, double gx, double gy, double reach_m, double measure_m) {
  const Derived& d = w.derived;
  const ScoopFrame& f = r.scoop_frame;
  const double a = d.scoop_reach_m;  // the mouth lies across the heading through g, a ahead of the centre
  const double reach2 = reach_m * reach_m;
  NearestPuck best{-1, std::numeric_limits<double>::infinity()};
  MouthScan scan{-1, measure_m * measure_m};
  w.puck_grid.for_each_near(gx, gy, std::max(reach_m, measure_m), [&](int p) {
    const double px = w.puck_x[p], py = w.puck_y[p];
    const double d2 = (px - gx) * (px - gx) + (py - gy) * (py - gy);
    scan.nearest2 = std::min(scan.nearest2, d2);
    // Of several pucks taken in one step, the nearest to g; equal distances (a stack) the lowest index.
    if (d2 > reach2 || d2 > best.d2 || (d2 == best.d2 && p > best.puck)) return true;
    bool taken = d2 <= d.scoop_tolerance2;  // it fits neatly already (a turn, a robot set down over it)
    if (!taken) {
      // Its path in the robot's frame, from the scoop frame's view (x0, y0) to the pose's (x1, y1): it is
      // taken in when it crosses the mouth's line from ahead within the mouth's half-width. A straight
      // path is exact for a straight move; for an arc its chord, at most micrometres off.
      const double ux1 = px - r.x_m, uy1 = py - r.y_m;
      const double x1 = ux1 * r.cos_theta + uy1 * r.sin_theta;
      if (x1 <= a) {
        const double ux0 = px - f.x_m, uy0 = py - f.y_m;
        const double x0 = ux0 * f.cos_theta + uy0 * f.sin_theta;
        if (x0 > a) {
          const double y1 = uy1 * r.cos_theta - ux1 * r.sin_theta;
          const double y0 = uy0 * f.cos_theta - ux0 * f.sin_theta;
          taken = std::abs(y0 + (x0 - a) / (x0 - x1) * (y1 - y0)) <= d.mouth_half_width_m;
        }
      }
    }
    if (taken) best = {p, d2};
    return true;
  });
  scan.puck = best.puck;
  return scan;
}

int puck_in_scoop(const Scenario&, const World& w, int robot) {
  const Robot& r = w.robots[robot];
  double gx = 0.0, gy = 0.0;
  gripper_point(w.derived, r, gx, gy);
  if (w.derived.mouth_capture) return puck_through_mouth(w, r, gx, gy, mouth_capture_reach(w, r));
  return nearest_floor_puck(w, gx, gy, w.derived.scoop_tolerance_m).puck;
}

bool microswitch(const Scenario&, const World& w, int robot) {
  const Robot& r = w.robots[robot];
  if (r.held_puck < 0) return false;
  double gx = 0.0, gy = 0.0;
  gripper_point(w.derived, r, gx, gy);
  bool touched = false;
  w.puck_grid.for_each_near(gx, gy, w.derived.microswitch_reach_m, [&](int p) {
    const double dx = w.puck_x[p] - gx, dy = w.puck_y[p] - gy;
    const bool ahead = (w.puck_x[p] - r.x_m) * r.cos_theta + (w.puck_y[p] - r.y_m) * r.sin_theta > 0.0;
    touched = dx * dx + dy * dy <= w.derived.microswitch_reach2 && ahead;
    return !touched;
  });
  return touched;
}

}  // namespace stigmergy
