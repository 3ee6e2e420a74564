// Puck-concentration detectors (paper eq. 1): D_i = N_i / n, each sector seeing the whole arena.
//
// N_i is the number of floor pucks p with cross(lo_i, p - c) >= 0 and cross(p - c, hi_i) > 0 (c the robot's
// centre, lo_i and hi_i the sector's edges): two half-planes whose intersection is the sector, since a
// sector spans less than 180 degrees. Counted through the puck rows (world.hpp), the same predicate decides
// every puck that lies near an edge, and a puck farther than kMargin from both edges' lines cannot be
// decided otherwise by rounding: so the counts are exactly those of the loop over every puck.
//
// The count of a sector splits by rows of cells: the rows above the apex, those below, and the one or two
// rows at the apex. Above the apex, the part of the sector in a row is bounded by the edges that point up:
// with L_e(r) the pucks of row r on the closed left of edge e's line and T(r) all pucks of row r,
//   both edges up:   L_lo(r) - L_hi(r)   (the left of hi lies inside the left of lo above the apex)
//   only lo up:      L_lo(r)
//   only hi up:      T(r) - L_hi(r)
//   neither:         0
// and the same below the apex with "down". So each edge's line is walked once through the rows on its side,
// summing L_e, and every sector shares the edges it has in common with its neighbours. A row's L_e is the
// pucks of the cells wholly left of the line's crossing (a difference of two offsets) plus the pucks of the
// cells it crosses, tested. The apex rows are counted sector by sector: cells wholly inside at once, the
// others tested.
#include "sense/concentration_detectors.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "cpu_features.hpp"
#include "sense/sectors.hpp"
#include "stigmergy/sensors.hpp"

