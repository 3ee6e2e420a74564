// Everything a controller reads at a decision, from its own robot's sensors.
#include "stigmergy/sensors.hpp"

namespace stigmergy {

Readings read_sensors(const Scenario& s, const World& w, int robot, bool with_concentration) {
  const Robot& r = w.robots[robot];
  Readings in;
  in.time_s = w.time_s;
  in.pose = {r.x_m, r.y_m, r.theta_rad};
  in.obstacle = obstacle_detectors(s, w, robot);
  if (with_concentration) in.concentration = concentration_detectors(s, w, robot);
  in.holding = r.held_puck >= 0;
  in.backup_ended = r.backup_ended;
  return in;
}

}  // namespace stigmergy
