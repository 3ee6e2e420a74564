// IR obstacle detectors (paper section 2): walls and other robots within one robot diameter of the rim.
#include <algorithm>
#include <cmath>

#include "sense/sectors.hpp"
#include "stigmergy/sensors.hpp"

namespace stigmergy {

namespace {

// Does any point of the circular sector (apex c, radius rho, edges u1 -> u2 counter-clockwise, span below
// 180 degrees) lie on or beyond one of the four walls? The extreme of a linear function over the sector is
// at the apex, at an edge's end, or on the arc where the arc's direction is the axis direction.
bool sector_reaches_wall(double cx, double cy, double rho, double u1x, double u1y, double u2x, double u2y,
                         double width, double height) {
  double min_x = std::min({0.0, u1x, u2x}), max_x = std::max({0.0, u1x, u2x});
  double min_y = std::min({0.0, u1y, u2y}), max_y = std::max({0.0, u1y, u2y});
  if (u1y >= 0.0 && u2y <= 0.0) min_x = -1.0;  // (-1, 0) inside the sector
  if (u1y <= 0.0 && u2y >= 0.0) max_x = 1.0;   // (+1, 0)
  if (u1x <= 0.0 && u2x >= 0.0) min_y = -1.0;  // (0, -1)
  if (u1x >= 0.0 && u2x <= 0.0) max_y = 1.0;   // (0, +1)
  return cx + rho * min_x <= 0.0 || cx + rho * max_x >= width || cy + rho * min_y <= 0.0 ||
         cy + rho * max_y >= height;
}

// Squared distance from a point (relative to the apex) to the circular sector.
double distance2_to_sector(double px, double py, double rho, double u1x, double u1y, double u2x, double u2y) {
  if (cross(u1x, u1y, px, py) >= 0.0 && cross(px, py, u2x, u2y) >= 0.0) {
    const double d = std::sqrt(px * px + py * py) - rho;
    return d > 0.0 ? d * d : 0.0;
  }
  auto to_edge = [&](double ux, double uy) {
    const double t = std::clamp(px * ux + py * uy, 0.0, rho);
    const double ex = px - t * ux, ey = py - t * uy;
    return ex * ex + ey * ey;
  };
  return std::min(to_edge(u1x, u1y), to_edge(u2x, u2y));
}

}  // namespace

std::array<bool, kSectors> obstacle_detectors(const Scenario& s, const World& w, int robot) {
  const Derived& d = w.derived;
  const Robot& r = w.robots[robot];
  const SectorEdges e = sector_edges(d, r);
  const double rho = d.ir_reach_m;
  const double R2 = s.robots.radius_m * s.robots.radius_m;
  std::array<bool, kSectors> seen{};
  // Far from every wall (the common case) no sector can reach one.
  const bool near_wall = r.x_m <= rho || r.y_m <= rho || r.x_m >= s.arena.width_m - rho ||
                         r.y_m >= s.arena.height_m - rho;
  for (int k = 0; k < kSectors && near_wall; ++k)
    seen[k] = sector_reaches_wall(r.x_m, r.y_m, rho, e.lo_x[k], e.lo_y[k], e.hi_x[k], e.hi_y[k],
                                  s.arena.width_m, s.arena.height_m);

  // Other robots: only those whose disc can reach a sector, i.e. centres within rho + R.
  w.robot_grid.for_each_near(r.x_m, r.y_m, rho + s.robots.radius_m, [&](int j) {
    if (j == robot) return true;
    const double px = w.robots[j].x_m - r.x_m, py = w.robots[j].y_m - r.y_m;
    for (int k = 0; k < kSectors; ++k) {
      if (!seen[k] && distance2_to_sector(px, py, rho, e.lo_x[k], e.lo_y[k], e.hi_x[k], e.hi_y[k]) <= R2)
        seen[k] = true;
    }
    return true;
  });
  return seen;
}

}  // namespace stigmergy