namespace stigmergy {

namespace {

// In metres of cross product (the edges are unit vectors, so it is the distance to the line): far above the
// rounding of any cross product in an arena of up to 1000 m (1e-12), far below any puck spacing.
constexpr double kMargin = 1e-7;
// Rows whose pucks may lie nearer than this above or below the apex are counted sector by sector: in the
// others, no puck lies within kMargin of two edges' lines at once, so the nesting above holds puck by puck.
constexpr double kApexGap = 1e-6;
// Sectors narrower than this (or this close to 180 degrees), by the sine of their span, are counted sector
// by sector in every row: their edges' lines are too close for kApexGap to keep them apart.
constexpr double kMinSinSpan = 1e-4;
constexpr double kInf = std::numeric_limits<double>::infinity();

struct Box {
  double cx, cy;        // the apex
  double max_px;        // the largest |x - cx| of any filed puck
};

// Floor pucks in slots [a, b) inside sector (lo, hi): exactly the reference predicate.
[[gnu::always_inline]] inline int count_in_sector(const PuckRows& g, int a, int b, double lo_x, double lo_y,
                                                  double hi_x, double hi_y, double cx, double cy) {
  const double* const xs = g.x.data();
  const double* const ys = g.y.data();
  std::int64_t n = 0;
#pragma omp simd reduction(+ : n)
  for (int q = a; q < b; ++q) {
    const double px = xs[q] - cx, py = ys[q] - cy;
    n += static_cast<int>(cross(lo_x, lo_y, px, py) >= 0.0) & static_cast<int>(cross(px, py, hi_x, hi_y) > 0.0);
  }
  return static_cast<int>(n);
}

double row_bottom(const PuckRows& g, int r) { return g.row_edge[r]; }
double row_top(const PuckRows& g, int r) { return g.row_edge[r + 1]; }
int pucks_in_rows(const PuckRows& g, int first, int last) {  // rows first..last, inclusive
  return first > last ? 0 : g.rows_below[last + 1] - g.rows_below[first];
}

// The rows' tests, a block at a time: a row's pucks are mostly not in the cache, and the loop that tests them
// ends where its data says, so the processor seldom runs ahead into the next row's loads by itself. The
// block's slot ranges are found first and their first lines fetched, so that the rows' misses overlap.
constexpr int kRowBlock = 16;
struct RowRange {
  int first_slot, end_slot, row;
};

template <bool kUp>
[[gnu::always_inline]] inline int test_rows(const PuckRows& g, const RowRange* ranges, int count, double ux,
                                            double uy, double cx, double cy) {
  const double* const xs = g.x.data();
  const double* const ys = g.y.data();
  int sum = 0;
  for (int j = 0; j < count; ++j) {
    const int first_slot = ranges[j].first_slot, end_slot = ranges[j].end_slot, r = ranges[j].row;
    // Every puck of the cells that [xa, xb] touches is tested: a counted loop without a data-dependent exit,
    // which the compiler vectorises, is faster than finding the range's ends puck by puck (issue 11).
    std::int64_t left = 0;  // 64 bits wide like the doubles, so that the tests and the count share vectors
#pragma omp simd reduction(+ : left)
    for (int q = first_slot; q < end_slot; ++q) left += cross(ux, uy, xs[q] - cx, ys[q] - cy) >= 0.0 ? 1 : 0;
    // Up, the closed left is the side of smaller x: the pucks before the tested ones; down, those after.
    // The row's ends from the short per-row arrays, which stay in cache, rather than from its cells.
    const int row_first = g.row_begin[r];
    sum += static_cast<int>(left) +
           (kUp ? first_slot - row_first : row_first + (g.rows_below[r + 1] - g.rows_below[r]) - end_slot);
  }
  return sum;
}

// The sum over the rows on u's side of the apex zone (above zone_top if u points up, below zone_bottom if it
// points down) of the floor pucks on the closed left of the line through the apex along u.
//
// In row r the line runs from x = cx + k dy to cx + k dy' over the row's height (dy, dy' its bottom and top
// relative to the apex). A puck left of that range by mu lies on the line's left by at least kMargin if u
// points up (on its right if u points down), a puck right of it by mu on the other side, so the reference
// predicate agrees with its side. The row is sorted by x in column order: the pucks of the cells before the
// range's first cell are counted by their number, those of the cells after its last likewise, and every puck
// of the cells it touches is tested. Going away from the apex the line moves towards u_x: once past the box
// it stays past it.
template <bool kUp>
[[gnu::always_inline]] inline int walk_rows(const PuckRows& g, const Box& b, double ux, double uy, int first) {
  const double k = ux / uy, mu = kMargin / std::abs(uy);
  const double inv = g.inv_cell, last_col = g.cols - 1.0;
  const double x_left = b.cx - mu, x_right = b.cx + mu, cx = b.cx, cy = b.cy;
  const double x_lo = g.x_lo_m, x_hi = g.x_hi_m;
  const int cols = g.cols, stride = cols + 1;
  const int* const cells = g.cell_start.data();
  const double* const edge = g.row_edge.data();
  const double* const xs = g.x.data();
  const double* const ys = g.y.data();
  double t_near = k * (edge[kUp ? first : first + 1] - cy);
  int sum = 0;
  RowRange ranges[kRowBlock];
  int count = 0;
  for (int r = first; kUp ? r < g.rows : r >= 0; r += kUp ? 1 : -1) {
    const double t_far = k * (edge[kUp ? r + 1 : r] - cy);
    const double xa = x_left + std::min(t_near, t_far), xb = x_right + std::max(t_near, t_far);
    t_near = t_far;
    const int* const row = cells + static_cast<std::ptrdiff_t>(r) * stride;
    if (xa > x_hi) [[unlikely]] {  // the whole row lies left of the line
      if (ux > 0.0) {  // and so do all farther rows
        sum += kUp ? pucks_in_rows(g, r, g.rows - 1) : 0;
        break;
      }
      if (kUp) sum += row[cols] - row[0];
      continue;
    }
    if (xb < x_lo) [[unlikely]] {  // the whole row lies right of the line
      if (ux < 0.0) {
        sum += kUp ? 0 : pucks_in_rows(g, 0, r);
        break;
      }
      if (!kUp) sum += row[cols] - row[0];
      continue;
    }
    const int first_slot = row[static_cast<int>(std::min(std::max(xa * inv, 0.0), last_col))];
    const int end_slot = row[static_cast<int>(std::min(std::max(xb * inv, 0.0), last_col)) + 1];
    __builtin_prefetch(xs + first_slot);
    __builtin_prefetch(ys + first_slot);
    ranges[count++] = {first_slot, end_slot, r};
    if (count == kRowBlock) {
      sum += test_rows<kUp>(g, ranges, count, ux, uy, cx, cy);
      count = 0;
    }
  }
  return sum + test_rows<kUp>(g, ranges, count, ux, uy, cx, cy);
}

[[gnu::always_inline]] inline int walk_edge(const PuckRows& g, const Box& b, double ux, double uy, int zone_bottom,
                                            int zone_top) {
  const bool up = uy > 0.0;
  const int first = up ? zone_top + 1 : zone_bottom - 1;
  if (first < 0 || first >= g.rows) return 0;
  // Within rounding the line is horizontal across the whole box: on the up side (p_y >= kApexGap) the sign
  // of cross(u, p) = u_x p_y - u_y p_x is that of u_x, on the down side its opposite.
  if (std::abs(uy) * b.max_px <= 1e-3 * kApexGap) {
    const bool all = up ? ux > 0.0 : ux < 0.0;
    return all ? (up ? pucks_in_rows(g, first, g.rows - 1) : pucks_in_rows(g, 0, first)) : 0;
  }
  return up ? walk_rows<true>(g, b, ux, uy, first) : walk_rows<false>(g, b, ux, uy, first);
}

// An x interval, absolute; empty when lo > hi.
struct Span {
  double lo = -kInf, hi = kInf;
};

// Where in row slab [dy0, dy1] (relative to the apex) a * p_y + b * p_x >= m holds for every p_y ("sure"),
// and where > -m holds for some p_y ("possible"); each an x interval, intersected into `sure` and `possible`.
[[gnu::always_inline]] inline void constrain(double a, double bx, double dy0, double dy1, const Box& box, Span& sure,
                                             Span& possible) {
  const double amin = std::min(a * dy0, a * dy1), amax = std::max(a * dy0, a * dy1);
  const double slack = std::abs(bx) * box.max_px;
  if (slack <= kMargin) {  // independent of x within the box, up to slack
    if (!(amin - slack >= kMargin)) sure = {kInf, -kInf};
    if (!(amax + slack > -kMargin)) possible = {kInf, -kInf};
    return;
  }
  const double s = box.cx + (kMargin - amin) / bx, p = box.cx + (-kMargin - amax) / bx;
  if (bx > 0.0) {
    sure.lo = std::max(sure.lo, s);
    possible.lo = std::max(possible.lo, p);
  } else {
    sure.hi = std::min(sure.hi, s);
    possible.hi = std::min(possible.hi, p);
  }
}

// The floor pucks of row r inside sector (lo, hi): the cells wholly inside counted at once, the rest tested.
[[gnu::always_inline]] inline int sector_in_row(const PuckRows& g, const Box& b, int r, double lo_x, double lo_y,
                                                double hi_x, double hi_y) {
  const double dy0 = row_bottom(g, r) - b.cy, dy1 = row_top(g, r) - b.cy;
  Span sure, possible;
  constrain(lo_x, -lo_y, dy0, dy1, b, sure, possible);  // cross(lo, p) = lo_x p_y - lo_y p_x >= 0
  constrain(-hi_x, hi_y, dy0, dy1, b, sure, possible);  // cross(p, hi) = hi_y p_x - hi_x p_y > 0
  if (possible.lo > possible.hi || possible.hi < g.x_lo_m || possible.lo > g.x_hi_m) return 0;
  const int pa = g.column(possible.lo), pb = g.column(possible.hi);
  int ia = sure.lo <= g.x_lo_m ? 0 : g.column(sure.lo) + 1;
  int ib = sure.hi >= g.x_hi_m ? g.cols - 1 : g.column(sure.hi) - 1;
  if (sure.lo > sure.hi) ia = g.cols, ib = -1;
  ia = std::max(ia, pa);
  ib = std::min(ib, pb);
  // Cells c0..c1 of the row, tested: always inlined, so that the AVX2 build has its own (issue 11).
  const auto test = [&](int c0, int c1) __attribute__((always_inline)) {
    return c0 > c1 ? 0 : count_in_sector(g, g.start(r, c0), g.start(r, c1 + 1), lo_x, lo_y, hi_x, hi_y, b.cx, b.cy);
  };
  if (ia > ib) return test(pa, pb);
  return g.start(r, ib + 1) - g.start(r, ia) + test(pa, ia - 1) + test(ib + 1, pb);
}

[[gnu::always_inline]] inline SectorCounts brute_force_counts(const World& w, int robot) {
  const Robot& r = w.robots[robot];
  const SectorEdges e = sector_edges(w.derived, r);
  const int n = static_cast<int>(w.puck_x.size());
  const double* const xs = w.puck_x.data();
  const double* const ys = w.puck_y.data();
  const int* const holder = w.puck_holder.data();
  SectorCounts N{};
  // A sector at a time over all pucks: the inner loop is branch-free over structure-of-arrays data, which
  // the compiler vectorises (issue 2: speed); the counts are those of a puck-at-a-time loop.
  for (int k = 0; k < kSectors; ++k) {
    const double lo_x = e.lo_x[k], lo_y = e.lo_y[k], hi_x = e.hi_x[k], hi_y = e.hi_y[k];
    int count = 0;
    for (int p = 0; p < n; ++p) {
      const double px = xs[p] - r.x_m, py = ys[p] - r.y_m;
      // Half-open sectors [lo, hi): a puck on a shared edge counts once. Carried pucks do not count (SPEC 2).
      count += static_cast<int>(holder[p] == kFloor) & static_cast<int>(cross(lo_x, lo_y, px, py) >= 0.0) &
               static_cast<int>(cross(px, py, hi_x, hi_y) > 0.0);
    }
    N[k] = count;
  }
  return N;
}

[[gnu::always_inline]] inline SectorCounts indexed_counts(const World& w, int robot) {
  const Robot& r = w.robots[robot];
  const Derived& d = w.derived;
  const PuckRows& g = w.puck_rows;
  const SectorEdges e = sector_edges(d, r);
  const Box b{r.x_m, r.y_m, std::max(std::abs(g.x_lo_m - r.x_m), std::abs(g.x_hi_m - r.x_m))};

  // The apex zone: the apex's row, and a neighbour whose pucks may lie within kApexGap of the apex's height.
  const int apex_row = g.row(r.y_m);
  int zone_bottom = apex_row, zone_top = apex_row;
  if (apex_row + 1 < g.rows && row_bottom(g, apex_row + 1) - r.y_m < kApexGap) zone_top = apex_row + 1;
  if (apex_row > 0 && r.y_m - row_top(g, apex_row - 1) < kApexGap) zone_bottom = apex_row - 1;
  if (d.min_sin_span < kMinSinSpan) zone_bottom = 0, zone_top = g.rows - 1;

  // Each distinct edge walked once (neighbouring sectors share theirs bit for bit: derive() finds them).
  std::array<double, 2 * kSectors> ex{}, ey{};
  std::array<int, 2 * kSectors> walked{};
  for (int j = 0; j < d.edge_count; ++j) {
    ex[j] = r.cos_theta * d.edge_x[j] - r.sin_theta * d.edge_y[j];
    ey[j] = r.sin_theta * d.edge_x[j] + r.cos_theta * d.edge_y[j];
    walked[j] = ey[j] == 0.0 ? 0 : walk_edge(g, b, ex[j], ey[j], zone_bottom, zone_top);
  }
  const int above = pucks_in_rows(g, zone_top + 1, g.rows - 1), below = pucks_in_rows(g, 0, zone_bottom - 1);
  SectorCounts N{};
  for (int k = 0; k < kSectors; ++k) {
    const int lo = d.sector_lo_edge[k], hi = d.sector_hi_edge[k];
    // The rotated edges are those of sector_edges(), the reference's, bit for bit.
    const double lo_x = e.lo_x[k], lo_y = e.lo_y[k], hi_x = e.hi_x[k], hi_y = e.hi_y[k];
    int count = 0;
    for (int row = zone_bottom; row <= zone_top; ++row) count += sector_in_row(g, b, row, lo_x, lo_y, hi_x, hi_y);
    if (lo_y > 0.0 && hi_y > 0.0) count += walked[lo] - walked[hi];
    else if (lo_y > 0.0) count += walked[lo];
    else if (hi_y > 0.0) count += above - walked[hi];
    if (lo_y < 0.0 && hi_y < 0.0) count += walked[lo] - walked[hi];
    else if (lo_y < 0.0) count += walked[lo];
    else if (hi_y < 0.0) count += below - walked[hi];
    N[k] = count;
  }
  return N;
}

// Both ways compiled twice: for any x86-64 and for AVX2 (four doubles a vector instead of two), the body
// inlined into each. Each test is an IEEE subtraction, product and comparison, exact whatever the vector
// width, and the counts are integers, so both give the same bits (ConcentrationIndex compares them). AVX2 is
// used when the processor has it: 1.5x faster at 100,000 pucks, 1.6x at the paper's 49 (BM_ConcentrationIndexed
// and BM_ConcentrationBruteForce against their Generic twins, Release).
SectorCounts brute_force_generic(const World& w, int robot) { return brute_force_counts(w, robot); }
SectorCounts indexed_generic(const World& w, int robot) { return indexed_counts(w, robot); }
STIGMERGY_TARGET("avx2") SectorCounts brute_force_avx2(const World& w, int robot) {
  return brute_force_counts(w, robot);
}
STIGMERGY_TARGET("avx2") SectorCounts indexed_avx2(const World& w, int robot) { return indexed_counts(w, robot); }

using Count = SectorCounts (*)(const World&, int);

// One way of counting, on the AVX2 build where it is asked for (kBest) and the processor has AVX2.
SectorCounts count_on(Vectors v, Count generic, Count avx2, const World& w, int robot) {
  return v == Vectors::kBest && cpu_has_avx2() ? avx2(w, robot) : generic(w, robot);
}

}  // namespace

SectorCounts concentration_counts_brute_force(const World& w, int robot, Vectors v) {
  return count_on(v, brute_force_generic, brute_force_avx2, w, robot);
}

SectorCounts concentration_counts_indexed(const World& w, int robot, Vectors v) {
  return count_on(v, indexed_generic, indexed_avx2, w, robot);
}

// Below about this many pucks the loop over every puck is the faster of the two (they are level near 100),
// and both give the same counts
// (BM_ConcentrationIndexed vs BM_ConcentrationBruteForce, Release, AVX2: 162 vs 97 ns at the paper's 49
// pucks, 177 vs 183 ns at 98, 266 vs 827 ns at 490).
constexpr std::size_t kIndexedFromPucks = 100;

std::array<double, kSectors> concentration_detectors(const Scenario& s, const World& w, int robot) {
  const SectorCounts N = w.puck_x.size() < kIndexedFromPucks ? concentration_counts_brute_force(w, robot)
                                                             : concentration_counts_indexed(w, robot);
  std::array<double, kSectors> D{};
  for (int k = 0; k < kSectors; ++k) D[k] = static_cast<double>(N[k]) / s.pucks.count;
  return D;
}

}  // namespace stigmergy
