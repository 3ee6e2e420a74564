// The stages of step() in hand-made worlds: Rule 1 (scoop), Rule 2 (microswitch, drop, one-second back-up)
// and contacts with walls and robots (SPEC 1-3).
#include "stigmergy/step.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>

#include <gtest/gtest.h>

#include "stigmergy/sensors.hpp"
#include "test_world.hpp"

namespace stigmergy {
namespace {

using testing::hand_made;
using testing::hold_puck;

// A controller that only ever drives straight along one heading, whatever it meets: it pushes a robot into
// walls and other robots, which no real controller does on purpose (they avoid obstacles, Rule 5).
class Driver final : public Controller {
 public:
  explicit Driver(double heading_rad) : heading_rad_(heading_rad) {}
  bool uses_concentration() const override { return false; }
  void decide(const Readings& in, Rng&, Command& command) override {
    if (command.motion != Motion::kTrack) command = track_from(in.pose, heading_rad_, in.time_s);
  }

 private:
  double heading_rad_;
};

void drive(World& w, int robot, double heading_rad) {
  w.controls[robot].controller = std::make_unique<Driver>(heading_rad);
}

TEST(Step, Rule1TakesAPuckRightAhead) {
  // The random walk starts forward at v_r: after one step of 0.01 s the robot is at x = 0.4505 and its scoop
  // centre at 0.5015, 0.5 mm from puck 0 (placed at the first scoop centre 0.501): it fits and is taken at
  // once, and sits at the scoop centre. Puck 1, far away, stays on the floor.
  auto [s, w] = hand_made(paper_scenario(), {{0.45, 0.45, 0.0}}, {{0.501, 0.45}, {0.2, 0.2}});
  step(s, w);
  const Robot& r = w.robots[0];
  EXPECT_NEAR(r.x_m, 0.4505, 1e-12);
  EXPECT_EQ(w.counters.pickups, 1);
  EXPECT_EQ(r.held_puck, 0);
  EXPECT_EQ(w.puck_holder[0], 0);
  EXPECT_EQ(w.puck_grid.cell_of[0], -1);  // no longer a floor puck
  EXPECT_NEAR(w.puck_x[0], 0.5015, 1e-12);
  EXPECT_NEAR(w.puck_y[0], 0.45, 1e-12);
  EXPECT_EQ(w.puck_holder[1], kFloor);
  EXPECT_EQ(w.puck_x[1], 0.2);
}

TEST(Step, Rule1IgnoresAPuckBesideTheScoop) {
  // 0.02 m to the side of the scoop centre: beyond the scoop tolerance (0.015 m, one puck radius), the
  // robot passes over it.
  auto [s, w] = hand_made(paper_scenario(), {{0.45, 0.45, 0.0}}, {{0.501, 0.47}});
  step(s, w);
  EXPECT_EQ(w.counters.pickups, 0);
  EXPECT_EQ(w.robots[0].held_puck, -1);
}

TEST(Step, CarriedPuckTravelsAtTheScoopCentre) {
  auto [s, w] = hand_made(paper_scenario(), {{0.45, 0.45, 0.0}}, {{0.0, 0.0}});
  hold_puck(w, 0, 0);
  for (int k = 0; k < 50; ++k) step(s, w);
  double gx = 0.0, gy = 0.0;
  gripper_point(w.derived, w.robots[0], gx, gy);
  EXPECT_EQ(w.puck_x[0], gx);
  EXPECT_EQ(w.puck_y[0], gy);
  EXPECT_EQ(w.puck_holder[0], 0);
}

TEST(Step, Rule2DropsAtTheScoopCentreAndBacksUpExactlyOneSecond) {
  // Holding puck 0, the robot steps to x = 0.4505 (scoop centre 0.5015); puck 1 at 0.531 is then 0.0295 m
  // from it, within 2 r + 0.0075 = 0.0375 and ahead: the microswitch fires. The puck is released at the
  // scoop centre, then the robot backs straight up at -v_r = -0.05 m/s for 1 s = 100 steps: 0.05 m.
  auto [s, w] = hand_made(paper_scenario(), {{0.45, 0.45, 0.0}}, {{0.0, 0.0}, {0.531, 0.45}});
  hold_puck(w, 0, 0);
  step(s, w);
  const Robot& r = w.robots[0];
  ASSERT_EQ(w.counters.drops, 1);
  EXPECT_EQ(r.held_puck, -1);
  EXPECT_EQ(w.puck_holder[0], kFloor);
  EXPECT_GE(w.puck_grid.cell_of[0], 0);  // back on the floor, in the grid
  EXPECT_NEAR(r.x_m, 0.4505, 1e-12);
  EXPECT_NEAR(w.puck_x[0], 0.5015, 1e-12);
  EXPECT_NEAR(w.puck_y[0], 0.45, 1e-12);
  EXPECT_EQ(r.command.motion, Motion::kReverse);
  const double x_drop = r.x_m, y_drop = r.y_m, theta_drop = r.theta_rad;

  for (int k = 1; k <= 100; ++k) {
    step(s, w);
    SCOPED_TRACE(::testing::Message() << "back-up step " << k);
    EXPECT_EQ(r.v_mps, -0.05);
    EXPECT_EQ(r.omega_radps, 0.0);
    EXPECT_NEAR(r.x_m, x_drop - 0.0005 * k, 1e-12);
    EXPECT_EQ(r.y_m, y_drop);
    EXPECT_EQ(r.theta_rad, theta_drop);
    if (k < 100) {
      EXPECT_EQ(r.backup_steps_left, 100 - k);
    }
  }
  EXPECT_EQ(r.backup_steps_left, 0);
  EXPECT_TRUE(r.backup_ended);
  // While releasing the gripper takes nothing, though the dropped puck lay 0.5 mm from the scoop centre
  // after the first back-up step.
  EXPECT_EQ(w.counters.pickups, 0);
  EXPECT_EQ(w.counters.drops, 1);
  // The back-up is over: no 101st step backwards.
  step(s, w);
  EXPECT_GE(r.v_mps, 0.0);
  EXPECT_GE(r.x_m, x_drop - 0.05 - 1e-12);
}

TEST(Step, Rule2NeedsAnotherPuckTouchingTheHeldOne) {
  // After the step the other puck is 0.552 - 0.5015 = 0.0505 m from the scoop centre, beyond 0.0375: no
  // drop, the robot keeps its puck.
  auto [s, w] = hand_made(paper_scenario(), {{0.45, 0.45, 0.0}}, {{0.0, 0.0}, {0.552, 0.45}});
  hold_puck(w, 0, 0);
  step(s, w);
  EXPECT_EQ(w.counters.drops, 0);
  EXPECT_EQ(w.robots[0].held_puck, 0);
}

struct Extremes {
  double max_wall_penetration = -1.0;  // > 0: some robot was inside a wall after a step
  double min_separation = 1e9;         // centre distance of the closest pair
};

Extremes drive_for(const Scenario& s, World& w, int steps) {
  const double R = s.robots.radius_m;
  Extremes e;
  for (int k = 0; k < steps; ++k) {
    step(s, w);
    for (std::size_t i = 0; i < w.robots.size(); ++i) {
      const Robot& a = w.robots[i];
      e.max_wall_penetration = std::max({e.max_wall_penetration, R - a.x_m, R - a.y_m,
                                         a.x_m - (s.arena.width_m - R), a.y_m - (s.arena.height_m - R)});
      for (std::size_t j = 0; j < i; ++j)
        e.min_separation = std::min(e.min_separation, std::hypot(a.x_m - w.robots[j].x_m, a.y_m - w.robots[j].y_m));
    }
  }
  return e;
}

TEST(Step, RobotDrivenIntoAWallNeverPenetratesIt) {
  // W - R = 0.9 - 0.036 = 0.864. Each start is within 0.1 m of its wall: at >= v_r the robot arrives within
  // 2 s and then pushes for the rest of the 15 s.
  struct Case {
    Pose start;
    double heading;
    double x_end, y_end;  // NaN: not pinned in that coordinate
  };
  const double nan = std::nan("");
  const double pi = std::numbers::pi;
  for (const Case& c : {Case{{0.8, 0.45, 0.0}, 0.0, 0.864, 0.45}, Case{{0.1, 0.45, pi}, pi, 0.036, 0.45},
                        Case{{0.45, 0.8, pi / 2}, pi / 2, 0.45, 0.864}, Case{{0.45, 0.1, -pi / 2}, -pi / 2, 0.45, 0.036},
                        Case{{0.8, 0.8, pi / 4}, pi / 4, 0.864, 0.864}, Case{{0.1, 0.1, -3 * pi / 4}, -3 * pi / 4, 0.036, 0.036},
                        Case{{0.5, 0.8, 0.5}, 0.5, nan, 0.864}}) {
    SCOPED_TRACE(::testing::Message() << "start (" << c.start.x_m << ", " << c.start.y_m << ") heading " << c.heading);
    auto [s, w] = hand_made(paper_scenario(), {c.start}, {});
    drive(w, 0, c.heading);
    const Extremes e = drive_for(s, w, 1500);
    EXPECT_LE(e.max_wall_penetration, 0.0);
    EXPECT_GT(w.counters.wall_contacts, 0);
    if (!std::isnan(c.x_end)) {
      EXPECT_NEAR(w.robots[0].x_m, c.x_end, 1e-9);
    }
    if (!std::isnan(c.y_end)) {
      EXPECT_NEAR(w.robots[0].y_m, c.y_end, 1e-9);
    }
  }
}

TEST(Step, TwoRobotsDrivenIntoEachOtherEndApart) {
  // Head on along y = 0.45, 0.2 m apart: they meet in the middle and push; contacts move each half the
  // penetration, so they stay symmetric about x = 0.45, touching (2 R = 0.072 apart) and never closer.
  auto [s, w] = hand_made(paper_scenario(), {{0.35, 0.45, 0.0}, {0.55, 0.45, std::numbers::pi}}, {});
  drive(w, 0, 0.0);
  drive(w, 1, std::numbers::pi);
  const Extremes e = drive_for(s, w, 1000);
  EXPECT_GE(e.min_separation, 0.072 - 1e-9);
  EXPECT_GT(w.counters.robot_contacts, 0);
  const Robot &a = w.robots[0], &b = w.robots[1];
  EXPECT_NEAR(std::hypot(a.x_m - b.x_m, a.y_m - b.y_m), 0.072, 1e-6);
  EXPECT_NEAR(0.5 * (a.x_m + b.x_m), 0.45, 1e-9);
}

TEST(Step, RobotPushedIntoAWallByAnotherEndsApartAndInside) {
  // Robot 1 is pinned at the right wall (x = 0.864) and robot 0 drives into it from behind, straight and
  // at an angle: neither may end inside the wall nor inside the other.
  for (double y0 : {0.45, 0.42, 0.48}) {
    SCOPED_TRACE(::testing::Message() << "pusher starts at y = " << y0);
    auto [s, w] = hand_made(paper_scenario(), {{0.7, y0, 0.0}, {0.82, 0.45, 0.0}}, {});
    drive(w, 0, 0.0);
    drive(w, 1, 0.0);
    const Extremes e = drive_for(s, w, 1000);
    EXPECT_LE(e.max_wall_penetration, 0.0);
    EXPECT_GE(e.min_separation, 0.072 - 1e-9);
  }
}

TEST(Step, ThreeRobotsInACornerEndApartAndInside) {
  const double pi = std::numbers::pi;
  auto [s, w] = hand_made(paper_scenario(), {{0.7, 0.7, pi / 4}, {0.8, 0.72, pi / 4}, {0.72, 0.8, pi / 4}}, {});
  for (int i = 0; i < 3; ++i) drive(w, i, pi / 4);
  const Extremes e = drive_for(s, w, 1000);
  EXPECT_LE(e.max_wall_penetration, 0.0);
  EXPECT_GE(e.min_separation, 0.072 - 1e-9);
}

TEST(Step, TimeAndStepCountAdvance) {
  auto [s, w] = hand_made(paper_scenario(), {{0.45, 0.45, 0.0}}, {});
  for (int k = 0; k < 250; ++k) step(s, w);
  EXPECT_EQ(w.step, 250);
  EXPECT_DOUBLE_EQ(w.time_s, 2.5);
}

}  // namespace
}  // namespace stigmergy
