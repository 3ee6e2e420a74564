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
  // Counts reset(), clear() and update() calls (wholesale changes, items moved), never goes back: a cached
  // "no item near here" holds only while it is unchanged. insert() leaves it: whoever adds an item tells the
  // caches near it (lay_puck: the gripper clearances within a puck cell of the puck laid).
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

// The floor pucks filed by rows of square cells for the concentration detectors (eq. 1, issue 11): each
// row's pucks lie in one run of slots sorted by x (so in column order), and cell_start gives where each
// cell's run begins, so that the pucks of a row left of any x are one slice, found from its cell. A
// detector then counts the pucks surely inside a sector by such slices and tests only those its edges
// pass near: its cost grows with the square root of the puck count, not with the count. The pucks move only
// when taken or laid down; an event shifts the rest of its row by one slot, and a row that outgrows its
// slack is refiled with the rest (a few times per run). Fixed capacity: nothing allocates after make_world.
struct PuckRows {
  double row_m = 1.0, inv_row = 1.0;    // row height
  double cell_m = 1.0, inv_cell = 1.0;  // cell width, a fraction of the height: cells only locate an x
  int cols = 1, rows = 1;
  // Every filed puck lies in this box: the arena, widened to any puck beyond it (the border cells reach it).
  double x_lo_m = 0.0, x_hi_m = 1.0, y_lo_m = 0.0, y_hi_m = 1.0;
  std::vector<int> row_begin;   // rows + 1: row r owns slots [row_begin[r], row_begin[r + 1])
  std::vector<int> cell_start;  // rows x (cols + 1): [r * (cols + 1) + c] = first slot of cell (r, c);
                                // [r * (cols + 1) + cols] = the end of row r's filed pucks
  std::vector<int> rows_below;  // rows + 1: floor pucks filed in rows below r
  std::vector<double> row_edge; // rows + 1: row r spans y in [row_edge[r], row_edge[r + 1]] (the border rows
                                // reach the box)
  std::vector<double> x, y;     // per slot: the puck's position (the same doubles as World::puck_x/y)
  std::vector<int> puck;        // per slot: which puck
  std::vector<int> slot_of;     // per puck: its slot, -1 when not on the floor

  int column(double x_m) const { return clamp_cell(x_m * inv_cell, cols); }
  int row(double y_m) const { return clamp_cell(y_m * inv_row, rows); }
  int start(int r, int c) const { return cell_start[static_cast<std::size_t>(r) * (cols + 1) + c]; }
  // Sizes the grid and the slots for `pucks` pucks in the arena, and files every floor puck.
  void reset(double width_m, double height_m, const std::vector<double>& puck_x, const std::vector<double>& puck_y,
             const std::vector<int>& holder);
  // Refiles every floor puck, with fresh slack in every row (capacity as sized by reset).
  void refile(const std::vector<double>& puck_x, const std::vector<double>& puck_y, const std::vector<int>& holder);
  // Files a floor puck; false when its row has no free slot (then refile()).
  bool insert(int p, double x_m, double y_m);
  void remove(int p);

 private:
  // Truncation, clamped to the border cells; NaN goes to cell 0 rather than undefined behaviour.
  static int clamp_cell(double v, int n) { return v >= 1.0 ? (v < n ? static_cast<int>(v) : n - 1) : 0; }
};

