#include "test_world.hpp"

#include <cmath>

namespace stigmergy::testing {

namespace {

// The base scenario with the hand-made world's robot and puck counts, and its robots' poses.
Scenario fitted(const Scenario& base, const std::vector<Pose>& robots,
                const std::vector<std::pair<double, double>>& pucks) {
  Scenario s = base;
  s.pucks.count = static_cast<int>(pucks.size());
  s.robots.count = static_cast<int>(robots.size());
  s.robots.initial_poses = robots;
  return s;
}

}  // namespace

World hand_made_world(const Scenario& base, const std::vector<Pose>& robots,
                      const std::vector<std::pair<double, double>>& pucks) {
  const Scenario s = fitted(base, robots, pucks);
  World w = make_world(s, 0);
  for (std::size_t p = 0; p < pucks.size(); ++p) {
    w.puck_x[p] = pucks[p].first;
    w.puck_y[p] = pucks[p].second;
  }
  file_floor_pucks(s, w);
  return w;
}

HandMade hand_made(const Scenario& base, const std::vector<Pose>& robots,
                   const std::vector<std::pair<double, double>>& pucks) {
  Scenario s = fitted(base, robots, pucks);
  World w = hand_made_world(s, robots, pucks);
  return {std::move(s), std::move(w)};
}

void hold_puck(World& w, int robot, int puck) {
  take_puck(w, puck, robot);
  w.robots[robot].held_puck = puck;
  gripper_point(w.derived, w.robots[robot], w.puck_x[puck], w.puck_y[puck]);
}

Robot robot_at(double x_m, double y_m, double theta_rad) {
  Robot r;
  r.x_m = x_m;
  r.y_m = y_m;
  r.theta_rad = theta_rad;
  r.cos_theta = std::cos(theta_rad);
  r.sin_theta = std::sin(theta_rad);
  r.scoop_frame = scoop_frame_of(r);
  return r;
}

}  // namespace stigmergy::testing
