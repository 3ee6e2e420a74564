#include "view/model/scene.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace stigmergy::view {

void build_puck_scene(const Scenario& s, const World& w, PuckScene& out) {
  out.colour = cluster_colour_index(s, w);
  out.count = count_clusters(s, w);
  out.floor.clear();
  out.stacks.clear();
  const PuckStacks stacks = puck_stacks(s, w);
  const int n = static_cast<int>(w.puck_x.size());
  if (!stacks.any) {
    for (int p = 0; p < n; ++p)
      if (w.puck_holder[p] == kFloor) out.floor.push_back({p, out.colour[p], 0});
    return;
  }
  // Each group's members in index order, groups in order of their smallest member (the snapshots' order).
  std::vector<int> size(n, 0), lift(n, 0);
  for (int p = 0; p < n; ++p)
    if (stacks.root[p] >= 0) lift[p] = size[stacks.root[p]]++;
  std::vector<int> top(n, -1);
  for (int p = 0; p < n; ++p) {
    if (stacks.root[p] < 0) continue;
    out.floor.push_back({p, out.colour[p], lift[p]});
    top[stacks.root[p]] = p;
  }
  for (int root = 0; root < n; ++root)
    if (size[root] > 1) out.stacks.push_back({top[root], size[root]});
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
