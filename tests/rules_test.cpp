// Rules 1-5 (paper section 2; SPEC 3) on hand-made readings: Rule 5 > Rule 2 > Rule 1 > Rules 3/4.
// Rules 1 and 2 themselves run in the gripper stage (step.cpp); here: the controller's share of them.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "control/controllers.hpp"
#include "stigmergy/step.hpp"
#include "test_world.hpp"

namespace stigmergy {
namespace {

constexpr double kPi = std::numbers::pi;

Readings readings(double theta_rad, std::array<int, kSectors> pucks, bool holding = false,
                  std::array<bool, kSectors> obstacle = {}) {
  Readings in;
  in.time_s = 10.0;
  in.pose = {0.45, 0.45, theta_rad};
  in.holding = holding;
  in.obstacle = obstacle;
  for (int k = 0; k < kSectors; ++k) in.concentration[k] = pucks[k] / 49.0;
  return in;
}

struct RulesFixture : ::testing::Test {
  Scenario s = [] {
    Scenario x = paper_scenario();
    x.controller = "rules";
    return x;
  }();
  std::unique_ptr<Controller> c = make_rules(s);
  Rng rng{3};
  Command cmd;
};

TEST_F(RulesFixture, Rule3FollowsTheMinimumNonZeroConcentration) {
  c->decide(readings(0.3, {4, 0, 9, 2, 7}), rng, cmd);  // S4 (-45 degrees) is the smallest non-zero
  EXPECT_EQ(cmd.motion, Motion::kTrack);
  EXPECT_DOUBLE_EQ(cmd.heading_rad, 0.3 - kPi / 4);
  EXPECT_EQ(cmd.x0_m, 0.45);
  EXPECT_EQ(cmd.t0_s, 10.0);
  EXPECT_TRUE(cmd.drop_allowed);
}

TEST_F(RulesFixture, Rule4FollowsTheMaximumConcentrationWhenHolding) {
  c->decide(readings(0.3, {4, 0, 9, 2, 11}, true), rng, cmd);  // S5 (-90 degrees)
  EXPECT_EQ(cmd.motion, Motion::kTrack);
  EXPECT_DOUBLE_EQ(cmd.heading_rad, 0.3 - kPi / 2);
  c->decide(readings(0.3, {14, 0, 9, 2, 11}, true), rng, cmd);  // S1 (+90 degrees)
  EXPECT_DOUBLE_EQ(cmd.heading_rad, 0.3 + kPi / 2);
}

TEST_F(RulesFixture, GoalNoneTurnsOnTheSpotUntilADetectorSeesAPuck) {
  c->decide(readings(1.0, {0, 0, 0, 0, 0}), rng, cmd);
  EXPECT_EQ(cmd.motion, Motion::kTurn);
  EXPECT_EQ(cmd.turn_rate_radps, s.behaviour.turn_rate_radps);
  EXPECT_TRUE(std::isinf(cmd.turn_left_rad));
  EXPECT_TRUE(cmd.drop_allowed);
  c->decide(readings(1.2, {0, 0, 0, 0, 0}), rng, cmd);
  EXPECT_EQ(cmd.motion, Motion::kTurn);
  c->decide(readings(1.4, {3, 0, 0, 0, 0}), rng, cmd);  // a puck comes into S1
  EXPECT_EQ(cmd.motion, Motion::kTrack);
  EXPECT_DOUBLE_EQ(cmd.heading_rad, 1.4 + kPi / 2);
}

TEST_F(RulesFixture, TheGoalHeadingIsKeptWhileTheGoalIsUnchangedAndTheErrorExceedsTheTolerance) {
  c->decide(readings(0.0, {0, 3, 9, 9, 9}), rng, cmd);  // S2: +45 degrees
  const Command first = cmd;
  EXPECT_DOUBLE_EQ(first.heading_rad, kPi / 4);
  Readings later = readings(0.5, {0, 3, 9, 9, 9});  // turned 28.6 degrees: error 16.4 > 5
  later.time_s = 10.5;
  later.pose.x_m = 0.46;
  c->decide(later, rng, cmd);
  EXPECT_EQ(cmd.heading_rad, first.heading_rad);
  EXPECT_EQ(cmd.t0_s, first.t0_s);
  EXPECT_EQ(cmd.x0_m, first.x0_m);
  // Within 5 degrees of the target: re-chosen from the present heading.
  later = readings(kPi / 4 - 0.05, {0, 3, 9, 9, 9});
  later.time_s = 11.0;
  c->decide(later, rng, cmd);
  EXPECT_DOUBLE_EQ(cmd.heading_rad, kPi / 4 - 0.05 + kPi / 4);
  EXPECT_EQ(cmd.t0_s, 11.0);
}

TEST_F(RulesFixture, AChangedGoalSectorIsReChosenAtOnce) {
  c->decide(readings(0.0, {0, 3, 9, 9, 9}), rng, cmd);  // S2
  Readings later = readings(0.2, {9, 9, 9, 9, 2});       // now S5, error still large
  later.time_s = 10.1;
  c->decide(later, rng, cmd);
  EXPECT_DOUBLE_EQ(cmd.heading_rad, 0.2 - kPi / 2);
  EXPECT_EQ(cmd.t0_s, 10.1);
}

TEST_F(RulesFixture, Rule5AnObstacleAheadBeatsGoalFollowingAndDisallowsDrops) {
  c->decide(readings(0.0, {0, 3, 9, 9, 9}, true), rng, cmd);
  ASSERT_EQ(cmd.motion, Motion::kTrack);
  ASSERT_TRUE(cmd.drop_allowed);
  // A wall ahead and to the left (O1 + O2 > O4 + O5): turn right, on the spot; drops disallowed.
  c->decide(readings(0.0, {0, 3, 9, 9, 9}, true, {true, true, true, false, false}), rng, cmd);
  EXPECT_EQ(cmd.motion, Motion::kTurn);
  EXPECT_EQ(cmd.turn_rate_radps, -s.behaviour.turn_rate_radps);
  EXPECT_FALSE(cmd.drop_allowed);
  // Front clear: on by an extra angle U(0, 90 degrees), drops still disallowed.
  c->decide(readings(-0.5, {0, 3, 9, 9, 9}, true, {true, false, false, false, false}), rng, cmd);
  EXPECT_EQ(cmd.motion, Motion::kTurn);
  EXPECT_GT(cmd.turn_left_rad, 0.0);
  EXPECT_LE(cmd.turn_left_rad, kPi / 2);
  EXPECT_FALSE(cmd.drop_allowed);
  cmd.turn_left_rad = 0.0;  // the motion stage finished the turn
  c->decide(readings(-1.0, {0, 3, 9, 9, 9}, true), rng, cmd);
  EXPECT_EQ(cmd.motion, Motion::kTrack);  // goal following resumes: holding, max in S3..S5 tie
  EXPECT_TRUE(cmd.drop_allowed);
}

TEST_F(RulesFixture, SideObstaclesAloneDoNotStartRule5) {
  c->decide(readings(0.0, {0, 3, 9, 9, 9}, false, {true, false, false, false, true}), rng, cmd);
  EXPECT_EQ(cmd.motion, Motion::kTrack);
  EXPECT_DOUBLE_EQ(cmd.heading_rad, kPi / 4);
  EXPECT_TRUE(cmd.drop_allowed);
}

TEST_F(RulesFixture, Rule5OutranksGoalNoneToo) {
  c->decide(readings(0.0, {0, 0, 0, 0, 0}, false, {false, false, false, true, true}), rng, cmd);
  EXPECT_EQ(cmd.motion, Motion::kTurn);
  EXPECT_EQ(cmd.turn_rate_radps, s.behaviour.turn_rate_radps);  // away from the right: left
  EXPECT_FALSE(cmd.drop_allowed);
}

TEST_F(RulesFixture, AfterTheBackUpARandomTurnThenGoalFollowing) {
  // The default (docs/model.md, change 2): a random turn on the spot, U(0, 90 degrees), then Rules 3/4.
  c->decide(readings(0.0, {0, 3, 9, 9, 9}, true), rng, cmd);
  cmd.motion = Motion::kStop;
  Readings after = readings(0.01, {0, 3, 9, 9, 9});
  after.backup_ended = true;
  c->decide(after, rng, cmd);
  ASSERT_EQ(cmd.motion, Motion::kTurn);
  EXPECT_EQ(std::abs(cmd.turn_rate_radps), s.behaviour.turn_rate_radps);
  EXPECT_GT(cmd.turn_left_rad, 0.0);
  EXPECT_LE(cmd.turn_left_rad, kPi / 2);
  Readings during = readings(0.3, {0, 3, 9, 9, 9});
  c->decide(during, rng, cmd);
  EXPECT_EQ(cmd.motion, Motion::kTurn);  // the turn runs to its end
  cmd.turn_left_rad = 0.0;
  c->decide(during, rng, cmd);
  EXPECT_EQ(cmd.motion, Motion::kTrack);  // then goal following: the minimum, S2
  EXPECT_DOUBLE_EQ(cmd.heading_rad, 0.3 + kPi / 4);
}

TEST_F(RulesFixture, AfterTheBackUpGoalFollowingSimplyResumesUnderSpecOriginal) {
  s.behaviour.random_turn_after_backup = false;
  c = make_rules(s);
  c->decide(readings(0.0, {0, 3, 9, 9, 9}, true), rng, cmd);  // S3..S5 tie for the max
  cmd.motion = Motion::kStop;  // what the end of Rule 2's back-up leaves
  Readings after = readings(0.01, {0, 3, 9, 9, 9});  // dropped: now the minimum, S2
  after.backup_ended = true;
  after.time_s = 12.0;
  c->decide(after, rng, cmd);
  EXPECT_EQ(cmd.motion, Motion::kTrack);
  EXPECT_DOUBLE_EQ(cmd.heading_rad, 0.01 + kPi / 4);
  EXPECT_EQ(cmd.t0_s, 12.0);
  EXPECT_TRUE(cmd.drop_allowed);
}

TEST_F(RulesFixture, TiesKeepThePreviousGoalSector) {
  c->decide(readings(0.0, {9, 9, 1, 9, 9}, true), rng, cmd);  // max tied in S1, S2, S4, S5: drawn
  const double first = cmd.heading_rad;
  for (int k = 0; k < 20; ++k) {
    Readings in = readings(first, {9, 9, 1, 9, 9}, true);  // heading reached: re-chosen, same sector
    in.time_s = 11.0 + k;
    c->decide(in, rng, cmd);
    EXPECT_DOUBLE_EQ(std::remainder(cmd.heading_rad - 2 * first, 2 * kPi), 0.0);
  }
}

// In the world: Rule 1 scoops even while Rule 5 turns, and Rule 5 outranks Rule 2 (no drop on the turn).
// Robot 0 faces two pucks in a row, the first in its scoop, the second touching it; robot 1 stands
// 0.1 m ahead of it (inside the IR reach of 3R) or is absent.
TEST(RulesInTheWorld, Rule5OutranksTheMicroswitch) {
  Scenario s = paper_scenario();
  s.controller = "rules";
  const double g = 0.3 + s.robots.radius_m + s.pucks.radius_m;
  const std::vector<std::pair<double, double>> pucks{{g, 0.45}, {g + 2 * s.pucks.radius_m, 0.45}};
  auto [s2, blocked] = testing::hand_made(s, {{0.3, 0.45, 0.0}, {0.4, 0.45, 0.0}}, pucks);
  auto free = testing::hand_made(s, {{0.3, 0.45, 0.0}, {0.8, 0.8, 0.0}}, pucks).world;
  for (int k = 0; k < 10; ++k) {
    step(s2, blocked);
    step(s2, free);
  }
  EXPECT_EQ(blocked.counters.pickups, 1);
  EXPECT_EQ(blocked.counters.drops, 0);
  EXPECT_EQ(blocked.robots[0].command.motion, Motion::kTurn);
  EXPECT_EQ(free.counters.pickups, 1);
  EXPECT_EQ(free.counters.drops, 1);
  EXPECT_EQ(free.robots[0].command.motion, Motion::kReverse);
}

}  // namespace
}  // namespace stigmergy
