// Puck-concentration detectors (paper eq. 1): D_i = N_i / n, each sector seeing the whole arena.
#include "sense/sectors.hpp"
#include "stigmergy/sensors.hpp"

namespace stigmergy {

std::array<double, kSectors> concentration_detectors(const Scenario& s, const World& w, int robot) {
  const Robot& r = w.robots[robot];
  const SectorEdges e = sector_edges(w.derived, r);
  std::array<int, kSectors> count{};
  const int n = s.pucks.count;
  for (int p = 0; p < n; ++p) {
    if (w.puck_holder[p] != kFloor) continue;  // carried pucks do not count (SPEC 2)
    const double px = w.puck_x[p] - r.x_m, py = w.puck_y[p] - r.y_m;
    for (int k = 0; k < kSectors; ++k) {
      // Half-open sectors [lo, hi): a puck on a shared edge counts once.
      count[k] += (cross(e.lo_x[k], e.lo_y[k], px, py) >= 0.0) & (cross(px, py, e.hi_x[k], e.hi_y[k]) > 0.0);
    }
  }
  std::array<double, kSectors> D{};
  for (int k = 0; k < kSectors; ++k) D[k] = static_cast<double>(count[k]) / n;
  return D;
}

}  // namespace stigmergy
