#include "sense/gripper_clearance.hpp"

#include <cmath>

#include "stigmergy/sensors.hpp"

namespace stigmergy {

namespace {

// Rounding margin on the clearance: distances here carry errors near 1e-16 m.
constexpr double kRounding_m = 1e-9;

// Measures the nearest floor puck within one puck cell of the scoop centre g, and how far g may now move
// before a puck could fit the scoop or touch the held one (triangle inequality): none lies nearer than the
// clearance to g, so none lies nearer than clearance - |g' - g| to a later centre g'.
void record(World& w, Robot& r, double gx, double gy, double nearest2) {
  const Derived& d = w.derived;
  const double clearance = std::sqrt(nearest2) - kRounding_m;
  const double scoop = clearance - d.capture_reach_m, touch = clearance - d.microswitch_reach_m;
  GripperClearance& c = r.gripper_clearance;
  c.x_m = gx;
  c.y_m = gy;
  c.scoop_slack2 = scoop > 0.0 ? scoop * scoop : -1.0;
  c.microswitch_slack2 = touch > 0.0 ? touch * touch : -1.0;
  c.puck_insertions = w.puck_grid.insertions;
}

NearestPuck measure(World& w, Robot& r, double gx, double gy) {
  const NearestPuck n = nearest_floor_puck(w, gx, gy, w.derived.puck_cell_m);
  record(w, r, gx, gy, n.d2);
  return n;
}

// Has g stayed within `slack2` (squared) of the measured centre, with no puck laid down since?
bool still_clear(const World& w, const GripperClearance& c, double slack2, double gx, double gy) {
  const double dx = gx - c.x_m, dy = gy - c.y_m;
  return dx * dx + dy * dy < slack2 && c.puck_insertions == w.puck_grid.insertions;
}

}  // namespace

void forget_strayed_clearance(const World& w, Robot& r) {
  GripperClearance& c = r.gripper_clearance;
  double gx = 0.0, gy = 0.0;
  gripper_point(w.derived, r, gx, gy);
  const double dx = gx - c.x_m, dy = gy - c.y_m, cell = w.derived.puck_cell_m;
  if (!(dx * dx + dy * dy < cell * cell)) c.scoop_slack2 = c.microswitch_slack2 = -1.0;
}

int scoop_through_clearance(const Scenario&, World& w, int robot) {
  Robot& r = w.robots[robot];
  double gx = 0.0, gy = 0.0;
  gripper_point(w.derived, r, gx, gy);
  if (w.derived.mouth_capture) {
    // The clearance keeps capture_reach_m clear, which covers every step the wheels can make; a step that
    // moved farther (a hand-made pose) asks the floor directly.
    GripperClearance& c = r.gripper_clearance;
    const double reach = mouth_capture_reach(w, r);
    const bool covered = reach <= w.derived.capture_reach_m;
    if (covered && still_clear(w, c, c.scoop_slack2, gx, gy)) return -1;
    if (reach > w.derived.puck_cell_m) {
      c.scoop_slack2 = c.microswitch_slack2 = -1.0;
      return puck_through_mouth(w, r, gx, gy, reach);
    }
    // The measurement and the mouth's question in one pass over the floor near g.
    const MouthScan scan = scan_mouth(w, r, gx, gy, reach, w.derived.puck_cell_m);
    record(w, r, gx, gy, scan.nearest2);
    return scan.puck;
  }
  if (still_clear(w, r.gripper_clearance, r.gripper_clearance.scoop_slack2, gx, gy)) return -1;
  // The nearest puck within a cell is also the nearest within the tolerance, if it lies that near.
  const NearestPuck n = measure(w, r, gx, gy);
  return n.d2 <= w.derived.scoop_tolerance2 ? n.puck : -1;
}

bool microswitch_through_clearance(const Scenario& s, World& w, int robot) {
  Robot& r = w.robots[robot];
  if (r.held_puck < 0) return false;
  double gx = 0.0, gy = 0.0;
  gripper_point(w.derived, r, gx, gy);
  if (still_clear(w, r.gripper_clearance, r.gripper_clearance.microswitch_slack2, gx, gy)) return false;
  if (measure(w, r, gx, gy).d2 > w.derived.microswitch_reach2) return false;
  return microswitch(s, w, robot);
}

}  // namespace stigmergy
