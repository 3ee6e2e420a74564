// The indexed concentration detectors (issue 11) against the reference loop over every puck: exactly the
// same count in every sector, over many random worlds built to hit the hard cases: pucks on a sector's edge
// (to rounding and exactly), at the apex, under the robot, carried, stacked, in the arena's corners and on
// cell borders; robots in corners and with edges along the axes; odd sector layouts; a 100 m arena; and the
// puck rows kept up to date through thousands of pick-ups and drops, including refiling.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sense/concentration_detectors.hpp"
#include "sense/sectors.hpp"
#include "stigmergy/invariants.hpp"
#include "stigmergy/rng.hpp"
#include "stigmergy/world.hpp"

namespace stigmergy {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// Every robot's counts, both ways, each on the widest vectors the processor has and on the default ones;
// returns how many robot-sectors were compared.
int expect_same_counts(const World& w, const std::string& what) {
  int compared = 0;
  for (int i = 0; i < static_cast<int>(w.robots.size()); ++i) {
    const SectorCounts reference = concentration_counts_brute_force(w, i, Vectors::kGeneric);
    const auto where = [&] {
      return what + ", robot " + std::to_string(i) + " at (" + std::to_string(w.robots[i].x_m) + ", " +
             std::to_string(w.robots[i].y_m) + ") heading " + std::to_string(w.robots[i].theta_rad);
    };
    EXPECT_EQ(concentration_counts_brute_force(w, i, Vectors::kBest), reference) << where() << ", best vectors";
    EXPECT_EQ(concentration_counts_indexed(w, i, Vectors::kGeneric), reference) << where() << ", indexed";
    EXPECT_EQ(concentration_counts_indexed(w, i, Vectors::kBest), reference) << where() << ", indexed, best vectors";
    compared += kSectors;
  }
  return compared;
}

// A pose whose heading is a multiple of 22.5 degrees (edges along the axes or diagonals), a hair off one,
// or anything.
double random_heading(Rng& rng) {
  const double u = rng.uniform();
  if (u < 0.3) return std::remainder(22.5 * kDeg * static_cast<double>(rng.below(16)), 2.0 * std::numbers::pi);
  if (u < 0.4) return std::nextafter(22.5 * kDeg * static_cast<double>(rng.below(8)), rng.coin() ? 10.0 : -10.0);
  return rng.uniform(-std::numbers::pi, std::numbers::pi);
}

struct Built {
  Scenario s;
  World w;
};

// A world of `n` pucks and `m` robots in a `width` x `height` arena, the pucks placed to hit the hard cases.
Built random_world(std::uint64_t seed, double width, double height, int n, int m) {
  Rng rng(seed);
  Built b;
  Scenario& s = b.s;
  s.arena.width_m = width;
  s.arena.height_m = height;
  s.pucks.count = n;
  s.robots.count = m;
  if (rng.uniform() < 0.25) {  // another sector layout: anywhere, overlapping, of any span
    for (double& c : s.sensors.sector_centres_deg) c = rng.uniform(-180.0, 180.0);
    const double u = rng.uniform();
    s.sensors.sector_width_deg = u < 0.1 ? 1e-7 : u < 0.2 ? 179.9999 : rng.uniform(1.0, 170.0);
  }
  const double R = s.robots.radius_m, r = s.pucks.radius_m;
  for (int i = 0; i < m; ++i) {
    Pose p;
    const double u = rng.uniform();
    if (u < 0.2) {  // in a corner
      p.x_m = rng.coin() ? R : width - R;
      p.y_m = rng.coin() ? R : height - R;
    } else {
      p.x_m = rng.uniform(R, width - R);
      p.y_m = rng.uniform(R, height - R);
    }
    p.theta_rad = random_heading(rng);
    s.robots.initial_poses.push_back(p);
  }
  b.w = make_world(s, seed);
  // Some robots exactly on a cell border of the puck rows, where the apex rows meet.
  const double border_cell = b.w.puck_rows.row_m;
  for (int i = 0; i < m; ++i) {
    Robot& robot = b.w.robots[i];
    if (rng.uniform() < 0.3) {
      const double y = border_cell * std::round(robot.y_m / border_cell);
      if (y >= R && y <= height - R) robot.y_m = y;
    }
  }
  World& w = b.w;
  const Derived& d = w.derived;
  const double cell = w.puck_rows.cell_m, row_h = w.puck_rows.row_m;
  for (int p = 0; p < n; ++p) {
    double x = rng.uniform(r, width - r), y = rng.uniform(r, height - r);
    const double u = rng.uniform();
    const Robot& robot = w.robots[rng.below(m)];
    if (u < 0.25) {  // on an edge of a robot's sector, as rounding puts c + t e
      const SectorEdges e = sector_edges(d, robot);
      const int k = static_cast<int>(rng.below(kSectors));
      const bool lo = rng.coin();
      const double ex = lo ? e.lo_x[k] : e.hi_x[k], ey = lo ? e.lo_y[k] : e.hi_y[k];
      const double t = rng.uniform() < 0.2 ? rng.uniform(0.0, 1e-9) : rng.uniform(0.0, std::hypot(width, height));
      x = robot.x_m + t * ex;
      y = robot.y_m + t * ey;
    } else if (u < 0.28) {  // where an edge's line crosses a cell border of the rows, as rounding puts it
      const SectorEdges e = sector_edges(d, robot);
      const int k = static_cast<int>(rng.below(kSectors));
      const double ex = rng.coin() ? e.lo_x[k] : e.hi_x[k], ey = rng.coin() ? e.lo_y[k] : e.hi_y[k];
      if (ey != 0.0) {
        y = row_h * std::round(rng.uniform(0.0, height) / row_h);
        x = robot.x_m + (y - robot.y_m) * (ex / ey);
      }
    } else if (u < 0.3) {  // under the robot, exactly at its centre or a hair off it
      x = robot.x_m;
      y = robot.y_m;
      for (int ulps = static_cast<int>(rng.below(4)); ulps > 0; --ulps) x = std::nextafter(x, rng.coin() ? 0.0 : 1e9);
      for (int ulps = static_cast<int>(rng.below(4)); ulps > 0; --ulps) y = std::nextafter(y, rng.coin() ? 0.0 : 1e9);
    } else if (u < 0.35) {  // in the robot's row or column exactly
      if (rng.coin()) y = robot.y_m; else x = robot.x_m;
    } else if (u < 0.45 && p > 0) {  // stacked on an earlier puck
      const int q = static_cast<int>(rng.below(p));
      x = w.puck_x[q];
      y = w.puck_y[q];
    } else if (u < 0.5) {  // in a corner of the arena
      x = rng.coin() ? r : width - r;
      y = rng.coin() ? r : height - r;
    } else if (u < 0.6) {  // on a cell border of the puck rows
      x = std::min(width - r, cell * static_cast<double>(rng.below(static_cast<std::uint64_t>(width / cell) + 1)));
      if (rng.coin()) y = std::min(height - r, row_h * static_cast<double>(rng.below(static_cast<std::uint64_t>(height / row_h) + 1)));
    }
    if (!(x >= 0.0 && x <= width && y >= 0.0 && y <= height)) {  // an edge point outside: anywhere instead
      x = rng.uniform(r, width - r);
      y = rng.uniform(r, height - r);
    }
    w.puck_x[p] = x;
    w.puck_y[p] = y;
  }
  file_floor_pucks(s, w);
  // Some pucks carried (they count nowhere).
  for (int p = 0; p < n; ++p)
    if (rng.uniform() < 0.05) {
      const int i = static_cast<int>(rng.below(m));
      if (w.robots[i].held_puck >= 0) continue;
      take_puck(w, p, i);
      w.robots[i].held_puck = p;
    }
  return b;
}

TEST(ConcentrationIndex, EqualsTheReferenceInManyRandomWorlds) {
  Rng sizes(2024);
  int compared = 0;
  for (std::uint64_t seed = 1; seed <= 300; ++seed) {
    const double side = std::array<double, 5>{0.3, 0.9, 3.0, 10.0, 40.0}[sizes.below(5)];
    const double width = side * sizes.uniform(0.5, 2.0), height = side * sizes.uniform(0.5, 2.0);
    const int n = 1 + static_cast<int>(sizes.below(seed % 10 == 0 ? 6000 : 600));
    const int m = 1 + static_cast<int>(sizes.below(6));
    const Built b = random_world(seed, std::max(width, 0.2), std::max(height, 0.2), n, m);
    compared += expect_same_counts(b.w, "seed " + std::to_string(seed));
    if (::testing::Test::HasFailure()) break;
  }
  EXPECT_GT(compared, 300 * kSectors);
}

TEST(ConcentrationIndex, EqualsTheReferenceOnA100MetreArena) {
  // 100,000 pucks in 100 m x 100 m (the validated maximum count), robots near the walls and corners too.
  const Built b = random_world(99, 100.0, 100.0, 100000, 12);
  expect_same_counts(b.w, "100 m arena");
}

TEST(ConcentrationIndex, PucksExactlyOnAnAxisAlignedEdge) {
  // Heading 0 and a sector from 0 to 45 degrees: its lo edge is (1, 0) exactly, so a puck level with the
  // robot ahead has cross = 0 exactly: it counts (closed lo) in that sector and not in the one whose hi edge
  // is the same line (open hi). Pucks on the vertical edge (heading 0, edge 90) likewise.
  Scenario s;
  s.sensors.sector_centres_deg = {22.5, -22.5, 67.5, 112.5, -90.0};
  s.sensors.sector_width_deg = 45.0;
  s.arena.width_m = s.arena.height_m = 3.0;
  s.robots.count = 1;
  s.robots.initial_poses = {{1.5, 1.5, 0.0}};
  s.pucks.count = 400;
  World w = make_world(s, 0);
  Rng rng(5);
  for (int p = 0; p < s.pucks.count; ++p) {
    const double t = rng.uniform(-1.4, 1.4);
    w.puck_x[p] = p % 2 ? 1.5 + t : 1.5;
    w.puck_y[p] = p % 2 ? 1.5 : 1.5 + t;
  }
  file_floor_pucks(s, w);
  expect_same_counts(w, "axis-aligned edges");
  const SectorCounts N = concentration_counts_indexed(w, 0);
  EXPECT_GT(N[0], 0);  // the pucks ahead on (1, 0) are in [0, 45)
}

TEST(ConcentrationIndex, StaysEqualThroughPickUpsDropsAndRefiling) {
  // The rows follow every event: pucks taken anywhere and laid down in a few piles (one row fills up and
  // is refiled), with the counts compared after every batch.
  Built b = random_world(7, 6.0, 4.0, 3000, 5);
  World& w = b.w;
  Rng rng(8);
  const int n = b.s.pucks.count;
  int refiles_seen = 0;
  for (int batch = 0; batch < 60; ++batch) {
    for (int e = 0; e < 50; ++e) {
      const int i = static_cast<int>(rng.below(w.robots.size()));
      const int p = w.robots[i].held_puck;
      if (p < 0) {  // take a puck from anywhere
        const int q = static_cast<int>(rng.below(n));
        if (w.puck_holder[q] != kFloor) continue;
        take_puck(w, q, i);
        w.robots[i].held_puck = q;
      } else {  // lay it into one of two piles, or anywhere
        const double u = rng.uniform();
        const double x = u < 0.6 ? 1.0 + rng.uniform(0.0, 0.05) : u < 0.8 ? 5.2 : rng.uniform(0.02, 5.98);
        const double y = u < 0.6 ? 2.0 + rng.uniform(0.0, 0.05) : u < 0.8 ? 0.5 : rng.uniform(0.02, 3.98);
        const PuckRows& g = w.puck_rows;
        const int row = g.row(y);
        if (g.start(row, g.cols) == g.row_begin[row + 1]) ++refiles_seen;  // full: lay_puck refiles
        lay_puck(w, p, x, y);
        w.robots[i].held_puck = -1;
      }
    }
    // The rows hold exactly the floor pucks, each where it lies.
    int filed = 0;
    for (int p = 0; p < n; ++p) {
      const int slot = w.puck_rows.slot_of[p];
      ASSERT_EQ(slot >= 0, w.puck_holder[p] == kFloor) << "puck " << p;
      if (slot < 0) continue;
      ++filed;
      ASSERT_EQ(w.puck_rows.puck[slot], p);
      ASSERT_EQ(w.puck_rows.x[slot], w.puck_x[p]);
      ASSERT_EQ(w.puck_rows.y[slot], w.puck_y[p]);
    }
    EXPECT_EQ(w.puck_rows.rows_below[w.puck_rows.rows], filed);
    // The robots turn and move between batches.
    for (Robot& r : w.robots) {
      r.theta_rad = random_heading(rng);
      r.cos_theta = std::cos(r.theta_rad);
      r.sin_theta = std::sin(r.theta_rad);
      r.x_m = rng.uniform(0.04, 5.96);
      r.y_m = rng.uniform(0.04, 3.96);
    }
    expect_same_counts(w, "batch " + std::to_string(batch));
    if (::testing::Test::HasFailure()) return;
  }
  EXPECT_GT(refiles_seen, 0) << "the test must make a row overflow";
}

}  // namespace
}  // namespace stigmergy
