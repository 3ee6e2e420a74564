// The world: all mutable state of one run (poses, pucks, grippers, generators, counters).
// The scenario stays const; every simulation function is (const Scenario&, World&) or reads a const World.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include "stigmergy/controller.hpp"
#include "stigmergy/rng.hpp"
#include "stigmergy/scenario.hpp"

namespace stigmergy {

inline constexpr int kFloor = -1;  // puck holder value: on the floor

// A uniform grid of cells over the arena, holding items in intrusive singly linked lists, so that inserting,
// removing and querying never allocate (no allocation inside step()).
struct CellGrid {
  double cell_m = 1.0;
  double inv_cell = 1.0;
  int cols = 1, rows = 1;
  std::vector<int> head;  // per cell: first item or -1
  std::vector<int> next;  // per item: next item in its cell or -1
  std::vector<int> cell_of;  // per item: its cell or -1 when absent
  // Counts insert(), clear() and reset() calls, never goes back: a cached "no item near here" holds only
  // while it is unchanged.
  std::uint64_t insertions = 0;

  void reset(double width_m, double height_m, double cell_m, int items);
  int column(double x_m) const { return clamp_index(static_cast<int>(x_m * inv_cell), cols); }
  int row(double y_m) const { return clamp_index(static_cast<int>(y_m * inv_cell), rows); }
  // Points on or beyond the arena's edge go to the border cells.
  int cell_index(double x_m, double y_m) const { return row(y_m) * cols + column(x_m); }
  void insert(int item, double x_m, double y_m);
  void remove(int item);
  // Moves an item to the cell of (x, y) if it is not there already.
  void update(int item, double x_m, double y_m);
  void clear();
  // How far from (x, y) lies every item that for_each_near(x, y, reach) does not visit: the distance to the
  // nearest inner edge of the block of cells it reads (the arena's border cells reach to infinity). Up to
  // rounding: x * inv_cell carries an error near 1e-16 of a cell.
  double unvisited_distance(double x_m, double y_m, double reach_m) const {
    const int x0 = column(x_m - reach_m), x1 = column(x_m + reach_m);
    const int y0 = row(y_m - reach_m), y1 = row(y_m + reach_m);
    double d = std::numeric_limits<double>::infinity();
    if (x0 > 0) d = std::min(d, x_m - x0 * cell_m);
    if (x1 < cols - 1) d = std::min(d, (x1 + 1) * cell_m - x_m);
    if (y0 > 0) d = std::min(d, y_m - y0 * cell_m);
    if (y1 < rows - 1) d = std::min(d, (y1 + 1) * cell_m - y_m);
    return d;
  }

  // Calls f(item) for every item in the cells that overlap the square of half-side `reach` around (x, y):
  // one cell in most queries, at most four when reach is below a cell. f returns false to stop.
  template <typename F>
  void for_each_near(double x_m, double y_m, double reach_m, F&& f) const {
    const int x0 = column(x_m - reach_m), x1 = column(x_m + reach_m);
    const int y0 = row(y_m - reach_m), y1 = row(y_m + reach_m);
    for (int cy = y0; cy <= y1; ++cy)
      for (int cx = x0; cx <= x1; ++cx)
        for (int i = head[cy * cols + cx]; i >= 0; i = next[i])
          if (!f(i)) return;
  }

 private:
  // Truncation toward zero sends small negative coordinates to cell 0, as the clamp would anyway.
  static int clamp_index(int i, int n) { return i < 0 ? 0 : i >= n ? n - 1 : i; }
};

// Constants derived once from the scenario (like MuJoCo's compiled model); never changed by step().
struct Derived {
  int steps_per_decision = 10;
  int steps_per_record = 6000;
  int backup_steps = 100;                      // Rule 2's back-up, in physics steps
  double ir_reach_m = 0.108;                   // R + ir_range: sector radius from the centre
  std::array<double, kSectors> sector_lo_x{}, sector_lo_y{};  // sector edges in the robot frame
  std::array<double, kSectors> sector_hi_x{}, sector_hi_y{};
  double scoop_reach_m = 0.051;                // R + r_puck: scoop centre ahead of the robot centre
  double scoop_tolerance2 = 0.0;               // squared
  double microswitch_reach2 = 0.0;             // squared (2 r + tolerance)^2
  double cluster_distance2 = 0.0;              // squared
  double scoop_tolerance_m = 0.0075;
  double microswitch_reach_m = 0.0375;         // 2 r + tolerance
  double puck_cell_m = 0.06;                   // the widest puck query: cluster distance, microswitch, scoop
};

// How far the nearest floor puck was from a robot's scoop centre, when last measured (sense/gripper_clearance):
// while the scoop centre stays within the slack of where it was measured, and no puck has been laid on the
// floor since, Rules 1 and 2 cannot fire and their puck queries are skipped (issue 2: speed).
struct GripperClearance {
  double x_m = 0.0, y_m = 0.0;           // the scoop centre at the measurement
  double scoop_slack2 = -1.0;            // squared distance the centre may move with no puck in the scoop
  double microswitch_slack2 = -1.0;      // same for the microswitch; negative: check at every step
  std::uint64_t puck_insertions = 0;     // puck_grid.insertions at the measurement
};

// The contacts' shortcut (issue 2: speed): where the robot stood after the last contacts stage, and how much
// nearer than then any other robot may come before the two could touch; negative: search at the next step.
struct ContactClearance {
  double x_m = 0.0, y_m = 0.0;
  double slack_m = -1.0;
};

// One robot's state. The hot pose fields come first; the per-robot controller and generator follow.
struct Robot {
  double x_m = 0.0, y_m = 0.0, theta_rad = 0.0;
  double cos_theta = 1.0, sin_theta = 0.0;  // of theta_rad, kept in step with it
  double v_mps = 0.0, omega_radps = 0.0;    // the last applied command (after wheel saturation)
  int held_puck = -1;
  int backup_steps_left = 0;  // Rule 2: physics steps of the back-up still to go
  bool backup_ended = false;
  GripperClearance gripper_clearance;
  ContactClearance contact_clearance;
  Command command;
  Readings readings;
  ControllerPtr controller;  // copies by clone(): a World copies whole
  Rng rng;
};

struct Counters {
  std::int64_t pickups = 0;
  std::int64_t drops = 0;
  std::int64_t wall_contacts = 0;
  std::int64_t robot_contacts = 0;
};

struct World {
  std::int64_t step = 0;
  double time_s = 0.0;
  Derived derived;
  std::vector<Robot> robots;
  // Pucks as structure of arrays: the detectors and the cluster count sweep x and y alone.
  std::vector<double> puck_x, puck_y;
  std::vector<int> puck_holder;  // robot index or kFloor
  CellGrid puck_grid;            // floor pucks only: scoop, microswitch, clusters
  CellGrid robot_grid;           // robots: IR sensing and contacts
  Counters counters;
};

// A world at time 0: pucks laid out, robots at their poses with fresh controllers and generators derived
// from (scenario.seed, run). Throws InputError if the layout or the robots cannot be placed.
World make_world(const Scenario& scenario, std::uint64_t run = 0);

Derived derive(const Scenario& scenario);

// The scoop centre g of a robot: R + r_puck ahead of its centre (SPEC 2).
inline void gripper_point(const Derived& d, const Robot& r, double& gx, double& gy) {
  gx = r.x_m + d.scoop_reach_m * r.cos_theta;
  gy = r.y_m + d.scoop_reach_m * r.sin_theta;
}

}  // namespace stigmergy
