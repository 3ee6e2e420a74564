// Helpers for tests: hand-made worlds.
#pragma once

#include <vector>

#include "stigmergy/world.hpp"

namespace stigmergy::testing {

// A world with the given robots and floor pucks (no random placement), grids built.
World hand_made_world(const Scenario& s, const std::vector<Pose>& robots, const std::vector<std::pair<double, double>>& pucks);

}  // namespace stigmergy::testing
