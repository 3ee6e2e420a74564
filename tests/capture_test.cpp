// The capture model (docs/model.md, "The capture model"; issue 22): a U-shaped gripper driven forward takes a
// floor puck whose centre passes through its mouth, the segment of half-width w = 0.03 m through the scoop
// centre g across the heading, on its way in; or one that already fits neatly (|p - g| <= 0.015 m).
//
// Hand-worked frame: a robot heading +x with its centre at x, y = 0.45 has g = (x + 0.051, 0.45), the mouth
// along x = x + 0.051 from y = 0.42 to 0.48. A step from x = 0.45 to 0.4505 moves the mouth from 0.501 to
// 0.5015: a puck at x = 0.5012 is ahead of it before the step (local x 0.0512 > 0.051) and behind after
// (0.0507), and its path in the robot's frame is the line y = its offset, crossed at that offset.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "sense/gripper_clearance.hpp"
#include "stigmergy/controller.hpp"
#include "stigmergy/sensors.hpp"
#include "stigmergy/step.hpp"
#include "test_world.hpp"

namespace stigmergy {
namespace {

using testing::hand_made;

constexpr double kY = 0.45;

// The robot's scoop frame at `from`, its pose now at `to`: what puck_in_scoop answers for this step.
int taken_between(const Scenario& base, Pose from, Pose to, std::vector<std::pair<double, double>> pucks) {
  auto [s, w] = hand_made(base, {from}, pucks);
  Robot& r = w.robots[0];
  r.x_m = to.x_m;
  r.y_m = to.y_m;
  r.theta_rad = to.theta_rad;
  r.cos_theta = std::cos(to.theta_rad);
  r.sin_theta = std::sin(to.theta_rad);
  return puck_in_scoop(s, w, 0);
}

int forward_half_mm(double offset_m, const Scenario& base = paper_scenario()) {
  return taken_between(base, {0.45, kY, 0.0}, {0.4505, kY, 0.0}, {{0.5012, kY + offset_m}});
}

TEST(Capture, ThePaperScenarioTakesPucksThroughTheMouth) {
  EXPECT_EQ(paper_scenario().gripper.capture, Capture::kMouth);
  EXPECT_EQ(paper_scenario().gripper.mouth_half_width_m, 0.03);
  EXPECT_EQ(paper_scenario().gripper.scoop_tolerance_m, 0.015);
}

TEST(Capture, APuckCrossingTheMouthWithinItsHalfWidthIsTaken) {
  EXPECT_EQ(forward_half_mm(0.0), 0);
  EXPECT_EQ(forward_half_mm(0.0195), 0);  // the near-miss of paper-v1: 51 sin(22.5 deg) = 19.5 mm
  EXPECT_EQ(forward_half_mm(0.0299), 0);
  EXPECT_EQ(forward_half_mm(-0.0299), 0);
  EXPECT_EQ(forward_half_mm(0.0301), -1);  // beside the arm: the robot passes over it (paper section 2)
  EXPECT_EQ(forward_half_mm(-0.0301), -1);
}

TEST(Capture, TheWindowOfPaperV1TakesOnlyWhatFitsNeatly) {
  Scenario v1 = paper_scenario();
  v1.gripper.capture = Capture::kWindow;
  // At the end of the step the puck lies 0.0003 m behind g: within 0.015 m only up to about that offset.
  EXPECT_EQ(forward_half_mm(0.0149, v1), 0);
  EXPECT_EQ(forward_half_mm(0.0151, v1), -1);
  EXPECT_EQ(forward_half_mm(0.0195, v1), -1);
  EXPECT_EQ(forward_half_mm(0.0195), 0);
}

TEST(Capture, TheMouthHalfWidthIsAKey) {
  Scenario narrow = paper_scenario();
  narrow.gripper.mouth_half_width_m = 0.02;
  EXPECT_EQ(forward_half_mm(0.0199, narrow), 0);
  EXPECT_EQ(forward_half_mm(0.0201, narrow), -1);
}

TEST(Capture, APuckAlreadyBehindTheMouthIsNotTakenUnlessItFitsNeatly) {
  // Local x 0.045 (behind the mouth) both before and after: no crossing. Offset 0.02 is 0.0209 m from g, not
  // a neat fit; offset 0.01 is 0.0117 m from g and fits.
  EXPECT_EQ(taken_between(paper_scenario(), {0.45, kY, 0.0}, {0.4505, kY, 0.0}, {{0.4955, kY + 0.02}}), -1);
  EXPECT_EQ(taken_between(paper_scenario(), {0.45, kY, 0.0}, {0.4505, kY, 0.0}, {{0.4955, kY + 0.01}}), 0);
}

TEST(Capture, BackingAwayIsNotTakingIn) {
  // The same step backwards: the puck goes from behind the mouth (0.0507) to ahead of it (0.0512).
  EXPECT_EQ(taken_between(paper_scenario(), {0.4505, kY, 0.0}, {0.45, kY, 0.0}, {{0.5012, kY + 0.02}}), -1);
}

TEST(Capture, TheMouthTurnsWithTheHeading) {
  // Heading +y, one step of 0.5 mm: the mouth lies along y = 0.501 -> 0.5015, offsets along -x.
  const double up = std::numbers::pi / 2;
  EXPECT_EQ(taken_between(paper_scenario(), {0.45, 0.45, up}, {0.45, 0.4505, up}, {{0.45 - 0.025, 0.5012}}), 0);
  EXPECT_EQ(taken_between(paper_scenario(), {0.45, 0.45, up}, {0.45, 0.4505, up}, {{0.45 - 0.031, 0.5012}}), -1);
  // The puck that crossed a robot heading +x does not cross one heading +y.
  EXPECT_EQ(taken_between(paper_scenario(), {0.45, 0.45, up}, {0.45, 0.4505, up}, {{0.5012, 0.45}}), -1);
}

TEST(Capture, ATurnOnTheSpotSweepsThePuckInFromTheMouthsFront) {
  // A puck 0.056 m ahead of the centre (0.005 m beyond the mouth's line). Turning left, its local bearing goes
  // from -phi0 to -phi1: it crosses x = 0.051 where cos(phi) = 0.051 / 0.056, phi = 24.4 deg, at the offset
  // 0.056 sin(24.4 deg) = 0.0231 m, inside the mouth. A step from 24 to 25 degrees crosses; 20 to 24 does not.
  const double rho = 0.056, deg = std::numbers::pi / 180;
  auto turn = [&](double from_deg, double to_deg) {
    return taken_between(paper_scenario(), {0.45, kY, from_deg * deg}, {0.45, kY, to_deg * deg}, {{0.45 + rho, kY}});
  };
  EXPECT_EQ(turn(24.0, 25.0), 0);
  EXPECT_EQ(turn(-24.0, -25.0), 0);
  EXPECT_EQ(turn(20.0, 24.0), -1);
  EXPECT_EQ(turn(25.0, 24.0), -1);  // back the other way: from inside out
  // Farther out, 0.062 m: the crossing (at 34.7 deg) is at an offset of 0.0353 m, beside the arm.
  EXPECT_EQ(taken_between(paper_scenario(), {0.45, kY, 34.0 * deg}, {0.45, kY, 35.5 * deg}, {{0.45 + 0.062, kY}}), -1);
}

TEST(Capture, OfSeveralPucksTakenInOneStepTheNearestToTheScoopCentre) {
  // Both cross; the one at offset 0.005 ends 0.0050 m from g, the one at 0.02 ends 0.0200 m from it.
  EXPECT_EQ(taken_between(paper_scenario(), {0.45, kY, 0.0}, {0.4505, kY, 0.0}, {{0.5012, kY + 0.02}, {0.5012, kY - 0.005}}), 1);
}

TEST(Capture, AStepFartherThanTheWheelsCanDriveStillFindsItsPuck) {
  // A pose set down 0.2 m on (a hand-made world, or the viewer before its frame is renewed): the path crosses
  // the mouth at the offset 0.01, far beyond the reach the gripper clearance keeps clear.
  auto [s, w] = hand_made(paper_scenario(), {{0.25, kY, 0.0}}, {{0.40, kY + 0.01}});
  w.robots[0].x_m = 0.45;
  EXPECT_GT(mouth_capture_reach(w, w.robots[0]), w.derived.capture_reach_m);
  EXPECT_EQ(puck_in_scoop(s, w, 0), 0);
  EXPECT_EQ(scoop_through_clearance(s, w, 0), 0);
}

// A lone random-walk robot heads +x from (0.2, 0.45) along a straight line (no obstacle within its IR reach)
// towards a puck 0.15 m ahead at a lateral offset; stepped through step() for 6 s. The path in the robot's
// frame is straight, so the answer must not depend on the physics step.
bool drives_over_and_takes(double dt_s, double offset_m) {
  Scenario base = paper_scenario();
  base.controller = "random";
  base.motion.dt_s = dt_s;
  auto [s, w] = hand_made(base, {{0.2, kY, 0.0}}, {{0.4, kY + offset_m}});
  const int steps = static_cast<int>(std::lround(6.0 / dt_s));
  for (int i = 0; i < steps && w.robots[0].held_puck < 0; ++i) step(s, w);
  return w.robots[0].held_puck == 0;
}

TEST(Capture, DoesNotDependOnThePhysicsStep) {
  for (double dt : {0.0025, 0.005, 0.01, 0.02, 0.05, 0.1}) {
    EXPECT_TRUE(drives_over_and_takes(dt, 0.0)) << dt;
    EXPECT_TRUE(drives_over_and_takes(dt, 0.0295)) << dt;
    EXPECT_TRUE(drives_over_and_takes(dt, -0.0295)) << dt;
    EXPECT_FALSE(drives_over_and_takes(dt, 0.0305)) << dt;
    EXPECT_FALSE(drives_over_and_takes(dt, -0.0305)) << dt;
  }
}

// Rule 3's approach to a lone puck (issue 22): the goal sector is the one sector that sees it, and the robot
// follows that sector's centre, so the puck rides at the edge of S3 and the scoop passes it about 51 sin(22.5
// deg) = 19.5 mm to one side, outside paper-v1's window but inside the mouth. From 12 seeded poses 0.2-0.35 m
// from the puck, every decision period from 0.05 to 0.2 s takes it within a minute.
bool rules_take_the_lone_puck(const Scenario& base, double period_s, std::uint64_t seed) {
  Rng rng(seed);
  const double dist = rng.uniform(0.2, 0.35), bearing = rng.uniform(-std::numbers::pi, std::numbers::pi);
  const double heading = rng.uniform(-std::numbers::pi, std::numbers::pi);
  Scenario sc = base;
  sc.controller = "rules";
  sc.motion.decision_period_s = period_s;
  auto [s, w] = hand_made(sc, {{0.45 + dist * std::cos(bearing), 0.45 + dist * std::sin(bearing), heading}}, {{0.45, 0.45}});
  for (int i = 0; i < 6000 && w.robots[0].held_puck < 0; ++i) step(s, w);
  return w.robots[0].held_puck == 0;
}

TEST(Capture, RulesTakeALonePuckAtEveryDecisionPeriod) {
  for (int hundredths = 5; hundredths <= 20; ++hundredths) {
    const double period = hundredths / 100.0;
    for (std::uint64_t seed = 1; seed <= 12; ++seed)
      EXPECT_TRUE(rules_take_the_lone_puck(paper_scenario(), period, seed)) << "period " << period << ", seed " << seed;
  }
}

TEST(Capture, PaperV1MissesMostLonePucks) {
  // The mechanism of issue 22, pinned: with the window, at the default decision period, most of the same
  // approaches pass the puck by 15-18 mm and never come back within the minute.
  Scenario v1 = paper_scenario();
  v1.gripper.capture = Capture::kWindow;
  int taken = 0;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) taken += rules_take_the_lone_puck(v1, 0.1, seed);
  EXPECT_LE(taken, 4);
}

}  // namespace
}  // namespace stigmergy
