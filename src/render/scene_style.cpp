#include "stigmergy/scene_style.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "stigmergy/clusters.hpp"

namespace stigmergy {

std::vector<int> cluster_colour_index(const Scenario& s, const World& w) {
  const std::vector<int> label = cluster_labels(s, w);
  const int n = static_cast<int>(label.size());
  const int labels = n == 0 ? 0 : *std::max_element(label.begin(), label.end()) + 1;
  std::vector<int> size(labels, 0);
  for (int l : label) ++size[l];
  // Labels are numbered in order of first puck; the sort is stable, so ties keep that order.
  std::vector<int> order(labels);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return size[a] > size[b]; });
  std::vector<int> rank(labels, -1);
  for (int k = 0; k < labels && size[order[k]] > 1; ++k) rank[order[k]] = k;
  std::vector<int> out(n);
  for (int p = 0; p < n; ++p) out[p] = rank[label[p]];
  return out;
}

Rgb cluster_colour(int colour_index) {
  return colour_index < 0 ? kSingletonColour : kClusterColours[colour_index % std::size(kClusterColours)];
}

Rgb darker(Rgb c, double f) {
  return {static_cast<std::uint8_t>(c.r * f), static_cast<std::uint8_t>(c.g * f), static_cast<std::uint8_t>(c.b * f)};
}

Rgb puck_outline(Rgb fill) { return fill == kSingletonColour ? kSingletonOutline : darker(fill, kPuckOutlineShade); }

Rgb halo_colour(int colour_index) {
  const Rgb c = cluster_colour(colour_index);
  auto mix = [](std::uint8_t floor, std::uint8_t colour) {
    return static_cast<std::uint8_t>(std::lround((1.0 - kHaloAlpha) * floor + kHaloAlpha * colour));
  };
  return {mix(kFloorColour.r, c.r), mix(kFloorColour.g, c.g), mix(kFloorColour.b, c.b)};
}

PuckStacks puck_stacks(const Scenario& s, const World& w) {
  // Union-find, each set's root its smallest puck (the larger root joins the smaller).
  const int n = static_cast<int>(w.puck_x.size());
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  const double near = kStackFraction * s.pucks.radius_m;
  PuckStacks out;
  for (int p = 0; p < n; ++p) {
    if (w.puck_holder[p] != kFloor) continue;
    w.puck_grid.for_each_near(w.puck_x[p], w.puck_y[p], near, [&](int q) {
      if (q > p && std::hypot(w.puck_x[q] - w.puck_x[p], w.puck_y[q] - w.puck_y[p]) < near) {
        const int a = find(p), b = find(q);
        if (a != b) parent[std::max(a, b)] = std::min(a, b);
        out.any = true;
      }
      return true;
    });
  }
  out.root.resize(n);
  for (int p = 0; p < n; ++p) out.root[p] = w.puck_holder[p] == kFloor ? find(p) : -1;
  return out;
}

}  // namespace stigmergy
