#include "stigmergy/clusters.hpp"

#include <gtest/gtest.h>

#include "test_world.hpp"

namespace stigmergy {
namespace {

using testing::hand_made_world;

TEST(Clusters, PaperStartIs49SingleClusters) {
  const Scenario s = paper_scenario();
  const World w = make_world(s, 0);
  const ClusterCount c = count_clusters(s, w);
  EXPECT_EQ(c.clusters, 49);
  EXPECT_EQ(c.largest, 1);
}

// The clusters of floor pucks at these places in the paper's arena, its one robot out of their way.
ClusterCount clusters_of(const std::vector<std::pair<double, double>>& pucks) {
  const Scenario s = paper_scenario();
  return count_clusters(s, hand_made_world(s, {{0.8, 0.8, 0}}, pucks));
}

TEST(Clusters, ChainLinksTransitivelyAtOneDiameterGap) {
  // Centres 0.06 m apart (gap = one diameter) link; 0.0601 m does not.
  const ClusterCount c = clusters_of({{0.1, 0.1}, {0.16, 0.1}, {0.22, 0.1}, {0.2801, 0.1}});
  EXPECT_EQ(c.clusters, 2);
  EXPECT_EQ(c.largest, 3);
}

TEST(Clusters, StackCountsEveryPuck) {
  const ClusterCount c = clusters_of({{0.3, 0.3}, {0.3, 0.3}, {0.3, 0.3}, {0.6, 0.6}});
  EXPECT_EQ(c.clusters, 2);
  EXPECT_EQ(c.largest, 3);
}

TEST(Clusters, HeldPuckIsAClusterOfItsOwn) {
  const Scenario s = paper_scenario();
  World w = hand_made_world(s, {{0.8, 0.8, 0}}, {{0.3, 0.3}, {0.31, 0.3}});
  w.puck_grid.remove(1);
  w.puck_holder[1] = 0;
  w.robots[0].held_puck = 1;
  const ClusterCount c = count_clusters(s, w);
  EXPECT_EQ(c.clusters, 2);
  EXPECT_EQ(c.largest, 1);
}

}  // namespace
}  // namespace stigmergy
