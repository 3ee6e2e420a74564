// The gripper clearance (sense/gripper_clearance): a cached "nothing in the scoop, the microswitch open"
// that skips Rule 1's and Rule 2's puck queries. A puck laid down breaks only the clearances measured within a
// puck cell of it (issue 11: at swarm scale a puck is laid somewhere at almost every step), and a robot that
// strays from its clearance's centre forgets it. Against the reference queries: by hand, and at every step
// of crowded runs of every controller.
#include <string>

#include <gtest/gtest.h>

#include "sense/gripper_clearance.hpp"
#include "stigmergy/controller.hpp"
#include "stigmergy/experiment.hpp"
#include "stigmergy/sensors.hpp"
#include "stigmergy/step.hpp"

namespace stigmergy {
namespace {

// Two robots 0.5 m apart, facing +x, and one floor puck far from both.
struct TwoRobots {
  Scenario s = paper_scenario();
  World w;
  TwoRobots() {
    s.pucks.count = 1;
    s.robots.count = 2;
    s.robots.initial_poses = {Pose{0.2, 0.2, 0.0}, Pose{0.7, 0.2, 0.0}};
    w = make_world(s, 1);
    w.puck_x[0] = 0.45;
    w.puck_y[0] = 0.8;
    file_floor_pucks(s, w);
  }
  void scoop_centre(int robot, double& x, double& y) const { gripper_point(w.derived, w.robots[robot], x, y); }
};

TEST(GripperClearance, APuckLaidFarAwayKeepsItAndOneLaidInTheScoopBreaksIt) {
  TwoRobots t;
  EXPECT_EQ(scoop_through_clearance(t.s, t.w, 0), -1);  // measures: the nearest puck is far
  EXPECT_EQ(scoop_through_clearance(t.s, t.w, 1), -1);
  const GripperClearance kept = t.w.robots[0].gripper_clearance;
  ASSERT_GT(kept.scoop_slack2, 0.0);
  ASSERT_GT(t.w.robots[1].gripper_clearance.scoop_slack2, 0.0);
  // Robot 1 lays a puck in its own scoop, 0.5 m from robot 0's: robot 0's clearance holds and is kept.
  double x1 = 0.0, y1 = 0.0;
  t.scoop_centre(1, x1, y1);
  take_puck(t.w, 0, 1);
  lay_puck(t.w, 0, x1, y1);
  EXPECT_EQ(t.w.robots[0].gripper_clearance.scoop_slack2, kept.scoop_slack2);
  EXPECT_LT(t.w.robots[1].gripper_clearance.scoop_slack2, 0.0);
  EXPECT_EQ(scoop_through_clearance(t.s, t.w, 0), puck_in_scoop(t.s, t.w, 0));
  // The same puck laid in robot 0's scoop: its clearance is forgotten and the scoop finds the puck.
  double x0 = 0.0, y0 = 0.0;
  t.scoop_centre(0, x0, y0);
  take_puck(t.w, 0, 1);
  lay_puck(t.w, 0, x0 + 0.005, y0);
  EXPECT_LT(t.w.robots[0].gripper_clearance.scoop_slack2, 0.0);
  EXPECT_EQ(scoop_through_clearance(t.s, t.w, 0), 0);
  EXPECT_EQ(puck_in_scoop(t.s, t.w, 0), 0);
}

// Puts robot i at the pose of `pose`, not backing up, and refiles it.
void put_at(World& w, int i, const Robot& pose) {
  Robot& r = w.robots[i];
  r.x_m = pose.x_m;
  r.y_m = pose.y_m;
  r.theta_rad = pose.theta_rad;
  r.cos_theta = pose.cos_theta;
  r.sin_theta = pose.sin_theta;
  r.backup_steps_left = 0;
  w.robot_grid.update(i, r.x_m, r.y_m);
}

// Robot `i` measures its clearance, is carried off more than a puck cell and backs up there (unasked, as in
// Rule 2's back-up). Robot `j`, put where `i` was and holding puck 0 with puck 1 against it, drops it in
// the step, where `i`'s scoop was. Then `i` is put back. The gripper stage must have forgotten the strayed
// clearance before the drop: the drop looks for the clearances it breaks near the robots' present
// positions, and would not have found this one.
void expect_a_strayed_clearance_forgotten(const Scenario& s, World& w, StepThreads& threads, int i, int j) {
  Robot& a = w.robots[i];
  Robot& b = w.robots[j];
  const Robot before = a;
  double gx = 0.0, gy = 0.0;
  gripper_point(w.derived, a, gx, gy);
  // Puck 1 ahead of the scoop, beyond what the scoop's clearance keeps clear but where it will touch the puck
  // that j carries there; puck 0 to j.
  ASSERT_LT(w.derived.capture_reach_m, w.derived.microswitch_reach_m);
  const double ahead = 0.5 * (w.derived.capture_reach_m + w.derived.microswitch_reach_m);
  move_floor_puck(w, 1, gx + ahead * a.cos_theta, gy + ahead * a.sin_theta);
  ASSERT_EQ(scoop_through_clearance(s, w, i), -1);
  ASSERT_GT(a.gripper_clearance.scoop_slack2, 0.0) << "the test needs a clearance in use";
  a.x_m += a.x_m > 0.5 * s.arena.width_m ? -0.3 : 0.3;
  w.robot_grid.update(i, a.x_m, a.y_m);
  a.backup_steps_left = 50;
  a.command.motion = Motion::kReverse;
  put_at(w, j, before);
  take_puck(w, 0, j);
  b.held_puck = 0;
  const std::int64_t drops = w.counters.drops;
  step(s, w, threads);
  ASSERT_EQ(w.counters.drops, drops + 1) << "robot j must drop its puck in the step";
  ASSERT_EQ(w.puck_holder[0], kFloor);
  put_at(w, i, before);
  EXPECT_EQ(puck_in_scoop(s, w, i), 0);
  EXPECT_EQ(scoop_through_clearance(s, w, i), 0);
}

TEST(GripperClearance, ARobotThatStraysForgetsItsClearanceSoAPuckLaidBehindItIsFound) {
  {  // one pass per robot (the paper's two robots)
    TwoRobots t;
    t.s.pucks.count = 2;
    t.w = make_world(t.s, 1);
    t.w.puck_x = {0.45, 0.5};
    t.w.puck_y = {0.8, 0.8};
    file_floor_pucks(t.s, t.w);
    StepThreads one(1);
    expect_a_strayed_clearance_forgotten(t.s, t.w, one, 0, 1);
  }
  {  // the split stages: 1,100 robots (more than two chunks) on two threads, in a 30 m arena
    Scenario s = paper_scenario();
    s.robots.count = 1100;
    s.pucks.count = 2;
    s.arena.width_m = s.arena.height_m = 30.0;
    validate(s);
    World w = make_world(s, 5);
    w.puck_x = {15.0, 16.0};
    w.puck_y = {29.0, 29.0};
    file_floor_pucks(s, w);
    StepThreads two(2);
    expect_a_strayed_clearance_forgotten(s, w, two, 7, 8);
  }
  // A robot that has moved less than a puck cell keeps its clearance (the slack decides).
  TwoRobots u;
  EXPECT_EQ(scoop_through_clearance(u.s, u.w, 0), -1);
  const double slack2 = u.w.robots[0].gripper_clearance.scoop_slack2;
  u.w.robots[0].x_m += 0.001;
  forget_strayed_clearance(u.w, u.w.robots[0]);
  EXPECT_EQ(u.w.robots[0].gripper_clearance.scoop_slack2, slack2);
}

// At every step of a crowded run, every robot's questions asked through its clearance (on a copy of the
// world, since asking renews a clearance) against the reference queries.
TEST(GripperClearance, AnswersAsTheReferenceQueriesAtEveryStepOfCrowdedRuns) {
  for (const std::string& controller : controller_names()) {
    Scenario base = paper_scenario();
    base.controller = controller;
    Scenario s = scale_to_robots(base, 60);
    s.arena.width_m /= 2.0;  // four times the paper's robot density, pucks as many as it has
    s.arena.height_m /= 2.0;
    s.pucks.count /= 4;
    validate(s);
    World w = make_world(s, 9);
    std::int64_t asked = 0, drops_before = 0;
    for (int k = 0; k < 3000; ++k) {
      step(s, w);
      World copy = w;
      for (int i = 0; i < static_cast<int>(copy.robots.size()); ++i) {
        const Robot& r = copy.robots[i];
        if (r.held_puck < 0) {
          ASSERT_EQ(scoop_through_clearance(s, copy, i), puck_in_scoop(s, copy, i))
              << controller << ", step " << k << ", robot " << i;
        } else {
          ASSERT_EQ(microswitch_through_clearance(s, copy, i), microswitch(s, copy, i))
              << controller << ", step " << k << ", robot " << i;
        }
        ++asked;
      }
      if (k == 0) drops_before = w.counters.drops;
    }
    EXPECT_GT(w.counters.drops - drops_before, 50) << controller << ": the test must lay pucks down";
    EXPECT_GT(asked, 0);
  }
}

}  // namespace
}  // namespace stigmergy
