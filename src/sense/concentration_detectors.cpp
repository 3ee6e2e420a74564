// Puck-concentration detectors (paper eq. 1): D_i = N_i / n, each sector seeing the whole arena.
#include "sense/sectors.hpp"
#include "stigmergy/sensors.hpp"

namespace stigmergy {

std::array<double, kSectors> concentration_detectors(const Scenario& s, const World& w, int robot) {
  const Robot& r = w.robots[robot];
  const SectorEdges e = sector_edges(w.derived, r);
  const int n = s.pucks.count;
  const double* const xs = w.puck_x.data();
  const double* const ys = w.puck_y.data();
  const int* const holder = w.puck_holder.data();
  std::array<double, kSectors> D{};
  // A sector at a time over all pucks: the inner loop is branch-free over structure-of-arrays data, which
  // the compiler vectorises (issue 2: speed); the counts are those of a puck-at-a-time loop.
  for (int k = 0; k < kSectors; ++k) {
    const double lo_x = e.lo_x[k], lo_y = e.lo_y[k], hi_x = e.hi_x[k], hi_y = e.hi_y[k];
    int count = 0;
    for (int p = 0; p < n; ++p) {
      const double px = xs[p] - r.x_m, py = ys[p] - r.y_m;
      // Half-open sectors [lo, hi): a puck on a shared edge counts once. Carried pucks do not count (SPEC 2).
      count += (holder[p] == kFloor) & (cross(lo_x, lo_y, px, py) >= 0.0) & (cross(px, py, hi_x, hi_y) > 0.0);
    }
    D[k] = static_cast<double>(count) / n;
  }
  return D;
}

}  // namespace stigmergy
