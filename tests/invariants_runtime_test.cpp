// --check-invariants: check_invariants() finds each kind of broken world, and seeded runs of every
// controller pass it after every step.
#include "stigmergy/invariants.hpp"

#include <gtest/gtest.h>

#include "stigmergy/experiment.hpp"
#include "test_world.hpp"

namespace stigmergy {
namespace {

// The scenario of the hand-made world below: two robots, two pucks.
Scenario small_scenario() {
  Scenario s = paper_scenario();
  s.pucks.count = 2;
  s.robots.count = 2;
  s.robots.initial_poses = {{0.3, 0.3, 0.0}, {0.6, 0.6, 0.0}};
  return s;
}

World two_robots(const Scenario& s) {
  return testing::hand_made_world(s, s.robots.initial_poses, {{0.45, 0.45}, {0.2, 0.7}});
}

TEST(CheckInvariants, AHandMadeWorldHolds) {
  const Scenario s = small_scenario();
  EXPECT_EQ(check_invariants(s, two_robots(s)), "");
}

TEST(CheckInvariants, FindsOverlappingRobots) {
  const Scenario s = small_scenario();
  World w = two_robots(s);
  w.robots[1].x_m = 0.35;
  w.robots[1].y_m = 0.3;
  EXPECT_NE(check_invariants(s, w).find("overlap"), std::string::npos);
}

TEST(CheckInvariants, FindsARobotInsideAWall) {
  const Scenario s = small_scenario();
  World w = two_robots(s);
  w.robots[0].x_m = 0.01;
  EXPECT_NE(check_invariants(s, w).find("inside a wall"), std::string::npos);
}

TEST(CheckInvariants, FindsANaN) {
  const Scenario s = small_scenario();
  World w = two_robots(s);
  w.puck_y[1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(check_invariants(s, w).find("puck 1"), std::string::npos);
}

TEST(CheckInvariants, FindsAPuckWithTwoStories) {
  const Scenario s = small_scenario();
  World w = two_robots(s);
  w.puck_holder[0] = 1;  // says robot 1 holds it; robot 1 holds nothing
  EXPECT_NE(check_invariants(s, w).find("holder"), std::string::npos);
}

TEST(CheckInvariants, EveryControllerPassesAfterEveryStep) {
  for (const std::string& controller : controller_names()) {
    for (int robots = 1; robots <= 2; ++robots) {
      for (std::uint64_t seed = 1; seed <= 3; ++seed) {
        Scenario s = paper_scenario();
        s.controller = controller;
        s.robots.count = robots;
        s.seed = seed;
        s.measure.max_minutes = 5;
        RunOptions o;
        o.check_invariants = true;
        EXPECT_NO_THROW(run_experiment(s, o)) << controller << " robots=" << robots << " seed=" << seed;
      }
    }
  }
}

}  // namespace
}  // namespace stigmergy
