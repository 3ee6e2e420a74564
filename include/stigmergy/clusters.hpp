// Clusters: single linkage on floor pucks (Beckers et al. 1994), the per-minute record of the paper.
#pragma once

#include <vector>

#include "stigmergy/world.hpp"

namespace stigmergy {

struct ClusterCount {
  int clusters = 0;
  int largest = 0;
};

// Pucks whose centres are at most cluster_distance_m apart belong to one cluster (transitively); a held
// puck counts as a cluster of its own (SPEC 6).
ClusterCount count_clusters(const Scenario& s, const World& w);

// Cluster label of every puck (0-based, in order of first puck), for pictures and tests.
std::vector<int> cluster_labels(const Scenario& s, const World& w);

}  // namespace stigmergy
