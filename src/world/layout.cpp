#include "world/layout.hpp"

#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "stigmergy/error.hpp"

namespace stigmergy {

namespace {
// Rejection sampling gives up after this many draws per item: far beyond what a layout that validate()
// accepts needs, and it keeps an impossible request from hanging.
constexpr int kAttemptsPerItem = 100000;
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
  const double min_d2 = 4.0 * r * r;
  for (int p = 0; p < n; ++p) {
    bool placed = false;
    for (int attempt = 0; attempt < kAttemptsPerItem && !placed; ++attempt) {
      const double px = rng.uniform(r, s.arena.width_m - r);
      const double py = rng.uniform(r, s.arena.height_m - r);
      placed = true;
      for (int q = 0; q < p && placed; ++q) {
        const double dx = px - x[q], dy = py - y[q];
        placed = dx * dx + dy * dy >= min_d2;
      }
      if (placed) {
        x[p] = px;
        y[p] = py;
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
  for (int i = 0; i < m; ++i) {
    bool placed = false;
    for (int attempt = 0; attempt < kAttemptsPerItem && !placed; ++attempt) {
      Pose p;
      p.x_m = rng.uniform(R, s.arena.width_m - R);
      p.y_m = rng.uniform(R, s.arena.height_m - R);
      p.theta_rad = rng.uniform(-std::numbers::pi, std::numbers::pi);
      placed = true;
      for (const Pose& q : poses) {
        const double dx = p.x_m - q.x_m, dy = p.y_m - q.y_m;
        if (dx * dx + dy * dy < 4.0 * R * R) placed = false;
      }
      if (placed) poses.push_back(p);
    }
    if (!placed)
      throw InputError(Problem{s.source, "robots.count", fmt::format("{}", m),
                               "that many robots do not fit in the arena without overlapping"});
  }
  return poses;
}

}  // namespace stigmergy
