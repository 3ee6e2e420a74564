#include "view/model/scene.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace stigmergy::view {

void build_puck_scene(const Scenario& s, const World& w, PuckScene& out) {
  out.colour = cluster_colour_index(s, w);
  out.count = count_clusters(s, w);
  out.floor.clear();
  out.stacks.clear();
  // Union-find over pucks almost on one another, as the snapshots group their stacks.
  const int n = static_cast<int>(w.puck_x.size());
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  const double near = kStackFraction * s.pucks.radius_m;
  bool any_stack = false;
  for (int p = 0; p < n; ++p) {
    if (w.puck_holder[p] != kFloor) continue;
    w.puck_grid.for_each_near(w.puck_x[p], w.puck_y[p], near, [&](int q) {
      if (q > p && std::hypot(w.puck_x[q] - w.puck_x[p], w.puck_y[q] - w.puck_y[p]) < near) {
        const int a = find(p), b = find(q);
        if (a != b) parent[std::max(a, b)] = std::min(a, b);
        any_stack = true;
      }
      return true;
    });
  }
  if (!any_stack) {
    for (int p = 0; p < n; ++p)
      if (w.puck_holder[p] == kFloor) out.floor.push_back({p, out.colour[p], 0});
    return;
  }
  // Each group's members in index order, groups in order of their smallest member (the snapshots' order).
  std::vector<int> size(n, 0), lift(n, 0);
  for (int p = 0; p < n; ++p)
    if (w.puck_holder[p] == kFloor) lift[p] = size[find(p)]++;
  std::vector<int> top(n, -1);
  for (int p = 0; p < n; ++p) {
    if (w.puck_holder[p] != kFloor) continue;
    out.floor.push_back({p, out.colour[p], lift[p]});
    top[find(p)] = p;
  }
  for (int root = 0; root < n; ++root)
    if (size[root] > 1) out.stacks.push_back({top[root], size[root]});
}

Rgb puck_colour(int colour_index) {
  return colour_index < 0 ? kSingletonColour : kClusterColours[colour_index % std::size(kClusterColours)];
}

Rgb halo_colour(int colour_index) {
  const Rgb c = puck_colour(colour_index);
  auto mix = [](std::uint8_t floor, std::uint8_t colour) {
    return static_cast<std::uint8_t>(std::lround(0.84 * floor + 0.16 * colour));
  };
  return {mix(kFloorColour.r, c.r), mix(kFloorColour.g, c.g), mix(kFloorColour.b, c.b)};
}

void ViewTransform::fit(const Scenario& s, double margin_px) {
  const double w = std::max(1.0, viewport_w - 2.0 * margin_px), h = std::max(1.0, viewport_h - 2.0 * margin_px);
  px_per_m = std::min(w / s.arena.width_m, h / s.arena.height_m);
  centre_x_m = 0.5 * s.arena.width_m;
  centre_y_m = 0.5 * s.arena.height_m;
}

void ViewTransform::zoom_at(double factor, double x_px_at, double y_px_at) {
  const double xm = x_m(x_px_at), ym = y_m(y_px_at);
  px_per_m = std::clamp(px_per_m * factor, 1e-3, 1e6);
  // Keep (xm, ym) under the cursor.
  centre_x_m += xm - x_m(x_px_at);
  centre_y_m += ym - y_m(y_px_at);
}

int robot_at(const Scenario& s, const World& w, double x_m, double y_m) {
  int best = -1;
  double best_d = s.robots.radius_m;
  w.robot_grid.for_each_near(x_m, y_m, s.robots.radius_m, [&](int i) {
    const double d = std::hypot(w.robots[i].x_m - x_m, w.robots[i].y_m - y_m);
    if (d <= best_d) {
      best_d = d;
      best = i;
    }
    return true;
  });
  return best;
}

int floor_puck_at(const World& w, double x_m, double y_m, double reach_m) {
  int best = -1;
  double best_d = std::numeric_limits<double>::infinity();
  w.puck_grid.for_each_near(x_m, y_m, reach_m, [&](int p) {
    const double d = std::hypot(w.puck_x[p] - x_m, w.puck_y[p] - y_m);
    // Ties (a stack): the highest index is its top coin.
    if (d <= reach_m && (d < best_d - 1e-12 || (std::abs(d - best_d) <= 1e-12 && p > best))) {
      best_d = d;
      best = p;
    }
    return true;
  });
  return best;
}

}  // namespace stigmergy::view
