// Puck-concentration detectors, eq. 1 of the paper: D_i = N_i / n, N_i the floor pucks whose centre's
// bearing lies in sector i at any distance, n all pucks (held ones included). SPEC 2.
#include <array>
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "stigmergy/sensors.hpp"
#include "test_world.hpp"

namespace stigmergy {
namespace {

using testing::hand_made;
using testing::hold_puck;

using Counts = std::array<int, kSectors>;

constexpr double kDeg = std::numbers::pi / 180.0;

// D_i * n back to whole counts, checking that every D_i is a whole multiple of 1/n.
Counts counts(const std::array<double, kSectors>& D, int n) {
  Counts c{};
  for (int k = 0; k < kSectors; ++k) {
    c[k] = static_cast<int>(std::lround(D[k] * n));
    EXPECT_DOUBLE_EQ(D[k], static_cast<double>(c[k]) / n) << "sector S" << k + 1;
  }
  return c;
}

TEST(ConcentrationDetectors, OnePuckPerSectorFarAwayAndTwoBehind) {
  // Robot at the centre heading +x. Bearings: (0.45, 0.85) +90 S1; (0.8, 0.8) +45 S2; (0.85, 0.45) 0 S3;
  // (0.8, 0.1) -45 S4; (0.45, 0.05) -90 S5; (0.05, 0.45) 180 and (0.1, 0.8) 135 are behind (|bearing| >
  // 112.5). n = 7, so each sector reads 1/7 and the two behind count nowhere.
  const auto [s, w] = hand_made(paper_scenario(), {{0.45, 0.45, 0.0}},
                                {{0.45, 0.85}, {0.8, 0.8}, {0.85, 0.45}, {0.8, 0.1}, {0.45, 0.05}, {0.05, 0.45}, {0.1, 0.8}});
  const auto D = concentration_detectors(s, w, 0);
  EXPECT_EQ(counts(D, 7), (Counts{1, 1, 1, 1, 1}));
  EXPECT_DOUBLE_EQ(D[0], 1.0 / 7.0);
}

TEST(ConcentrationDetectors, TurnsWithTheRobot) {
  // The same pucks, robot heading +y (90 deg): relative bearings are world bearings - 90. (0.05, 0.45) at
  // 180 is now +90 (S1); (0.1, 0.8) at 135 is +45 (S2); (0.45, 0.85) ahead (S3); (0.8, 0.8) at -45 (S4);
  // (0.85, 0.45) at -90 (S5); (0.8, 0.1) at -135 and (0.45, 0.05) at -180 are behind.
  const auto [s, w] = hand_made(paper_scenario(), {{0.45, 0.45, 90.0 * kDeg}},
                                {{0.45, 0.85}, {0.8, 0.8}, {0.85, 0.45}, {0.8, 0.1}, {0.45, 0.05}, {0.05, 0.45}, {0.1, 0.8}});
  EXPECT_EQ(counts(concentration_detectors(s, w, 0), 7), (Counts{1, 1, 1, 1, 1}));
  // Heading -90: S1 gets +x (0.85, 0.45), S3 gets (0.45, 0.05), S5 gets (0.05, 0.45); (0.8, 0.1) at -45 world
  // is +45 relative (S2); (0.1, 0.8) at 135 world is -135 relative: behind, as is (0.45, 0.85). And (0.8,
  // 0.8) at 45 world is 135 relative: behind too, so S4 is empty.
  const auto [s2, w2] = hand_made(paper_scenario(), {{0.45, 0.45, -90.0 * kDeg}},
                                  {{0.45, 0.85}, {0.8, 0.8}, {0.85, 0.45}, {0.8, 0.1}, {0.45, 0.05}, {0.05, 0.45}, {0.1, 0.8}});
  EXPECT_EQ(counts(concentration_detectors(s2, w2, 0), 7), (Counts{1, 1, 1, 0, 1}));
}

TEST(ConcentrationDetectors, StackCountsOneByOneAtAnyDistance) {
  // Three pucks stacked far ahead (0.4 m) and one just ahead (0.06 m): S3 counts four of n = 5; the fifth
  // is right of the robot (bearing -90, S5).
  const auto [s, w] = hand_made(paper_scenario(), {{0.45, 0.45, 0.0}},
                                {{0.85, 0.45}, {0.85, 0.45}, {0.85, 0.45}, {0.51, 0.45}, {0.45, 0.2}});
  EXPECT_EQ(counts(concentration_detectors(s, w, 0), 5), (Counts{0, 0, 4, 0, 1}));
}

TEST(ConcentrationDetectors, HeldPucksDoNotCountButStayInN) {
  // Robot 0 at the centre heading +x holds puck 0 (in its gripper, ahead: S3); robot 1 far left of it at
  // (0.45, 0.8) holds puck 1 (also in robot 0's S1). Floor pucks: (0.8, 0.45) in S3 and (0.45, 0.1) in S5.
  // n stays 4: D3 = 1/4 (not 2/4), D1 = 0, D5 = 1/4.
  auto [s, w] = hand_made(paper_scenario(), {{0.45, 0.45, 0.0}, {0.45, 0.8, 0.0}},
                          {{0.0, 0.0}, {0.0, 0.0}, {0.8, 0.45}, {0.45, 0.1}});
  hold_puck(w, 0, 0);
  hold_puck(w, 1, 1);
  EXPECT_EQ(counts(concentration_detectors(s, w, 0), 4), (Counts{0, 0, 1, 0, 1}));
}

TEST(ConcentrationDetectors, PuckOnASharedEdgeCountsOnce) {
  // A puck on the bearing of each shared edge (+67.5, +22.5, -22.5, -67.5) lies, to rounding, on the edge
  // of two sectors; whichever side rounding puts it on, it must count in exactly one of them.
  const double edges[] = {67.5, 22.5, -22.5, -67.5};
  for (int e = 0; e < 4; ++e) {
    for (double heading_deg : {0.0, 30.0, -100.0}) {
      const double a = (heading_deg + edges[e]) * kDeg;
      const auto [s, w] = hand_made(paper_scenario(), {{0.45, 0.45, heading_deg * kDeg}},
                                    {{0.45 + 0.3 * std::cos(a), 0.45 + 0.3 * std::sin(a)}});
      const Counts c = counts(concentration_detectors(s, w, 0), 1);
      SCOPED_TRACE(::testing::Message() << "edge " << edges[e] << " heading " << heading_deg);
      EXPECT_EQ(c[e] + c[e + 1], 1);  // edge e is shared by sectors e and e + 1
      EXPECT_EQ(c[0] + c[1] + c[2] + c[3] + c[4], 1);
    }
  }
}

TEST(ConcentrationDetectors, PuckExactlyOnAnEdgeCountsOnce) {
  // Sectors 90 degrees wide centred at 135, 45, -45, -135 (and a fifth at 180) share an edge at bearing 0,
  // whose unit vector is (cos 0, sin 0) = (1, 0) exactly; a puck straight ahead of a robot heading +x then
  // lies on it with no rounding at all. It counts once: the sectors are half-open, [lo, hi).
  Scenario base = paper_scenario();
  base.sensors.sector_centres_deg = {135.0, 45.0, -45.0, -135.0, 180.0};
  base.sensors.sector_width_deg = 90.0;
  const auto [s, w] = hand_made(base, {{0.25, 0.45, 0.0}}, {{0.75, 0.45}});
  EXPECT_EQ(counts(concentration_detectors(s, w, 0), 1), (Counts{0, 1, 0, 0, 0}));
}

TEST(ConcentrationDetectors, PuckUnderTheRobotCountsNowhere) {
  // A puck at the robot's centre has no bearing.
  const auto [s, w] = hand_made(paper_scenario(), {{0.45, 0.45, 0.0}}, {{0.45, 0.45}, {0.8, 0.45}});
  EXPECT_EQ(counts(concentration_detectors(s, w, 0), 2), (Counts{0, 0, 1, 0, 0}));
}

}  // namespace
}  // namespace stigmergy
