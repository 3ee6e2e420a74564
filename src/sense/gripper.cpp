// The U-shaped gripper and its microswitch (paper section 2; SPEC 2).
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

int puck_in_scoop(const Scenario&, const World& w, int robot) {
  double gx = 0.0, gy = 0.0;
  gripper_point(w.derived, w.robots[robot], gx, gy);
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
