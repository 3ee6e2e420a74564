// Initial layouts (SPEC 1): the paper's 7 x 7 grid, seeded random puck layouts, random robot poses.
#include "world/layout.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "stigmergy/error.hpp"
#include "stigmergy/world.hpp"

namespace stigmergy {
namespace {

TEST(Layout, GridShape) {
  int cols = 0, rows = 0;
  grid_shape(49, cols, rows);
  EXPECT_EQ(cols, 7);
  EXPECT_EQ(rows, 7);
  grid_shape(50, cols, rows);  // ceil(sqrt(50)) = 8 columns, ceil(50 / 8) = 7 rows
  EXPECT_EQ(cols, 8);
  EXPECT_EQ(rows, 7);
  grid_shape(1, cols, rows);
  EXPECT_EQ(cols, 1);
  EXPECT_EQ(rows, 1);
}

TEST(Layout, PaperGridIsSevenBySevenAtPitch01125) {
  // 0.9 m / (7 + 1) = 0.1125 m: puck 7 j + i at (0.1125 (i + 1), 0.1125 (j + 1)), i, j = 0..6, from
  // (0.1125, 0.1125) to (0.7875, 0.7875), all on the floor.
  const World w = make_world(paper_scenario(), 0);
  ASSERT_EQ(w.puck_x.size(), 49u);
  for (int j = 0; j < 7; ++j) {
    for (int i = 0; i < 7; ++i) {
      const int p = 7 * j + i;
      EXPECT_NEAR(w.puck_x[p], 0.1125 * (i + 1), 1e-15) << "puck " << p;
      EXPECT_NEAR(w.puck_y[p], 0.1125 * (j + 1), 1e-15) << "puck " << p;
      EXPECT_EQ(w.puck_holder[p], kFloor);
    }
  }
  EXPECT_NEAR(w.puck_x[48], 0.7875, 1e-15);
  EXPECT_NEAR(w.puck_y[48], 0.7875, 1e-15);
}

TEST(Layout, GridDoesNotDependOnTheSeed) {
  Scenario a = paper_scenario(), b = paper_scenario();
  b.seed = 12345;
  const World wa = make_world(a, 0), wb = make_world(b, 7);
  EXPECT_EQ(wa.puck_x, wb.puck_x);
  EXPECT_EQ(wa.puck_y, wb.puck_y);
}

Scenario random_pucks(std::uint64_t seed) {
  Scenario s = paper_scenario();
  s.pucks.layout = PuckLayout::kRandom;
  s.seed = seed;
  return s;
}

TEST(Layout, RandomPucksDoNotOverlapAndStayInside) {
  for (std::uint64_t seed = 1; seed <= 50; ++seed) {
    const Scenario s = random_pucks(seed);
    const World w = make_world(s, 0);
    const double r = s.pucks.radius_m;
    for (int p = 0; p < s.pucks.count; ++p) {
      EXPECT_GE(w.puck_x[p], r);
      EXPECT_LE(w.puck_x[p], s.arena.width_m - r);
      EXPECT_GE(w.puck_y[p], r);
      EXPECT_LE(w.puck_y[p], s.arena.height_m - r);
      for (int q = 0; q < p; ++q)
        EXPECT_GE(std::hypot(w.puck_x[p] - w.puck_x[q], w.puck_y[p] - w.puck_y[q]), 2 * r)
            << "seed " << seed << " pucks " << q << ", " << p;
    }
  }
}

TEST(Layout, RandomPucksAreSeeded) {
  const World a = make_world(random_pucks(3), 0), b = make_world(random_pucks(3), 0);
  EXPECT_EQ(a.puck_x, b.puck_x);
  EXPECT_EQ(a.puck_y, b.puck_y);
  const World c = make_world(random_pucks(4), 0), d = make_world(random_pucks(3), 1);
  EXPECT_NE(a.puck_x, c.puck_x);  // another seed
  EXPECT_NE(a.puck_x, d.puck_x);  // another run of the same seed
}

TEST(Layout, RandomPucksThatCannotFitThrow) {
  // 20 pucks of radius 0.015 in a 0.1 x 0.1 m box: non-overlapping discs inside it cover at most its area,
  // so at most 0.01 / (pi 0.015^2) = 14 fit; placement must give up and say which key is at fault.
  Scenario s = random_pucks(1);
  s.arena = {0.1, 0.1};
  s.pucks.count = 20;
  Rng rng(1);
  std::vector<double> x(20), y(20);
  try {
    lay_out_pucks(s, rng, x, y);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    ASSERT_EQ(e.problems().size(), 1u);
    EXPECT_EQ(e.problems()[0].key, "pucks.count");
    EXPECT_EQ(e.problems()[0].value, "20");
  }
}

TEST(Layout, RandomRobotPosesOverlapNothing) {
  // Clear of the walls by R and of each other by 2 R (robots may stand on pucks); headings in [-pi, pi).
  Scenario s = paper_scenario();
  s.robots.count = 20;
  const double R = s.robots.radius_m;
  for (std::uint64_t seed = 1; seed <= 50; ++seed) {
    Rng rng(seed);
    const std::vector<Pose> poses = random_robot_poses(s, rng);
    ASSERT_EQ(poses.size(), 20u);
    for (std::size_t i = 0; i < poses.size(); ++i) {
      EXPECT_GE(poses[i].x_m, R);
      EXPECT_LE(poses[i].x_m, s.arena.width_m - R);
      EXPECT_GE(poses[i].y_m, R);
      EXPECT_LE(poses[i].y_m, s.arena.height_m - R);
      EXPECT_GE(poses[i].theta_rad, -std::numbers::pi);
      EXPECT_LT(poses[i].theta_rad, std::numbers::pi);
      for (std::size_t j = 0; j < i; ++j)
        EXPECT_GE(std::hypot(poses[i].x_m - poses[j].x_m, poses[i].y_m - poses[j].y_m), 2 * R)
            << "seed " << seed << " robots " << j << ", " << i;
    }
  }
}

TEST(Layout, RandomRobotPosesAreSeededAndWorldsUseThem) {
  Scenario s = paper_scenario();
  s.seed = 9;
  const World a = make_world(s, 2), b = make_world(s, 2), c = make_world(s, 3);
  for (int i = 0; i < s.robots.count; ++i) {
    EXPECT_EQ(a.robots[i].x_m, b.robots[i].x_m);
    EXPECT_EQ(a.robots[i].y_m, b.robots[i].y_m);
    EXPECT_EQ(a.robots[i].theta_rad, b.robots[i].theta_rad);
  }
  EXPECT_NE(a.robots[0].x_m, c.robots[0].x_m);
}

TEST(Layout, GivenPosesAreUsedAsTheyAre) {
  Scenario s = paper_scenario();
  s.robots.initial_poses = {{0.2, 0.3, 0.5}, {0.7, 0.6, -1.0}};
  const World w = make_world(s, 0);
  EXPECT_EQ(w.robots[0].x_m, 0.2);
  EXPECT_EQ(w.robots[0].y_m, 0.3);
  EXPECT_EQ(w.robots[0].theta_rad, 0.5);
  EXPECT_EQ(w.robots[1].x_m, 0.7);
  EXPECT_EQ(w.robots[1].theta_rad, -1.0);
  EXPECT_NEAR(w.robots[1].cos_theta, std::cos(-1.0), 1e-15);
}

}  // namespace
}  // namespace stigmergy
