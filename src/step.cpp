// step(): one physics step, its stages in the order the paper describes a robot's cycle.
#include "stigmergy/step.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "motion/tracking.hpp"
#include "sense/gripper_clearance.hpp"
#include "stigmergy/sensors.hpp"

namespace stigmergy {

namespace {

// Rounding margin on a contact clearance: the distances carry errors near 1e-16 m.
constexpr double kContactRounding_m = 1e-9;

// Sense and decide, at decisions only (every decision_period_s). While Rule 2's back-up runs, the robot is
// in an open-loop manoeuvre and its controller is not consulted.
void sense_and_decide(const Scenario& s, World& w) {
  const int m = static_cast<int>(w.robots.size());
  for (int i = 0; i < m; ++i) {
    if (w.robots[i].backup_steps_left > 0) continue;
    RobotControl& c = w.controls[i];
    c.readings = read_sensors(s, w, i, c.controller->uses_concentration());
  }
  for (int i = 0; i < m; ++i) {
    Robot& r = w.robots[i];
    if (r.backup_steps_left > 0) continue;
    RobotControl& c = w.controls[i];
    c.controller->decide(c.readings, c.rng, r.command);
    r.backup_ended = false;
  }
}

// Kanayama tracking (SPEC 5) or the open-loop manoeuvres, then wheel saturation.
Velocity track(const Scenario& s, const World& w, Robot& r) {
  const double v_r = s.robots.speed_mps;
  const double dt = s.motion.dt_s;
  Command& c = r.command;
  Velocity u;
  switch (c.motion) {
    case Motion::kTrack: {
      TrackingError e = tracking_error(r, c, v_r, w.time_s);
      if (std::abs(e.e_x) > s.motion.reanchor_distance_m) {
        // The cart has run away from a blocked robot: restart it at the robot (SPEC 5).
        c.x0_m = r.x_m;
        c.y0_m = r.y_m;
        c.t0_s = w.time_s;
        e = tracking_error(r, c, v_r, w.time_s);
      }
      u = kanayama(s.motion.gains, v_r, e);
      break;
    }
    case Motion::kTurn: {
      u.omega_radps = c.turn_rate_radps;
      if (std::isfinite(c.turn_left_rad)) {
        // The last step of a turn is shortened so that the turn ends on its angle exactly.
        const double step_angle = std::abs(c.turn_rate_radps) * dt;
        if (c.turn_left_rad < step_angle) u.omega_radps = std::copysign(c.turn_left_rad / dt, c.turn_rate_radps);
        c.turn_left_rad = std::max(0.0, c.turn_left_rad - std::abs(u.omega_radps) * dt);
      }
      break;
    }
    case Motion::kReverse:
      u.v_mps = -v_r;
      if (--r.backup_steps_left <= 0) {
        r.backup_steps_left = 0;
        r.backup_ended = true;
        c.motion = Motion::kStop;
      }
      break;
    case Motion::kStop:
      break;
  }
  return saturate_wheels(u, s.robots.wheel_base_m, s.robots.max_wheel_speed_mps);
}

// Contacts (SPEC 1): penetration is removed along the contact normal, half each between robots, and no
// robot ever ends a step inside a wall. Walls first; then a push never goes through a wall: a robot against
// one slides along it, and the share of the push that the wall stops goes to the other robot of the pair.
// (Clamping to the walls after the pushes undoes them instead, and a robot pinned against a wall by another
// then stays inside it.) Passes repeat until no pair overlaps, to settle chains of contacts.
void resolve_contacts(const Scenario& s, World& w) {
  // A jam of several robots settles geometrically, a pass at a time (14 passes at most in 20-robot runs of
  // the immune navigator); the loop stops at the first pass without an overlap, so the bound costs nothing.
  constexpr int kPasses = 64;
  constexpr int kPairIterations = 64;  // a pair wedged between two walls separates geometrically
  const double R = s.robots.radius_m;
  const double min_d = 2.0 * R, min_d2 = min_d * min_d;
  const double x_max = s.arena.width_m - R, y_max = s.arena.height_m - R;
  const int m = static_cast<int>(w.robots.size());
  // The farthest any robot got since the last contacts stage (|dx| + |dy| bounds the distance): two robots
  // came at most twice that nearer to each other.
  double travel = 0.0;
  for (Robot& r : w.robots) {
    const double x = std::clamp(r.x_m, R, x_max), y = std::clamp(r.y_m, R, y_max);
    if (x != r.x_m || y != r.y_m) {
      ++w.counters.wall_contacts;
      r.x_m = x;
      r.y_m = y;
    }
    travel = std::max(travel, std::abs(x - r.contact_clearance.x_m) + std::abs(y - r.contact_clearance.y_m));
  }
  travel *= 2.0;
  // Moves r by `amount` along (ux, uy), sliding along any wall in the way; returns how far it got along it.
  auto push = [&](Robot& r, double ux, double uy, double amount) {
    const double x = r.x_m + amount * ux, y = r.y_m + amount * uy;
    const double cx = std::clamp(x, R, x_max), cy = std::clamp(y, R, y_max);
    const double got = cx == x && cy == y ? amount : (cx - r.x_m) * ux + (cy - r.y_m) * uy;
    r.x_m = cx;
    r.y_m = cy;
    return got;
  };
  bool moved = true, pushed = false;
  for (int pass = 0; pass < kPasses && moved; ++pass) {
    // The grid must hold where the robots are now (after the move, or the last pass), or a pair that has
    // just come into contact across a cell border is missed.
    for (int i = 0; i < m; ++i) w.robot_grid.update(i, w.robots[i].x_m, w.robots[i].y_m);
    moved = false;
    for (int i = 0; i < m; ++i) {
      Robot& a = w.robots[i];
      // Until the first push every robot stands where the step's move left it, and a robot whose clearance
      // outlasts the travel touches no other (issue 2: speed); the pairs met are those of the full search.
      const bool unpushed = !pushed;
      ContactClearance& c = a.contact_clearance;
      if (unpushed && c.slack_m > travel) {
        c.slack_m -= travel;
        continue;
      }
      double nearest2 = std::numeric_limits<double>::infinity();
      w.robot_grid.for_each_near(a.x_m, a.y_m, min_d, [&](int j) {
        if (j == i) return true;
        Robot& b = w.robots[j];
        if (unpushed) {
          const double dx = b.x_m - a.x_m, dy = b.y_m - a.y_m;
          nearest2 = std::min(nearest2, dx * dx + dy * dy);
        }
        if (j < i) return true;
        for (int it = 0; it < kPairIterations; ++it) {
          double dx = b.x_m - a.x_m, dy = b.y_m - a.y_m;
          const double d2 = dx * dx + dy * dy;
          if (d2 >= min_d2) break;
          double d = std::sqrt(d2);
          if (d == 0.0) {  // coincident centres: any normal will do, this one is deterministic
            dx = 1.0;
            dy = 0.0;
          } else {
            dx /= d;
            dy /= d;
          }
          // A hair more than the penetration, so that rounding never leaves the pair overlapping.
          const double half = 0.5 * (min_d - d) + 1e-12;
          const double got_a = push(a, -dx, -dy, half);
          const double got_b = push(b, dx, dy, 2.0 * half - got_a);
          if (got_a + got_b < 2.0 * half) push(a, -dx, -dy, 2.0 * half - got_a - got_b);
          if (pass == 0 && it == 0) ++w.counters.robot_contacts;
          moved = pushed = true;
        }
        return true;
      });
      // No robot nearer than the nearest one met, nor than the edge of the cells searched.
      if (unpushed) {
        const double clear = std::min(std::sqrt(nearest2), w.robot_grid.unvisited_distance(a.x_m, a.y_m, min_d));
        c.slack_m = clear - min_d - kContactRounding_m;
      }
    }
  }
  // After a pass without overlaps the grid is already current; only a jam that used every pass moved since.
  if (moved)
    for (int i = 0; i < m; ++i) w.robot_grid.update(i, w.robots[i].x_m, w.robots[i].y_m);
  // Pushes moved robots after their clearances were measured: measure them all again at the next step.
  for (Robot& r : w.robots) {
    r.contact_clearance.x_m = r.x_m;
    r.contact_clearance.y_m = r.y_m;
    if (pushed) r.contact_clearance.slack_m = -1.0;
  }
}

// Where a released or carried puck lies: at the scoop centre, but never through a wall (the gripper
// reaches beyond the robot's disc, which is all that contacts keep inside).
void puck_at_gripper(const Scenario& s, const World& w, const Robot& r, double& x, double& y) {
  gripper_point(w.derived, r, x, y);
  const double p = s.pucks.radius_m;
  x = std::clamp(x, p, s.arena.width_m - p);
  y = std::clamp(y, p, s.arena.height_m - p);
}

// Rule 1 (take a puck that fits the gripper) and Rule 2 (the microswitch: drop and back up one second),
// checked at every physics step. While backing up the gripper is releasing and takes nothing.
void operate_grippers(const Scenario& s, World& w) {
  const int m = static_cast<int>(w.robots.size());
  for (int i = 0; i < m; ++i) {
    Robot& r = w.robots[i];
    if (r.backup_steps_left > 0) continue;
    if (r.held_puck < 0) {
      const int p = scoop_through_clearance(s, w, i);
      if (p < 0) continue;
      w.puck_grid.remove(p);
      w.puck_holder[p] = i;
      r.held_puck = p;
      ++w.counters.pickups;
    } else if (r.command.drop_allowed && microswitch_through_clearance(s, w, i)) {
      const int p = r.held_puck;
      puck_at_gripper(s, w, r, w.puck_x[p], w.puck_y[p]);
      w.puck_holder[p] = kFloor;
      w.puck_grid.insert(p, w.puck_x[p], w.puck_y[p]);
      r.held_puck = -1;
      ++w.counters.drops;
      r.backup_steps_left = w.derived.backup_steps;
      r.command.motion = Motion::kReverse;
      continue;
    }
    puck_at_gripper(s, w, r, w.puck_x[r.held_puck], w.puck_y[r.held_puck]);
  }
}

}  // namespace

void step(const Scenario& s, World& w) {
  if (w.step % w.derived.steps_per_decision == 0) sense_and_decide(s, w);  // Stage::kSense, kDecide
  for (Robot& r : w.robots) integrate_arc(r, track(s, w, r), s.motion.dt_s);  // kTrack, kMove
  resolve_contacts(s, w);                                                  // kContacts
  operate_grippers(s, w);                                                  // kGripper
  ++w.step;
  w.time_s = static_cast<double>(w.step) * s.motion.dt_s;
}

}  // namespace stigmergy
