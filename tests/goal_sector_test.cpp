// The artificial goal (paper sections 2-3; SPEC 2): max when holding, min non-zero when not, ties.
#include "control/goal_sector.hpp"

#include <gtest/gtest.h>

namespace stigmergy {
namespace {

using D = std::array<double, kSectors>;

double n49(int k) { return k / 49.0; }  // eq. 1 readings: counts over all 49 pucks

TEST(GoalSector, HoldingFollowsTheMaximum) {
  Rng rng(1);
  EXPECT_EQ(goal_sector(D{n49(1), n49(3), n49(9), n49(0), n49(2)}, true, kNoGoal, rng), 2);
  EXPECT_EQ(goal_sector(D{n49(20), n49(3), n49(9), n49(0), n49(2)}, true, kNoGoal, rng), 0);
}

TEST(GoalSector, NotHoldingFollowsTheMinimumNonZero) {
  Rng rng(1);
  // S4 reads 0 and is not the goal: the goal is the smallest non-zero reading, S1.
  EXPECT_EQ(goal_sector(D{n49(1), n49(3), n49(9), n49(0), n49(2)}, false, kNoGoal, rng), 0);
  EXPECT_EQ(goal_sector(D{0, 0, 0, 0, n49(5)}, false, kNoGoal, rng), 4);
  EXPECT_EQ(goal_sector(D{0, 0, 0, 0, n49(5)}, true, kNoGoal, rng), 4);
}

TEST(GoalSector, NoneWhenEveryReadingIsZero) {
  Rng rng(1);
  EXPECT_EQ(goal_sector(D{}, false, 2, rng), kNoGoal);
  EXPECT_EQ(goal_sector(D{}, true, 2, rng), kNoGoal);
  EXPECT_EQ(goal_epitope(kNoGoal), 0u);
  EXPECT_EQ(goal_epitope(0), 0b10000u);
  EXPECT_EQ(goal_epitope(4), 0b00001u);
}

TEST(GoalSector, ATieKeepsThePreviousGoalWithoutADraw) {
  Rng rng(7), untouched(7);
  const D d{n49(2), n49(5), n49(2), n49(5), n49(1)};
  EXPECT_EQ(goal_sector(d, true, 3, rng), 3);
  EXPECT_EQ(goal_sector(d, true, 1, rng), 1);
  EXPECT_EQ(goal_sector(D{n49(2), n49(5), n49(2), n49(5), n49(4)}, false, 2, rng), 2);
  EXPECT_EQ(rng.uniform(), untouched.uniform());  // no draw was made
}

TEST(GoalSector, AUniqueExtremeMakesNoDraw) {
  Rng rng(7), untouched(7);
  EXPECT_EQ(goal_sector(D{n49(2), n49(5), n49(2), n49(6), n49(1)}, true, 1, rng), 3);
  EXPECT_EQ(rng.uniform(), untouched.uniform());
}

TEST(GoalSector, OtherwiseATieIsDrawnUniformlyFromTheRobotsGenerator) {
  const D d{n49(2), n49(5), n49(2), n49(5), n49(5)};  // max tied in S2, S4, S5
  const int tied[3] = {1, 3, 4};
  Rng rng(11);
  int count[kSectors] = {};
  for (int k = 0; k < 3000; ++k) {
    Rng copy = rng;
    const int expected = tied[copy.below(3)];
    const int g = goal_sector(d, true, k % 2 ? kNoGoal : 0, rng);  // previous not among the tied
    ASSERT_EQ(g, expected);
    ++count[g];
  }
  EXPECT_EQ(count[0] + count[2], 0);
  for (int t : tied) EXPECT_NEAR(count[t], 1000, 100);
}

}  // namespace
}  // namespace stigmergy
