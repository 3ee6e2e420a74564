// make_world: the initial state of a run (paper section 2: pucks on a grid, robots at random poses).
#include <algorithm>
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
  d.scoop_reach_m = s.robots.radius_m + s.pucks.radius_m;
  d.scoop_tolerance2 = s.gripper.scoop_tolerance_m * s.gripper.scoop_tolerance_m;
  const double touch = 2.0 * s.pucks.radius_m + s.gripper.microswitch_tolerance_m;
  d.microswitch_reach2 = touch * touch;
  d.microswitch_reach_m = touch;
  d.scoop_tolerance_m = s.gripper.scoop_tolerance_m;
  d.cluster_distance2 = s.measure.cluster_distance_m * s.measure.cluster_distance_m;
  d.puck_cell_m = std::max({s.measure.cluster_distance_m, touch, s.gripper.scoop_tolerance_m});
  return d;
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
  // Cells about the widest puck query (the cluster distance): a scoop or microswitch query then reads one
  // cell in most steps and at most four.
  w.puck_grid.reset(s.arena.width_m, s.arena.height_m, w.derived.puck_cell_m, n);
  for (int p = 0; p < n; ++p) w.puck_grid.insert(p, w.puck_x[p], w.puck_y[p]);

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
    w.controls[i].rng = Rng(mix_seed(s.seed, run, kRobotStreamBase + static_cast<std::uint64_t>(i)));
    w.controls[i].controller = make_controller(s);
  }
  // Cells as wide as the IR reach plus a robot radius: an IR query reads at most 3 x 3 cells, a contact
  // query at most 2 x 2.
  const double robot_cell = std::max(2.0 * s.robots.radius_m, w.derived.ir_reach_m + s.robots.radius_m);
  w.robot_grid.reset(s.arena.width_m, s.arena.height_m, robot_cell, m);
  for (int i = 0; i < m; ++i) w.robot_grid.insert(i, w.robots[i].x_m, w.robots[i].y_m);
  return w;
}

}  // namespace stigmergy
