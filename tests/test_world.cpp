#include "test_world.hpp"

namespace stigmergy::testing {

World hand_made_world(const Scenario& base, const std::vector<Pose>& robots,
                      const std::vector<std::pair<double, double>>& pucks) {
  Scenario s = base;
  s.pucks.count = static_cast<int>(pucks.size());
  s.robots.count = static_cast<int>(robots.size());
  s.robots.initial_poses = robots;
  World w = make_world(s, 0);
  w.puck_grid.clear();
  for (std::size_t p = 0; p < pucks.size(); ++p) {
    w.puck_x[p] = pucks[p].first;
    w.puck_y[p] = pucks[p].second;
    w.puck_grid.insert(static_cast<int>(p), w.puck_x[p], w.puck_y[p]);
  }
  return w;
}

}  // namespace stigmergy::testing
