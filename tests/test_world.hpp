// Helpers for tests: hand-made worlds.
#pragma once

#include <utility>
#include <vector>

#include "stigmergy/world.hpp"

namespace stigmergy::testing {

// A world with the given robots and floor pucks (no random placement), grids built.
World hand_made_world(const Scenario& s, const std::vector<Pose>& robots, const std::vector<std::pair<double, double>>& pucks);

// A hand-made world with the scenario it must be stepped and sensed with: the base scenario with its
// robot and puck counts (and poses) set to match, since the sensors read n = pucks.count from it.
struct HandMade {
  Scenario scenario;
  World world;
};
HandMade hand_made(const Scenario& base, const std::vector<Pose>& robots,
                   const std::vector<std::pair<double, double>>& pucks);

// Puts puck p in robot i's gripper, at the scoop centre, as Rule 1 leaves it.
void hold_puck(World& w, int robot, int puck);

// A lone robot record at a pose (cos and sin kept in step), for the motion functions.
Robot robot_at(double x_m, double y_m, double theta_rad);

}  // namespace stigmergy::testing