// Constants derived once from the scenario (like MuJoCo's compiled model); never changed by step().
struct Derived {
  int steps_per_decision = 10;
  int steps_per_record = 6000;
  int backup_steps = 100;                      // Rule 2's back-up, in physics steps
  double ir_reach_m = 0.108;                   // R + ir_range: sector radius from the centre
  std::array<double, kSectors> sector_lo_x{}, sector_lo_y{};  // sector edges in the robot frame
  std::array<double, kSectors> sector_hi_x{}, sector_hi_y{};
  // The distinct sector edges, bit for bit (neighbouring sectors share one: S1's lo is S2's hi), and each
  // sector's two among them: the concentration detectors walk each edge once.
  int edge_count = 0;
  std::array<double, 2 * kSectors> edge_x{}, edge_y{};
  std::array<int, kSectors> sector_lo_edge{}, sector_hi_edge{};
  double min_sin_span = 1.0;                   // the smallest |sin| of a sector's span
  double scoop_reach_m = 0.051;                // R + r_puck: scoop centre ahead of the robot centre
  double scoop_tolerance2 = 0.0;               // squared
  double microswitch_reach2 = 0.0;             // squared (2 r + tolerance)^2
  double cluster_distance2 = 0.0;              // squared
  double scoop_tolerance_m = 0.0075;
  bool mouth_capture = true;                   // Capture::kMouth (else the point window)
  double mouth_half_width_m = 0.03;
  double mouth_corner_m = 0.0591;              // |(R + r, w)|: a mouth's end from the robot's centre
  // The farthest from the scoop centre a puck can be taken in a step whose motion is within the bound the
  // gripper clearance assumes (the tolerance alone for the window): what the clearance keeps clear.
  double capture_reach_m = 0.0075;
  double max_reach_m = 1.3;                    // the arena's diagonal and a scoop reach: every floor puck
  double step_travel_m = 0.0026;               // that bound: how far the centre moves in a step
  double step_turn_chord = 0.049;              // and |(cos, sin) now - (cos, sin) then| of the heading
  double microswitch_reach_m = 0.0375;         // 2 r + tolerance
  double puck_cell_m = 0.06;                   // the widest puck query: cluster distance, microswitch, scoop
};

// How far the nearest floor puck was from a robot's scoop centre, when last measured (sense/gripper_clearance):
// while the scoop centre stays within the slack of where it was measured, and no puck has been laid on the
// floor near it since, Rules 1 and 2 cannot fire and their puck queries are skipped (issue 2: speed). A
// slack never exceeds the puck cell (the reach of the measurement), so a puck laid farther than that from
// the measured centre leaves the clearance as it is (issue 11: at 10,000 robots a puck is laid somewhere at
// almost every step).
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

// The robot's pose at the end of the last gripper stage (Capture::kMouth): a floor puck's path in the robot's
// frame runs from where this frame saw it to where the pose now sees it, and crossing the U's mouth on that
// path takes it in (sense/gripper.cpp). Pucks on the floor do not move, so the path is the robot's motion.
struct ScoopFrame {
  double x_m = 0.0, y_m = 0.0;
  double cos_theta = 1.0, sin_theta = 0.0;
};

// One robot's physical state, read and written at every physics step. Kept compact (about 200 bytes) and
// apart from the controller and its generator (RobotControl, 2.6 KB, touched only at decisions), so that the
// stages that run every step sweep a dense array: at 10,000 robots it is 2 MB instead of 28 (issue 11).
// The pose comes first, three consecutive doubles at a fixed stride of sizeof(Robot), for zero-copy views.
struct Robot {
  double x_m = 0.0, y_m = 0.0, theta_rad = 0.0;
  double cos_theta = 1.0, sin_theta = 0.0;  // of theta_rad, kept in step with it
  double v_mps = 0.0, omega_radps = 0.0;    // the last applied command (after wheel saturation)
  int held_puck = -1;
  int backup_steps_left = 0;  // Rule 2: physics steps of the back-up still to go
  bool backup_ended = false;
  GripperClearance gripper_clearance;
  ContactClearance contact_clearance;
  ScoopFrame scoop_frame;
  Command command;
};

// What only a robot's decisions touch: its controller, the generator of its random draws (habit 10:
// derived from seed, run and robot) and the readings of its last decision.
struct RobotControl {
  Readings readings;
  ControllerPtr controller;  // copies by clone(): a World copies whole
  Rng rng;
};

inline constexpr int kMaxThreads = 256;  // StepThreads (step.hpp)

