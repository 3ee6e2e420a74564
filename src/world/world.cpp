// make_world: the initial state of a run (paper section 2: pucks on a grid, robots at random poses).
#include <algorithm>
#include <bit>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "stigmergy/error.hpp"
#include "stigmergy/world.hpp"
#include "world/layout.hpp"

namespace stigmergy {

namespace {
constexpr double kDegToRad = std::numbers::pi / 180.0;

// Generator streams of one run, so that adding a robot does not change the puck layout, and so on.
constexpr std::uint64_t kPlacementStream = 1;
constexpr std::uint64_t kPuckStream = 2;
constexpr std::uint64_t kRobotStreamBase = 1000;
}  // namespace

Derived derive(const Scenario& s) {
  Derived d;
  d.steps_per_decision = steps_in(s.motion.decision_period_s, s.motion.dt_s);
  d.steps_per_record = steps_in(s.measure.record_period_s, s.motion.dt_s);
  d.backup_steps = steps_in(s.behaviour.backup_s, s.motion.dt_s);
  d.ir_reach_m = s.robots.radius_m + s.sensors.ir_range_m;
  const double half = 0.5 * s.sensors.sector_width_deg * kDegToRad;
  for (int i = 0; i < kSectors; ++i) {
    const double c = s.sensors.sector_centres_deg[i] * kDegToRad;
    d.sector_lo_x[i] = std::cos(c - half);
    d.sector_lo_y[i] = std::sin(c - half);
    d.sector_hi_x[i] = std::cos(c + half);
    d.sector_hi_y[i] = std::sin(c + half);
  }
  auto edge = [&d](double x, double y) {
    for (int j = 0; j < d.edge_count; ++j)
      if (std::bit_cast<std::uint64_t>(d.edge_x[j]) == std::bit_cast<std::uint64_t>(x) &&
          std::bit_cast<std::uint64_t>(d.edge_y[j]) == std::bit_cast<std::uint64_t>(y))
        return j;
    d.edge_x[d.edge_count] = x;
    d.edge_y[d.edge_count] = y;
    return d.edge_count++;
  };
  for (int i = 0; i < kSectors; ++i) {
    d.sector_lo_edge[i] = edge(d.sector_lo_x[i], d.sector_lo_y[i]);
    d.sector_hi_edge[i] = edge(d.sector_hi_x[i], d.sector_hi_y[i]);
    d.min_sin_span = std::min(d.min_sin_span, std::abs(d.sector_lo_x[i] * d.sector_hi_y[i] -
                                                       d.sector_lo_y[i] * d.sector_hi_x[i]));
  }
  d.scoop_reach_m = s.robots.radius_m + s.pucks.radius_m;
  d.scoop_tolerance2 = s.gripper.scoop_tolerance_m * s.gripper.scoop_tolerance_m;
  const double touch = 2.0 * s.pucks.radius_m + s.gripper.microswitch_tolerance_m;
  d.microswitch_reach2 = touch * touch;
  d.microswitch_reach_m = touch;
  d.scoop_tolerance_m = s.gripper.scoop_tolerance_m;
  d.mouth_capture = s.gripper.capture == Capture::kMouth;
  d.mouth_half_width_m = s.gripper.mouth_half_width_m;
  d.mouth_corner_m = std::hypot(d.scoop_reach_m, d.mouth_half_width_m);
  d.capture_reach_m = d.scoop_tolerance_m;
  d.max_reach_m = std::hypot(s.arena.width_m, s.arena.height_m) + d.scoop_reach_m;
  if (d.mouth_capture) {
    // The motion the gripper clearance allows a step (sense/gripper.cpp, mouth_reach): the centre twice as
    // far as the fastest wheel goes (pushes by other robots included, with room to spare), the heading as far
    // as the wheels can turn it.
    const double v_dt = s.robots.max_wheel_speed_mps * s.motion.dt_s;
    d.step_travel_m = 2.0 * v_dt;
    d.step_turn_chord = std::min(0.5, 2.0 * v_dt / s.robots.wheel_base_m);
    d.capture_reach_m =
        std::max(d.scoop_tolerance_m, mouth_reach(d, d.step_travel_m, d.step_turn_chord)) + kMouthRounding_m;
  }
  d.cluster_distance2 = s.measure.cluster_distance_m * s.measure.cluster_distance_m;
  d.puck_cell_m = std::max({s.measure.cluster_distance_m, touch, d.capture_reach_m});
  return d;
}

void file_floor_pucks(const Scenario& s, World& w) {
  const int n = static_cast<int>(w.puck_x.size());
  // Cells about the widest puck query (the cluster distance): a scoop or microswitch query then reads one
  // cell in most steps and at most four.
  w.puck_grid.reset(s.arena.width_m, s.arena.height_m, w.derived.puck_cell_m, n);
  for (int p = 0; p < n; ++p)
    if (w.puck_holder[p] == kFloor) w.puck_grid.insert(p, w.puck_x[p], w.puck_y[p]);
  w.puck_rows.reset(s.arena.width_m, s.arena.height_m, w.puck_x, w.puck_y, w.puck_holder);
}

void take_puck(World& w, int puck, int robot) {
  w.puck_grid.remove(puck);
  w.puck_rows.remove(puck);
  w.puck_holder[puck] = robot;
}

namespace {

// Rounding margin on a clearance (as in sense/gripper_clearance.cpp): distances carry errors near 1e-16 m.
constexpr double kClearanceRounding_m = 1e-9;

// A puck laid at (x, y) breaks the gripper clearance of every robot whose measured scoop centre lies within
// a puck cell of it (a clearance reaches no farther) and no other. Every clearance still in use has its
// centre within a puck cell of the robot's scoop centre (forget_strayed_clearance, for every robot before the
// gripper stage's first drop; robots do not move within the stage), so those robots stand within a puck cell
// and a scoop reach more of (x, y); the robot grid is current in the gripper stage.
void forget_clearances_near(World& w, double x_m, double y_m) {
  const Derived& d = w.derived;
  const double reach = d.puck_cell_m + kClearanceRounding_m;
  w.robot_grid.for_each_near(x_m, y_m, reach + d.puck_cell_m + d.scoop_reach_m + kClearanceRounding_m, [&](int j) {
    GripperClearance& c = w.robots[j].gripper_clearance;
    const double dx = c.x_m - x_m, dy = c.y_m - y_m;
    if (dx * dx + dy * dy <= reach * reach) c.scoop_slack2 = c.microswitch_slack2 = -1.0;
    return true;
  });
}

}  // namespace

void lay_puck(World& w, int puck, double x_m, double y_m) {
  w.puck_x[puck] = x_m;
  w.puck_y[puck] = y_m;
  w.puck_holder[puck] = kFloor;
  w.puck_grid.insert(puck, x_m, y_m);
  forget_clearances_near(w, x_m, y_m);
  if (!w.puck_rows.insert(puck, x_m, y_m)) w.puck_rows.refile(w.puck_x, w.puck_y, w.puck_holder);
}

void move_floor_puck(World& w, int puck, double x_m, double y_m) {
  w.puck_x[puck] = x_m;
  w.puck_y[puck] = y_m;
  w.puck_grid.update(puck, x_m, y_m);
  w.puck_rows.remove(puck);
  if (!w.puck_rows.insert(puck, x_m, y_m)) w.puck_rows.refile(w.puck_x, w.puck_y, w.puck_holder);
}

void size_step_scratch(World& w) {
  const int m = static_cast<int>(w.robots.size());
  StepScratch& t = w.scratch;
  t.robot_cell.assign(m, -1);
  t.overlaps.assign(m, 0);
  t.scoop.assign(m, -1);
  t.closes.assign(m, 0);
  t.recheck_step.assign(m, -1);
  t.moved.clear();
  t.moved.reserve(m);
  t.is_moved.assign(m, 0);
  t.chunks.assign(kMaxThreads, {});
}

World make_world(const Scenario& s, std::uint64_t run) {
  World w;
  w.derived = derive(s);

  const int n = s.pucks.count;
  w.puck_x.resize(n);
  w.puck_y.resize(n);
  w.puck_holder.assign(n, kFloor);
  Rng puck_rng(mix_seed(s.seed, run, kPuckStream));
  lay_out_pucks(s, puck_rng, w.puck_x, w.puck_y);
  file_floor_pucks(s, w);

  const int m = s.robots.count;
  std::vector<Pose> poses = s.robots.initial_poses;
  if (poses.empty()) {
    Rng placement(mix_seed(s.seed, run, kPlacementStream));
    poses = random_robot_poses(s, placement);
  }
  w.robots.resize(m);
  w.controls.resize(m);
  for (int i = 0; i < m; ++i) {
    Robot& r = w.robots[i];
    r.x_m = poses[i].x_m;
    r.y_m = poses[i].y_m;
    r.theta_rad = std::remainder(poses[i].theta_rad, 2.0 * std::numbers::pi);
    r.cos_theta = std::cos(r.theta_rad);
    r.sin_theta = std::sin(r.theta_rad);
    r.scoop_frame = scoop_frame_of(r);
    w.controls[i].rng = Rng(mix_seed(s.seed, run, kRobotStreamBase + static_cast<std::uint64_t>(i)));
    w.controls[i].controller = make_controller(s);
  }
  // Cells as wide as the IR reach plus a robot radius: an IR query reads at most 3 x 3 cells, a contact
  // query at most 2 x 2.
  const double robot_cell = std::max(2.0 * s.robots.radius_m, w.derived.ir_reach_m + s.robots.radius_m);
  w.robot_grid.reset(s.arena.width_m, s.arena.height_m, robot_cell, m);
  for (int i = 0; i < m; ++i) w.robot_grid.insert(i, w.robots[i].x_m, w.robots[i].y_m);
  size_step_scratch(w);
  return w;
}

}  // namespace stigmergy
