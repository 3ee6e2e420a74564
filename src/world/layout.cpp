#include "world/layout.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "stigmergy/error.hpp"
#include "stigmergy/world.hpp"

namespace stigmergy {

namespace {
// Rejection sampling gives up after this many draws per item: far beyond what a layout that validate()
// accepts needs, and it keeps an impossible request from hanging.
constexpr int kAttemptsPerItem = 100000;

// The items placed so far, in cells at least their exclusion distance wide, so that a candidate is checked
// against the few placed in the 3 x 3 cells around it rather than against all (issue 11: 10,000 robots and
// 100,000 pucks). The same draws are accepted and rejected as by checking every placed item: any item
// nearer than `distance` lies in one of those cells.
class Placed {
 public:
  Placed(double width_m, double height_m, double distance_m, int items)
      : d2_(distance_m * distance_m), reach_(distance_m * (1.0 + 1e-9)) {
    grid_.reset(width_m, height_m, std::max(distance_m, std::sqrt(width_m * height_m / std::max(items, 1))), items);
  }
  bool clear_of_all(const std::vector<double>& x, const std::vector<double>& y, double px, double py) const {
    bool clear = true;
    grid_.for_each_near(px, py, reach_, [&](int q) {
      const double dx = px - x[q], dy = py - y[q];
      clear = dx * dx + dy * dy >= d2_;
      return clear;
    });
    return clear;
  }
  void add(int item, double px, double py) { grid_.insert(item, px, py); }

 private:
  double d2_;
  double reach_;  // a hair beyond the distance: every cell an item nearer than it can lie in is searched
  CellGrid grid_;
};
}  // namespace

void grid_shape(int n, int& cols, int& rows) {
  cols = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n))));
  if (cols < 1) cols = 1;
  rows = (n + cols - 1) / cols;
}

void lay_out_pucks(const Scenario& s, Rng& rng, std::vector<double>& x, std::vector<double>& y) {
  const int n = s.pucks.count;
  const double r = s.pucks.radius_m;
  if (s.pucks.layout == PuckLayout::kGrid) {
    int cols = 0, rows = 0;
    grid_shape(n, cols, rows);
    const double pitch_x = s.arena.width_m / (cols + 1);
    const double pitch_y = s.arena.height_m / (rows + 1);
    for (int p = 0; p < n; ++p) {
      x[p] = pitch_x * (p % cols + 1);
      y[p] = pitch_y * (p / cols + 1);
    }
    return;
  }
  Placed placed_pucks(s.arena.width_m, s.arena.height_m, 2.0 * r, n);
  for (int p = 0; p < n; ++p) {
    bool placed = false;
    for (int attempt = 0; attempt < kAttemptsPerItem && !placed; ++attempt) {
      const double px = rng.uniform(r, s.arena.width_m - r);
      const double py = rng.uniform(r, s.arena.height_m - r);
      placed = placed_pucks.clear_of_all(x, y, px, py);
      if (placed) {
        x[p] = px;
        y[p] = py;
        placed_pucks.add(p, px, py);
      }
    }
    if (!placed)
      throw InputError(Problem{s.source, "pucks.count", fmt::format("{}", n),
                               "the random layout cannot place that many non-overlapping pucks"});
  }
}

std::vector<Pose> random_robot_poses(const Scenario& s, Rng& rng) {
  const int m = s.robots.count;
  const double R = s.robots.radius_m;
  std::vector<Pose> poses;
  poses.reserve(m);
  std::vector<double> xs, ys;
  xs.reserve(m);
  ys.reserve(m);
  // The same draws as before the grid: a pose is kept when no earlier one lies nearer than 2 R
  // (dx^2 + dy^2 >= 4 R^2, as 2 R squared rounds).
  Placed placed_robots(s.arena.width_m, s.arena.height_m, 2.0 * R, m);
  for (int i = 0; i < m; ++i) {
    bool placed = false;
    for (int attempt = 0; attempt < kAttemptsPerItem && !placed; ++attempt) {
      Pose p;
      p.x_m = rng.uniform(R, s.arena.width_m - R);
      p.y_m = rng.uniform(R, s.arena.height_m - R);
      p.theta_rad = rng.uniform(-std::numbers::pi, std::numbers::pi);
      placed = placed_robots.clear_of_all(xs, ys, p.x_m, p.y_m);
      if (placed) {
        placed_robots.add(i, p.x_m, p.y_m);
        poses.push_back(p);
        xs.push_back(p.x_m);
        ys.push_back(p.y_m);
      }
    }
    if (!placed)
      throw InputError(Problem{s.source, "robots.count", fmt::format("{}", m),
                               "that many robots do not fit in the arena without overlapping"});
  }
  return poses;
}

}  // namespace stigmergy
