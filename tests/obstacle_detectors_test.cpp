// IR obstacle detectors (paper section 2, SPEC 2) against hand-worked geometry.
// Sectors S1..S5 are centred at +90, +45, 0, -45, -90 degrees from the heading, 45 degrees wide, and reach
// rho = R + ir_range = 0.036 + 0.072 = 0.108 m from the robot's centre.
#include <array>
#include <cmath>
#include <numbers>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "stigmergy/sensors.hpp"
#include "test_world.hpp"

namespace stigmergy {
namespace {

using testing::hand_made;

using Seen = std::array<bool, kSectors>;

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr std::array<double, kSectors> kCentresDeg{90.0, 45.0, 0.0, -45.0, -90.0};

Seen only(std::initializer_list<int> sectors) {
  Seen s{};
  for (int k : sectors) s[k] = true;
  return s;
}

// A robot `gap_m` from one wall, half-way along it, heading `heading_deg`; the wall's outward normal points
// at `wall_deg` (0 right, 90 top, 180 left, -90 bottom).
Seen seen_near_wall(double wall_deg, double gap_m, double heading_deg) {
  const Scenario base = paper_scenario();
  const double W = base.arena.width_m, H = base.arena.height_m;
  double x = W / 2, y = H / 2;
  if (wall_deg == 0.0) x = W - gap_m;
  if (wall_deg == 90.0) y = H - gap_m;
  if (wall_deg == 180.0) x = gap_m;
  if (wall_deg == -90.0) y = gap_m;
  const auto [s, w] = hand_made(base, {{x, y, heading_deg * kDeg}}, {});
  return obstacle_detectors(s, w, 0);
}

TEST(ObstacleDetectors, WallInEachSectorJustInsideAndJustOutsideReach) {
  // Heading = wall normal - sector centre puts the wall's nearest point on sector k's axis. The sector then
  // touches the wall when gap <= rho = 0.108; the neighbours reach only rho cos 22.5 deg = 0.0998 m along
  // the normal, so at gap 0.1075 sector k alone sees the wall, and at 0.1085 no sector does.
  for (double wall : {0.0, 90.0, 180.0, -90.0}) {
    for (int k = 0; k < kSectors; ++k) {
      SCOPED_TRACE(fmt::format("wall normal {} deg, sector S{}", wall, k + 1));
      const double heading = wall - kCentresDeg[k];
      EXPECT_EQ(seen_near_wall(wall, 0.1075, heading), only({k}));
      EXPECT_EQ(seen_near_wall(wall, 0.1085, heading), only({}));
    }
  }
}

TEST(ObstacleDetectors, WallAheadAtShrinkingGaps) {
  // Facing the right wall: S3 reaches 0.108 along the normal, S2 and S4 0.108 cos 22.5 = 0.09978, and S1
  // and S5 0.108 cos 67.5 = 0.04133. Touching (gap R = 0.036) all five see it: the 141-degree arc of SPEC 3.
  EXPECT_EQ(seen_near_wall(0.0, 0.1, 0.0), only({2}));
  EXPECT_EQ(seen_near_wall(0.0, 0.0995, 0.0), only({1, 2, 3}));
  EXPECT_EQ(seen_near_wall(0.0, 0.0415, 0.0), only({1, 2, 3}));
  EXPECT_EQ(seen_near_wall(0.0, 0.041, 0.0), only({0, 1, 2, 3, 4}));
  EXPECT_EQ(seen_near_wall(0.0, 0.036, 0.0), only({0, 1, 2, 3, 4}));
}

TEST(ObstacleDetectors, WallBehind) {
  // Back to the right wall: S1 and S5 span 67.5..112.5 deg off the heading, so their far edges point
  // 67.5 deg off the wall's normal and reach 0.108 cos 67.5 = 0.0413 m towards it: touching (gap R = 0.036)
  // they see it; at gap 0.042 nothing does. S2..S4 point away from it.
  EXPECT_EQ(seen_near_wall(0.0, 0.036, 180.0), only({0, 4}));
  EXPECT_EQ(seen_near_wall(0.0, 0.042, 180.0), only({}));
}

// Robot 0 at the arena's centre heading 30 degrees (no wall within reach: 0.45 > 0.108), robot 1 with its
// centre at `range_m` on the bearing `bearing_deg` from robot 0's heading.
Seen seen_robot(double bearing_deg, double range_m) {
  const Scenario base = paper_scenario();
  constexpr double kHeadingDeg = 30.0;
  const double a = (kHeadingDeg + bearing_deg) * kDeg;
  const auto [s, w] = hand_made(
      base, {{0.45, 0.45, kHeadingDeg * kDeg}, {0.45 + range_m * std::cos(a), 0.45 + range_m * std::sin(a), 0.0}},
      {});
  return obstacle_detectors(s, w, 0);
}

TEST(ObstacleDetectors, RobotInEachSectorAtTheEdgeOfReach) {
  // A disc of radius R = 0.036 on a sector's axis touches the sector's arc when its centre is within
  // rho + R = 0.144 m. It stays clear of the neighbours: from (0.1435, 0) the nearest point of a neighbour
  // is its edge's end (0.108 cos 22.5, 0.108 sin 22.5) = (0.0998, 0.0413), 0.060 m away > R.
  for (int k = 0; k < kSectors; ++k) {
    SCOPED_TRACE(fmt::format("sector S{}", k + 1));
    EXPECT_EQ(seen_robot(kCentresDeg[k], 0.1435), only({k}));
    EXPECT_EQ(seen_robot(kCentresDeg[k], 0.1445), only({}));
  }
  // Nearer, at 0.08 m on a sector's axis, the disc crosses both of that sector's edges (0.08 sin 22.5 =
  // 0.031 < R), so the neighbours see it too; S1 and S5 have a neighbour on one side only.
  EXPECT_EQ(seen_robot(90.0, 0.08), only({0, 1}));
  EXPECT_EQ(seen_robot(45.0, 0.08), only({0, 1, 2}));
  EXPECT_EQ(seen_robot(0.0, 0.08), only({1, 2, 3}));
  EXPECT_EQ(seen_robot(-45.0, 0.08), only({2, 3, 4}));
  EXPECT_EQ(seen_robot(-90.0, 0.08), only({3, 4}));
}

TEST(ObstacleDetectors, RobotStraddlingASectorBoundaryIsSeenByBoth) {
  // On the S2/S3 edge (+22.5 deg) at 0.08 m: inside both. The next edges are 45 deg away, at a distance of
  // 0.08 sin 45 = 0.057 > R from its centre, so S1 and S4 stay clear.
  EXPECT_EQ(seen_robot(22.5, 0.08), only({1, 2}));
  // On the S4/S5 edge (-67.5 deg) at 0.14 m: 0.14 - 0.108 = 0.032 < R from both arcs.
  EXPECT_EQ(seen_robot(-67.5, 0.14), only({3, 4}));
}

TEST(ObstacleDetectors, RobotBehind) {
  // Bearing 180 at 0.08: 67.5 deg from the S1 and S5 edges (+-112.5), 0.08 sin 67.5 = 0.074 > R: unseen.
  EXPECT_EQ(seen_robot(180.0, 0.08), only({}));
  // Bearing 135 at 0.08: its centre is behind, but 0.08 sin 22.5 = 0.031 < R from S1's edge: S1 sees its rim.
  EXPECT_EQ(seen_robot(135.0, 0.08), only({0}));
  // Bearing 160: 0.08 sin 47.5 = 0.059 > R.
  EXPECT_EQ(seen_robot(160.0, 0.08), only({}));
}

TEST(ObstacleDetectors, PucksAreNeverObstacles) {
  // Pucks in every sector, close and at the rim of reach, and one under the robot: nothing is seen.
  const Scenario base = paper_scenario();
  std::vector<std::pair<double, double>> pucks{{0.45, 0.45}};
  for (double deg : kCentresDeg)
    for (double r : {0.04, 0.07, 0.1})
      pucks.emplace_back(0.45 + r * std::cos(deg * kDeg), 0.45 + r * std::sin(deg * kDeg));
  const auto [s, w] = hand_made(base, {{0.45, 0.45, 0.0}}, pucks);
  EXPECT_EQ(obstacle_detectors(s, w, 0), only({}));
}

TEST(ObstacleDetectors, EachRobotSeesTheOther) {
  // Two robots 0.1 m apart, facing each other: each has the other's centre dead ahead, and the S3 edges
  // (+-22.5 deg) pass 0.1 sin 22.5 = 0.038 m > R from it, so S3 alone sees it; each sees only the other.
  const Scenario base = paper_scenario();
  const auto [s, w] = hand_made(base, {{0.4, 0.45, 0.0}, {0.5, 0.45, std::numbers::pi}}, {});
  EXPECT_EQ(obstacle_detectors(s, w, 0), only({2}));
  EXPECT_EQ(obstacle_detectors(s, w, 1), only({2}));
}

}  // namespace
}  // namespace stigmergy