// What step()'s parallel stages leave for its serial ones, robot by robot. Read in the same step and never
// after: scratch, not state (sized by make_world, so that step() never allocates).
struct StepScratch {
  std::vector<int> robot_cell;             // the robot-grid cell each robot moved into
  std::vector<std::uint8_t> overlaps;      // contacts: a robot of higher index overlaps it
  std::vector<int> scoop;                  // gripper: the floor puck that fits its scoop, or -1
  std::vector<std::uint8_t> closes;        // gripper: its microswitch closes
  std::vector<std::int64_t> recheck_step;  // gripper: the step in which a puck near its scoop was taken or laid
  std::vector<int> moved;                  // contacts: robots pushed since the robot grid was last updated
  std::vector<std::uint8_t> is_moved;
  struct alignas(64) Chunk {               // one per thread: its share of the move stage
    double travel_m = 0.0;
    std::int64_t wall_contacts = 0;
  };
  std::vector<Chunk> chunks;               // kMaxThreads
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
  std::vector<RobotControl> controls;  // one per robot, same index
  // Pucks as structure of arrays: the detectors and the cluster count sweep x and y alone.
  std::vector<double> puck_x, puck_y;
  std::vector<int> puck_holder;  // robot index or kFloor
  CellGrid puck_grid;            // floor pucks only: scoop, microswitch, clusters
  PuckRows puck_rows;            // floor pucks only: the concentration detectors
  CellGrid robot_grid;           // robots: IR sensing and contacts
  Counters counters;
  StepScratch scratch;
};

// A world at time 0: pucks laid out, robots at their poses with fresh controllers and generators derived
// from (scenario.seed, run). Throws InputError if the layout or the robots cannot be placed.
World make_world(const Scenario& scenario, std::uint64_t run = 0);

Derived derive(const Scenario& scenario);

// Sizes w.scratch for w.robots (make_world does; a world read from an archive needs it too).
void size_step_scratch(World& w);

// Floor pucks change only through these, which keep the puck grid and the detectors' rows in step with
// puck_holder (Rule 1 takes a puck; Rule 2 lays one down at (x, y)).
void take_puck(World& w, int puck, int robot);
void lay_puck(World& w, int puck, double x_m, double y_m);
// Moves a floor puck by hand (the viewer's edits): outside step(), which never moves a floor puck.
void move_floor_puck(World& w, int puck, double x_m, double y_m);
// Files every floor puck anew from puck_x, puck_y and puck_holder (after make_world, for worlds assembled by
// hand or read from files).
void file_floor_pucks(const Scenario& s, World& w);

// The scoop centre g of a robot: R + r_puck ahead of its centre (SPEC 2).
inline void gripper_point(const Derived& d, const Robot& r, double& gx, double& gy) {
  gx = r.x_m + d.scoop_reach_m * r.cos_theta;
  gy = r.y_m + d.scoop_reach_m * r.sin_theta;
}

// The robot's pose as a scoop frame (make_world, the gripper stage, and edits by hand).
inline ScoopFrame scoop_frame_of(const Robot& r) { return {r.x_m, r.y_m, r.cos_theta, r.sin_theta}; }

// Capture::kMouth: the farthest from the scoop centre a floor puck can lie after a step that moved the robot's
// centre by `travel_m` and turned its heading by a chord `turn_chord` (< 1), when its path in the robot's frame
// crossed the mouth: it crossed within mouth_corner_m of the centre, and a point at distance rho moves in the
// robot's frame by at most travel + chord * rho in a step.
// Margin on a mouth's reach for rounding: the distances carry errors near 1e-16 m.
inline constexpr double kMouthRounding_m = 1e-9;
inline double mouth_reach(const Derived& d, double travel_m, double turn_chord) {
  return d.mouth_half_width_m + (travel_m + turn_chord * d.mouth_corner_m) / (1.0 - turn_chord);
}

}  // namespace stigmergy
