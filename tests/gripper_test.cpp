// The gripper and its microswitch (paper section 2, SPEC 2). For a robot at (0.45, 0.45) heading +x the
// scoop centre is g = centre + (R + r_puck) heading = (0.45 + 0.036 + 0.015, 0.45) = (0.501, 0.45).
// A floor puck fits when |p - g| <= the scoop tolerance: SPEC 2 first said 0.5 r_puck = 7.5 mm (kept in
// data/scenarios/spec-original.toml), the calibrated default is r_puck = 15 mm (docs/model.md); these tests
// set the tolerance they work by hand. The microswitch fires, while holding, for another floor puck with
// |p - g| <= 2 r_puck + 0.0075 = 0.0375 m that lies ahead of the robot's centre.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "stigmergy/sensors.hpp"
#include "test_world.hpp"

namespace stigmergy {
namespace {

using testing::hand_made;
using testing::hold_puck;

constexpr double kGx = 0.501, kGy = 0.45;
constexpr double kHalfRadius = 0.0075;  // SPEC 2's scoop tolerance, 0.5 r_puck

Scenario with_scoop(double tolerance_m) {
  Scenario s = paper_scenario();
  s.gripper.scoop_tolerance_m = tolerance_m;
  return s;
}

int scoop_with(const std::vector<std::pair<double, double>>& pucks, double heading_rad = 0.0,
               double tolerance_m = kHalfRadius) {
  const auto [s, w] = hand_made(with_scoop(tolerance_m), {{0.45, 0.45, heading_rad}}, pucks);
  return puck_in_scoop(s, w, 0);
}

TEST(Gripper, ScoopCentreIsRPlusRPuckAhead) {
  const auto [s, w] = hand_made(paper_scenario(), {{0.45, 0.45, std::numbers::pi / 2}}, {});
  double gx = 0.0, gy = 0.0;
  gripper_point(w.derived, w.robots[0], gx, gy);
  EXPECT_NEAR(gx, 0.45, 1e-15);
  EXPECT_NEAR(gy, 0.501, 1e-15);
}

TEST(Gripper, PuckFitsWithinHalfARadiusOfTheScoopCentreAsSpec2FirstSaid) {
  EXPECT_EQ(scoop_with({{kGx, kGy}}), 0);
  EXPECT_EQ(scoop_with({{kGx + 0.0074, kGy}}), 0);
  EXPECT_EQ(scoop_with({{kGx + 0.0076, kGy}}), -1);
  EXPECT_EQ(scoop_with({{kGx - 0.0074, kGy}}), 0);
  EXPECT_EQ(scoop_with({{kGx, kGy + 0.0074}}), 0);
  EXPECT_EQ(scoop_with({{kGx, kGy - 0.0076}}), -1);
  // Diagonal: (0.0053, 0.0053) is 0.00750 m away (inside by 5e-6); (0.0054, 0.0054) is 0.00764 m.
  EXPECT_EQ(scoop_with({{kGx + 0.0053, kGy + 0.0053}}), 0);
  EXPECT_EQ(scoop_with({{kGx + 0.0054, kGy + 0.0054}}), -1);
  // A puck under the robot's centre, or centred on its rim ahead (x = 0.486, 0.015 m short of g), does
  // not fit: the robot passes over it.
  EXPECT_EQ(scoop_with({{0.45, 0.45}}), -1);
  EXPECT_EQ(scoop_with({{0.486, 0.45}}), -1);
}

TEST(Gripper, CalibratedToleranceIsOnePuckRadius) {
  // The default (one puck radius, 0.015 m): 0.0149 fits, 0.0151 does not; diagonally (0.0105, 0.0105) is
  // 0.01485 m away and fits, (0.0107, 0.0107) is 0.01513 m and does not.
  const double tol = paper_scenario().gripper.scoop_tolerance_m;
  ASSERT_EQ(tol, 0.015);
  EXPECT_EQ(scoop_with({{kGx + 0.0149, kGy}}, 0.0, tol), 0);
  EXPECT_EQ(scoop_with({{kGx + 0.0151, kGy}}, 0.0, tol), -1);
  EXPECT_EQ(scoop_with({{kGx - 0.0149, kGy}}, 0.0, tol), 0);
  EXPECT_EQ(scoop_with({{kGx, kGy - 0.0151}}, 0.0, tol), -1);
  EXPECT_EQ(scoop_with({{kGx + 0.0105, kGy + 0.0105}}, 0.0, tol), 0);
  EXPECT_EQ(scoop_with({{kGx + 0.0107, kGy + 0.0107}}, 0.0, tol), -1);
}

TEST(Gripper, ScoopTurnsWithTheHeading) {
  // Heading +y: g = (0.45, 0.501). The puck that fitted ahead of a robot heading +x is now 0.072 m off.
  EXPECT_EQ(scoop_with({{0.45, 0.501 + 0.007}}, std::numbers::pi / 2), 0);
  EXPECT_EQ(scoop_with({{kGx, kGy}}, std::numbers::pi / 2), -1);
}

TEST(Gripper, NearestWinsAndTiesGoToTheLowestIndex) {
  // 0.006 m (puck 0) against 0.002 m (puck 1): puck 1.
  EXPECT_EQ(scoop_with({{kGx + 0.006, kGy}, {kGx - 0.002, kGy}}), 1);
  // A stack of two at 0.003 m (pucks 1 and 3) beats puck 0 at 0.005 and puck 2 at 0.004: puck 1, although
  // puck 3 was inserted into its cell later and so is met first.
  EXPECT_EQ(scoop_with({{kGx + 0.005, kGy}, {kGx, kGy + 0.003}, {kGx - 0.004, kGy}, {kGx, kGy + 0.003}}), 1);
}

TEST(Gripper, HeldPuckIsNeverInTheScoop) {
  auto [s, w] = hand_made(with_scoop(kHalfRadius), {{0.45, 0.45, 0.0}, {0.2, 0.2, 0.0}}, {{0.0, 0.0}});
  hold_puck(w, 1, 0);  // robot 1's puck, moved to robot 0's scoop centre by hand
  w.puck_x[0] = kGx;
  w.puck_y[0] = kGy;
  EXPECT_EQ(puck_in_scoop(s, w, 0), -1);
}

// Robot 0 at (0.45, 0.45) heading +x holds puck 0; the other pucks lie on the floor.
bool microswitch_with(std::vector<std::pair<double, double>> floor, const Scenario& base = paper_scenario()) {
  floor.insert(floor.begin(), {0.0, 0.0});
  auto [s, w] = hand_made(base, {{0.45, 0.45, 0.0}}, floor);
  hold_puck(w, 0, 0);
  return microswitch(s, w, 0);
}

TEST(Gripper, MicroswitchFiresWhenAnotherPuckTouchesTheHeldOne) {
  EXPECT_TRUE(microswitch_with({{kGx + 0.037, kGy}}));
  EXPECT_FALSE(microswitch_with({{kGx + 0.038, kGy}}));
  // Beside the held puck: still ahead of the robot's centre (0.051 m along the heading).
  EXPECT_TRUE(microswitch_with({{kGx, kGy + 0.037}}));
  EXPECT_FALSE(microswitch_with({{kGx, kGy - 0.038}}));
  EXPECT_FALSE(microswitch_with({}));
  // A stack on the held puck's spot touches it too.
  EXPECT_TRUE(microswitch_with({{kGx, kGy}}));
}

TEST(Gripper, MicroswitchNeedsAHeldPuck) {
  const auto [s, w] = hand_made(paper_scenario(), {{0.45, 0.45, 0.0}}, {{kGx + 0.03, kGy}});
  EXPECT_FALSE(microswitch(s, w, 0));
}

TEST(Gripper, MicroswitchIgnoresPucksBehindTheCentre) {
  // With the paper's numbers every point within 0.0375 of g is ahead of the centre (0.051 - 0.0375 > 0), so
  // widen the microswitch to 2 r + 0.04 = 0.07 m: then a puck 0.005 m behind the centre is 0.056 m from g,
  // within reach but behind, and must not fire; 0.005 m ahead of the centre (0.046 m from g) fires.
  Scenario wide = paper_scenario();
  wide.gripper.microswitch_tolerance_m = 0.04;
  EXPECT_FALSE(microswitch_with({{0.445, 0.45}}, wide));
  EXPECT_TRUE(microswitch_with({{0.455, 0.45}}, wide));
}

}  // namespace
}  // namespace stigmergy
