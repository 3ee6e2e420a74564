#include "stigmergy/invariants.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace stigmergy {

std::string check_invariants(const Scenario& s, const World& w) {
  constexpr double kSlack = 1e-9;  // contacts resolve penetration to rounding, not beyond
  const double R = s.robots.radius_m;
  const auto n = static_cast<int>(w.puck_x.size());
  const auto m = static_cast<int>(w.robots.size());
  if (n != s.pucks.count || w.puck_y.size() != w.puck_x.size() || w.puck_holder.size() != w.puck_x.size())
    return fmt::format("step {}: {} pucks in the world, the scenario has {}", w.step, n, s.pucks.count);
  int floor_count = 0;
  for (int p = 0; p < n; ++p) {
    if (!std::isfinite(w.puck_x[p]) || !std::isfinite(w.puck_y[p]))
      return fmt::format("step {}: puck {} at ({}, {})", w.step, p, w.puck_x[p], w.puck_y[p]);
    const int h = w.puck_holder[p];
    const int slot = p < static_cast<int>(w.puck_rows.slot_of.size()) ? w.puck_rows.slot_of[p] : -2;
    if (h == kFloor) {
      ++floor_count;
      if (w.puck_grid.cell_of[p] < 0) return fmt::format("step {}: floor puck {} missing from the grid", w.step, p);
      if (slot < 0 || w.puck_rows.puck[slot] != p || w.puck_rows.x[slot] != w.puck_x[p] ||
          w.puck_rows.y[slot] != w.puck_y[p])
        return fmt::format("step {}: floor puck {} at ({}, {}) is not filed there in the detectors' rows", w.step, p,
                           w.puck_x[p], w.puck_y[p]);
    } else if (h < 0 || h >= m || w.robots[h].held_puck != p) {
      return fmt::format("step {}: puck {} says holder {}, which holds {}", w.step, p, h,
                         h >= 0 && h < m ? w.robots[h].held_puck : -2);
    } else if (slot != -1) {
      return fmt::format("step {}: puck {} held by {} is filed in the detectors' rows", w.step, p, h);
    }
  }
  int held_count = 0;
  for (int i = 0; i < m; ++i) {
    const Robot& r = w.robots[i];
    if (!std::isfinite(r.x_m) || !std::isfinite(r.y_m) || !std::isfinite(r.theta_rad) ||
        !std::isfinite(r.v_mps) || !std::isfinite(r.omega_radps) || !std::isfinite(r.command.x0_m) ||
        !std::isfinite(r.command.y0_m) || !std::isfinite(r.command.heading_rad))
      return fmt::format("step {}: robot {} pose ({}, {}, {}) v {} omega {}", w.step, i, r.x_m, r.y_m, r.theta_rad,
                         r.v_mps, r.omega_radps);
    if (std::abs(r.cos_theta * r.cos_theta + r.sin_theta * r.sin_theta - 1.0) > 1e-12)
      return fmt::format("step {}: robot {} heading vector ({}, {}) is not a unit vector", w.step, i, r.cos_theta,
                         r.sin_theta);
    if (r.x_m < R - kSlack || r.x_m > s.arena.width_m - R + kSlack || r.y_m < R - kSlack ||
        r.y_m > s.arena.height_m - R + kSlack)
      return fmt::format("step {}: robot {} at ({}, {}) is inside a wall (radius {})", w.step, i, r.x_m, r.y_m, R);
    if (r.held_puck >= 0) {
      ++held_count;
      if (r.held_puck >= n || w.puck_holder[r.held_puck] != i)
        return fmt::format("step {}: robot {} says it holds puck {}, whose holder is {}", w.step, i, r.held_puck,
                           r.held_puck < n ? w.puck_holder[r.held_puck] : -2);
    }
  }
  // Robots apart: each pair nearer than 2 R would lie in neighbouring cells of a grid of its own (not the
  // world's, which this checks too), so the check grows with the robots, not with their square.
  CellGrid near;
  near.reset(s.arena.width_m, s.arena.height_m, std::max(2.0 * R, std::sqrt(s.arena.width_m * s.arena.height_m / m)), m);
  for (int i = 0; i < m; ++i) near.insert(i, w.robots[i].x_m, w.robots[i].y_m);
  for (int i = 0; i < m; ++i) {
    const Robot& r = w.robots[i];
    std::string overlap;
    near.for_each_near(r.x_m, r.y_m, 2.0 * R, [&](int j) {
      if (j <= i) return true;
      const double d = std::hypot(w.robots[j].x_m - r.x_m, w.robots[j].y_m - r.y_m);
      if (d < 2 * R - kSlack)
        overlap = fmt::format("step {}: robots {} and {} overlap: centres {} m apart, less than 2 R = {}", w.step,
                              std::min(i, j), std::max(i, j), d, 2 * R);
      return overlap.empty();
    });
    if (!overlap.empty()) return overlap;
  }
  if (floor_count + held_count != n)
    return fmt::format("step {}: {} on the floor + {} held != {} pucks", w.step, floor_count, held_count, n);
  return {};
}

}  // namespace stigmergy
