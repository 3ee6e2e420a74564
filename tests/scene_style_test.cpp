// The scene style (stigmergy/scene_style.hpp), hand-worked: cluster colours and their outlines and halos, and
// the stacks both pictures draw. That the viewer and the snapshots show its colours is
// ViewWindow.DrawsWithTheSnapshotsSceneStyle.
#include <cmath>
#include <iterator>

#include <gtest/gtest.h>

#include "stigmergy/scene_style.hpp"
#include "test_world.hpp"

namespace stigmergy {
namespace {

TEST(SceneStyle, ClusterColoursOutlinesAndHalos) {
  EXPECT_EQ(cluster_colour(-1), kSingletonColour);
  EXPECT_EQ(cluster_colour(0), kClusterColours[0]);
  const int n = static_cast<int>(std::size(kClusterColours));
  EXPECT_EQ(cluster_colour(n + 2), kClusterColours[2]);  // the palette repeats
  EXPECT_EQ(puck_outline(kSingletonColour), kSingletonOutline);
  EXPECT_EQ(puck_outline(kClusterColours[0]), (Rgb{19, 73, 111}));  // 31, 119, 180 at 0.62, truncated
  EXPECT_EQ(darker(Rgb{100, 200, 10}, 0.5), (Rgb{50, 100, 5}));
  // 16% of the colour over the floor: 0.84 * 245 + 0.16 * 31 = 210.76, and so on.
  EXPECT_EQ(halo_colour(0), (Rgb{211, 224, 230}));
  EXPECT_EQ(halo_colour(-1), (Rgb{234, 233, 229}));
  EXPECT_EQ(kConcentrationLabel, darker(kConcentrationColour, 0.8));
}

TEST(SceneStyle, StacksArePucksAlmostOnOneAnother) {
  // 0 and 2 a stack (closer than half a radius), 3 joins it through 2, 1 alone, 4 held.
  const double rp = paper_scenario().pucks.radius_m;
  testing::HandMade h = testing::hand_made(paper_scenario(), {{0.2, 0.2, 0.0}},
                                           {{0.50, 0.50}, {0.70, 0.50}, {0.50 + 0.4 * rp, 0.50},
                                            {0.50 + 0.8 * rp, 0.50}, {0.0, 0.0}});
  testing::hold_puck(h.world, 0, 4);
  const PuckStacks stacks = puck_stacks(h.scenario, h.world);
  EXPECT_TRUE(stacks.any);
  EXPECT_EQ(stacks.root, (std::vector<int>{0, 1, 0, 0, -1}));
  testing::HandMade apart = testing::hand_made(paper_scenario(), {{0.2, 0.2, 0.0}}, {{0.50, 0.50}, {0.70, 0.50}});
  const PuckStacks none = puck_stacks(apart.scenario, apart.world);
  EXPECT_FALSE(none.any);
  EXPECT_EQ(none.root, (std::vector<int>{0, 1}));
}

}  // namespace
}  // namespace stigmergy
