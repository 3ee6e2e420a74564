// Clusters by single linkage (Beckers et al. 1994; paper section 2): pucks separated by no more than one
// puck diameter belong together, transitively. Union-find over the puck grid's
// neighbourhoods.
#include <algorithm>
#include <cmath>
#include <numeric>

#include "stigmergy/clusters.hpp"

namespace stigmergy {

namespace {

int find(std::vector<int>& parent, int x) {
  while (parent[x] != x) {
    parent[x] = parent[parent[x]];
    x = parent[x];
  }
  return x;
}

// parent[p] = a representative of p's cluster; held pucks stay alone.
std::vector<int> link(const World& w) {
  const int n = static_cast<int>(w.puck_x.size());
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  const CellGrid& g = w.puck_grid;
  const double d2max = w.derived.cluster_distance2;
  for (int p = 0; p < n; ++p) {
    if (w.puck_holder[p] != kFloor) continue;
    g.for_each_near(w.puck_x[p], w.puck_y[p], std::sqrt(d2max), [&](int q) {
      if (q <= p) return true;
      const double dx = w.puck_x[q] - w.puck_x[p], dy = w.puck_y[q] - w.puck_y[p];
      if (dx * dx + dy * dy <= d2max) {
        const int a = find(parent, p), b = find(parent, q);
        if (a != b) parent[std::max(a, b)] = std::min(a, b);
      }
      return true;
    });
  }
  for (int p = 0; p < n; ++p) parent[p] = find(parent, p);
  return parent;
}

}  // namespace

ClusterCount count_clusters(const Scenario&, const World& w) {
  const std::vector<int> root = link(w);
  std::vector<int> size(root.size(), 0);
  for (int r : root) ++size[r];
  ClusterCount out;
  for (int s : size) {
    if (s == 0) continue;
    ++out.clusters;
    out.largest = std::max(out.largest, s);
  }
  return out;
}

std::vector<int> cluster_labels(const Scenario&, const World& w) {
  const std::vector<int> root = link(w);
  std::vector<int> label_of_root(root.size(), -1), labels(root.size());
  int next = 0;
  for (std::size_t p = 0; p < root.size(); ++p) {
    int& l = label_of_root[root[p]];
    if (l < 0) l = next++;
    labels[p] = l;
  }
  return labels;
}

}  // namespace stigmergy
