// The five sectors S1..S5 of a robot, as unit edge vectors in the world frame (SPEC 2).
#pragma once

#include "stigmergy/world.hpp"

namespace stigmergy {

struct SectorEdges {
  std::array<double, kSectors> lo_x{}, lo_y{}, hi_x{}, hi_y{};  // clockwise and counter-clockwise edges
};

// Rotates the robot-frame edges of Derived by the robot's heading: no trigonometric call.
inline SectorEdges sector_edges(const Derived& d, const Robot& r) {
  SectorEdges e;
  for (int k = 0; k < kSectors; ++k) {
    e.lo_x[k] = r.cos_theta * d.sector_lo_x[k] - r.sin_theta * d.sector_lo_y[k];
    e.lo_y[k] = r.sin_theta * d.sector_lo_x[k] + r.cos_theta * d.sector_lo_y[k];
    e.hi_x[k] = r.cos_theta * d.sector_hi_x[k] - r.sin_theta * d.sector_hi_y[k];
    e.hi_y[k] = r.sin_theta * d.sector_hi_x[k] + r.cos_theta * d.sector_hi_y[k];
  }
  return e;
}

inline double cross(double ax, double ay, double bx, double by) { return ax * by - ay * bx; }

}  // namespace stigmergy
