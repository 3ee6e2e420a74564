// step(): one physics step, its stages in the order the paper describes a robot's cycle.
#include "stigmergy/step.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>

#include "motion/tracking.hpp"
#include "sense/gripper_clearance.hpp"
#include "stigmergy/sensors.hpp"

namespace stigmergy {

namespace {

// Rounding margin on a contact clearance: the distances carry errors near 1e-16 m.
constexpr double kContactRounding_m = 1e-9;

// A stage over the robots, spread over the threads: f(chunk, begin, end) for each chunk, at most one per
// thread, none smaller than min_per_chunk (below that the calling thread is quicker alone).
// A stage with one chunk runs here, inlined: at the paper's two robots a call through the team costs more
// than the stage.
template <class F>
void for_robots(StepThreads& threads, const World& w, int min_per_chunk, F&& f) {
  using Fn = std::remove_reference_t<F>;
  const int count = static_cast<int>(w.robots.size());
  if (threads.size() == 1 || count < 2 * min_per_chunk) {
    f(0, 0, count);
    return;
  }
  threads.run(count, min_per_chunk,
              [](void* context, int chunk, int begin, int end) { (*static_cast<Fn*>(context))(chunk, begin, end); },
              &f);
}

// Robots per chunk below which a stage is not worth a thread's wake-up (a few microseconds): decisions cost
// from about a microsecond (the random walk) to tens (the concentration detectors with many pucks).
constexpr int kMinDecisionsPerChunk = 16;
constexpr int kMinRobotsPerChunk = 256;

// Sense and decide, at decisions only (every decision_period_s). While Rule 2's back-up runs, the robot is
// in an open-loop manoeuvre and its controller is not consulted. Every robot senses the world as the stage
// found it (a decision changes only its own robot's command and its controller), so all run in parallel.
// Every robot has sensed before any decides: a batched controller (Python's decide_batch) reads all the
// deciding robots' readings at the first decision of the step.
void sense_and_decide(const Scenario& s, World& w, StepThreads& threads) {
  for_robots(threads, w, kMinDecisionsPerChunk, [&](int, int begin, int end) {
    for (int i = begin; i < end; ++i) {
      if (w.robots[i].backup_steps_left > 0) continue;
      RobotControl& c = w.controls[i];
      c.readings = read_sensors(s, w, i, c.controller->uses_concentration());
    }
  });
  for_robots(threads, w, kMinDecisionsPerChunk, [&](int, int begin, int end) {
    for (int i = begin; i < end; ++i) {
      Robot& r = w.robots[i];
      if (r.backup_steps_left > 0) continue;
      RobotControl& c = w.controls[i];
      c.controller->decide(c.readings, c.rng, r.command);
      r.backup_ended = false;
    }
  });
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

// Track and move every robot, then keep it inside the walls (the first part of contacts, SPEC 1): each robot
// alone, in parallel. Each chunk counts its wall contacts and the farthest its robots got since the last
// contacts stage (|dx| + |dy| bounds the distance: two robots came at most twice the largest nearer to each
// other), and every robot notes the robot-grid cell it is now in.
void move(const Scenario& s, World& w, StepThreads& threads) {
  const double R = s.robots.radius_m;
  const double x_max = s.arena.width_m - R, y_max = s.arena.height_m - R;
  for_robots(threads, w, kMinRobotsPerChunk, [&](int chunk, int begin, int end) {
    StepScratch::Chunk& totals = w.scratch.chunks[chunk];
    double travel = 0.0;
    std::int64_t walls = 0;
    for (int i = begin; i < end; ++i) {
      Robot& r = w.robots[i];
      integrate_arc(r, track(s, w, r), s.motion.dt_s);  // Stage::kTrack, kMove
      const double x = std::clamp(r.x_m, R, x_max), y = std::clamp(r.y_m, R, y_max);
      if (x != r.x_m || y != r.y_m) {
        ++walls;
        r.x_m = x;
        r.y_m = y;
      }
      travel = std::max(travel, std::abs(x - r.contact_clearance.x_m) + std::abs(y - r.contact_clearance.y_m));
      w.scratch.robot_cell[i] = w.robot_grid.cell_index(x, y);
    }
    totals.travel_m = travel;
    totals.wall_contacts = walls;
  });
}

// Refiles in the robot grid, in index order, the robots whose cell changed: the same lists, in the same
// order, as updating every robot (CellGrid::update leaves a robot that stays in its cell where it is).
void refile_moved_robots(World& w) {
  StepScratch& t = w.scratch;
  if (t.moved.empty()) return;
  std::sort(t.moved.begin(), t.moved.end());
  for (int i : t.moved) {
    w.robot_grid.update(i, w.robots[i].x_m, w.robots[i].y_m);
    t.is_moved[i] = 0;
  }
  t.moved.clear();
}

constexpr int kPairIterations = 64;  // a pair wedged between two walls separates geometrically

// One push of two overlapping robots apart, along the contact normal, half each: a push never goes
// through a wall: a robot against one slides along it, and the share of the push that the wall stops goes
// to the other robot of the pair. (Clamping to the walls after the pushes undoes them instead, and a robot
// pinned against a wall by another then stays inside it.) False, and nothing moved, when they do not overlap.
bool push_pair(const Scenario& s, Robot& a, Robot& b) {
  const double R = s.robots.radius_m;
  const double min_d = 2.0 * R, min_d2 = min_d * min_d;
  const double x_max = s.arena.width_m - R, y_max = s.arena.height_m - R;
  // Moves r by `amount` along (ux, uy), sliding along any wall in the way; returns how far it got along it.
  auto push = [&](Robot& r, double ux, double uy, double amount) {
    const double x = r.x_m + amount * ux, y = r.y_m + amount * uy;
    const double cx = std::clamp(x, R, x_max), cy = std::clamp(y, R, y_max);
    const double got = cx == x && cy == y ? amount : (cx - r.x_m) * ux + (cy - r.y_m) * uy;
    r.x_m = cx;
    r.y_m = cy;
    return got;
  };
  double dx = b.x_m - a.x_m, dy = b.y_m - a.y_m;
  const double d2 = dx * dx + dy * dy;
  if (d2 >= min_d2) return false;
  const double d = std::sqrt(d2);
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
  return true;
}

// Robot i's pair pushes, exactly as the serial contacts stage makes them: every robot j > i of the cells
// near i that overlaps it is pushed apart from it (j < i did it when its turn came), in the grid's order.
// Penetration is removed along the contact normal, half each; a push never goes through a wall: a robot
// against one slides along it, and the share of the push that the wall stops goes to the other robot of the
// pair. (Clamping to the walls after the pushes undoes them instead, and a robot pinned against a wall by
// another then stays inside it.) Returns whether it pushed; `push_max` grows to the farthest any robot now
// lies from where the stage found it.
bool push_apart(const Scenario& s, World& w, int i, int pass, double& push_max) {
  StepScratch& t = w.scratch;
  auto note_moved = [&](int k) {
    const Robot& r = w.robots[k];
    push_max = std::max(push_max, std::abs(r.x_m - r.contact_clearance.x_m) + std::abs(r.y_m - r.contact_clearance.y_m));
    if (!t.is_moved[k]) {
      t.is_moved[k] = 1;
      t.moved.push_back(k);
    }
  };
  Robot& a = w.robots[i];
  bool pushed = false;
  w.robot_grid.for_each_near(a.x_m, a.y_m, 2.0 * s.robots.radius_m, [&](int j) {
    if (j <= i) return true;
    Robot& b = w.robots[j];
    for (int it = 0; it < kPairIterations && push_pair(s, a, b); ++it) {
      if (pass == 0 && it == 0) ++w.counters.robot_contacts;
      pushed = true;
      note_moved(j);
    }
    return true;
  });
  if (pushed) note_moved(i);
  return pushed;
}

// Contacts (SPEC 1), after the walls: robot-robot penetration is removed pair by pair, robots in index order,
// and passes repeat until no pair overlaps, to settle chains of contacts.
//
// A robot's contact clearance (issue 2) says how much nearer than min_d any other robot stood when the
// stage last found the robots where they were: at least slack_m, measured against the positions the stage
// started from (contact_clearance.x_m/y_m), whatever pushes did afterwards. Each step spends twice the
// farthest any robot got since (pushes included: they are part of where it got to), so while the slack
// outlasts that a robot provably overlaps no other, and otherwise its neighbours are measured again. In
// parallel: every robot's measure, and whether a robot of higher index overlaps it, from the positions as
// the stage found them. Serially, in index order: the robots that push. Before the first push the measure
// says exactly which robots overlap another; after it, a robot is passed over only while its slack outlasts
// how far it and any other have been pushed (push_max); the others are searched and pushed as the serial
// stage would. The pairs met, their order and the counters are those of a full search (issue 11).
void resolve_contacts(const Scenario& s, World& w, StepThreads& threads) {
  // A jam of several robots settles geometrically, a pass at a time (14 passes at most in 20-robot runs of
  // the immune navigator); the loop stops at the first pass without an overlap, so the bound costs nothing.
  constexpr int kPasses = 64;
  const double R = s.robots.radius_m;
  const double min_d = 2.0 * R, min_d2 = min_d * min_d;
  const int m = static_cast<int>(w.robots.size());
  StepScratch& t = w.scratch;
  double travel = 0.0;
  for (int k = 0; k < threads.size(); ++k) {
    travel = std::max(travel, t.chunks[k].travel_m);
    w.counters.wall_contacts += t.chunks[k].wall_contacts;
    t.chunks[k] = {};
  }
  travel *= 2.0;
  // The grid must hold where the robots are now, or a pair that has just come into contact across a cell
  // border is missed.
  for (int i = 0; i < m; ++i)
    if (t.robot_cell[i] != w.robot_grid.cell_of[i]) {
      t.is_moved[i] = 1;
      t.moved.push_back(i);
    }
  refile_moved_robots(w);

  for_robots(threads, w, kMinRobotsPerChunk, [&](int, int begin, int end) {
    for (int i = begin; i < end; ++i) {
      const Robot& a = w.robots[i];
      ContactClearance& c = w.robots[i].contact_clearance;
      const double slack = c.slack_m;
      c.x_m = a.x_m;
      c.y_m = a.y_m;
      t.overlaps[i] = 0;
      if (slack > travel) {
        c.slack_m = slack - travel;
        continue;
      }
      double nearest2 = std::numeric_limits<double>::infinity();
      bool overlaps = false;
      w.robot_grid.for_each_near(a.x_m, a.y_m, min_d, [&](int j) {
        if (j == i) return true;
        const Robot& b = w.robots[j];
        const double dx = b.x_m - a.x_m, dy = b.y_m - a.y_m;
        const double d2 = dx * dx + dy * dy;
        nearest2 = std::min(nearest2, d2);
        overlaps |= j > i && d2 < min_d2;
        return true;
      });
      // No robot nearer than the nearest one met, nor than the edge of the cells searched.
      const double clear = std::min(std::sqrt(nearest2), w.robot_grid.unvisited_distance(a.x_m, a.y_m, min_d));
      c.slack_m = clear - min_d - kContactRounding_m;
      t.overlaps[i] = overlaps;
    }
  });

  double push_max = 0.0;  // the farthest any robot has been pushed from where the stage found it
  bool moved = true, pushed = false;
  for (int pass = 0; pass < kPasses && moved; ++pass) {
    if (pass > 0) refile_moved_robots(w);
    moved = false;
    for (int i = 0; i < m; ++i) {
      if (!pushed) {
        if (!t.overlaps[i]) continue;
      } else {
        const Robot& a = w.robots[i];
        const double own = std::abs(a.x_m - a.contact_clearance.x_m) + std::abs(a.y_m - a.contact_clearance.y_m);
        if (a.contact_clearance.slack_m > own + push_max) continue;
      }
      if (push_apart(s, w, i, pass, push_max)) moved = pushed = true;
    }
  }
  // After a pass without overlaps the grid is already current; only a jam that used every pass moved since.
  refile_moved_robots(w);
}

// Where a released or carried puck lies: at the scoop centre, but never through a wall (the gripper
// reaches beyond the robot's disc, which is all that contacts keep inside).
void puck_at_gripper(const Scenario& s, const World& w, const Robot& r, double& x, double& y) {
  gripper_point(w.derived, r, x, y);
  const double p = s.pucks.radius_m;
  x = std::clamp(x, p, s.arena.width_m - p);
  y = std::clamp(y, p, s.arena.height_m - p);
}

// After a puck is taken from or laid at (x, y), the robots whose scoop centre lies within the scoop
// tolerance or the microswitch's reach of it (the farthest either rule looks) may answer otherwise than the
// parallel stage found: they ask again when their turn comes.
void recheck_near(World& w, double x, double y) {
  const Derived& d = w.derived;
  const double reach = std::max(d.capture_reach_m, d.microswitch_reach_m) + kContactRounding_m;
  w.robot_grid.for_each_near(x, y, reach + d.scoop_reach_m, [&](int j) {
    double gx = 0.0, gy = 0.0;
    gripper_point(d, w.robots[j], gx, gy);
    if ((gx - x) * (gx - x) + (gy - y) * (gy - y) <= reach * reach) w.scratch.recheck_step[j] = w.step;
    return true;
  });
}

// Capture::kMouth: the next step's pucks' paths start from the poses the gripper stage saw.
void note_scoop_frames(World& w) {
  if (!w.derived.mouth_capture) return;
  for (Robot& r : w.robots) r.scoop_frame = scoop_frame_of(r);
}

// Rule 1 (take a puck that fits the gripper) and Rule 2 (the microswitch: drop and back up one second),
// checked at every physics step. While backing up the gripper is releasing and takes nothing. Robots act in
// index order: if two could take the same puck, the lower index gets it.
//
// In parallel, every robot asks its scoop or microswitch about the floor as the stage found it, and carries
// its puck (a carried puck lies at the scoop centre, where it is dropped too). Then in index order each
// robot acts on its answer; a robot near a puck taken or laid down before its turn asks again. The answers,
// and so the pick-ups and drops, are those of robots acting one after another (issue 11).
void operate_grippers(const Scenario& s, World& w, StepThreads& threads) {
  StepScratch& t = w.scratch;
  for_robots(threads, w, kMinRobotsPerChunk, [&](int, int begin, int end) {
    for (int i = begin; i < end; ++i) {
      Robot& r = w.robots[i];
      forget_strayed_clearance(w, r);  // before any puck is laid in this stage (lay_puck)
      t.scoop[i] = -1;
      t.closes[i] = 0;
      if (r.backup_steps_left > 0) continue;
      if (r.held_puck < 0) {
        t.scoop[i] = scoop_through_clearance(s, w, i);
        // A mouth that swept farther than recheck_near looks (a hand-made pose) asks again in its turn.
        if (w.derived.mouth_capture && mouth_capture_reach(w, r) > w.derived.capture_reach_m) t.recheck_step[i] = w.step;
      } else {
        if (r.command.drop_allowed) t.closes[i] = microswitch_through_clearance(s, w, i);
        puck_at_gripper(s, w, r, w.puck_x[r.held_puck], w.puck_y[r.held_puck]);
      }
    }
  });
  const int m = static_cast<int>(w.robots.size());
  for (int i = 0; i < m; ++i) {
    Robot& r = w.robots[i];
    if (r.backup_steps_left > 0) continue;
    const bool again = t.recheck_step[i] == w.step;
    if (r.held_puck < 0) {
      const int p = again ? scoop_through_clearance(s, w, i) : t.scoop[i];
      if (p < 0) continue;
      recheck_near(w, w.puck_x[p], w.puck_y[p]);
      take_puck(w, p, i);
      r.held_puck = p;
      ++w.counters.pickups;
      puck_at_gripper(s, w, r, w.puck_x[p], w.puck_y[p]);
    } else if (r.command.drop_allowed && (again ? microswitch_through_clearance(s, w, i) : t.closes[i] != 0)) {
      const int p = r.held_puck;
      lay_puck(w, p, w.puck_x[p], w.puck_y[p]);  // at the scoop centre, where the parallel stage carried it
      recheck_near(w, w.puck_x[p], w.puck_y[p]);
      r.held_puck = -1;
      ++w.counters.drops;
      r.backup_steps_left = w.derived.backup_steps;
      r.command.motion = Motion::kReverse;
    }
  }
  note_scoop_frames(w);
}

// The stages of move, contacts and grippers when one chunk holds every robot (one thread, or fewer robots
// than two chunks): each robot's whole work in one pass, in index order, as the stages were before they
// were split for threads. The split costs more than it saves at the paper's scale (callgrind, 2 robots:
// about 1,300 instructions a step split, 820 in one pass). Both orders give the same poses, pucks, grids and
// counters (tests/step_threads_test.cpp); they differ only in what the clearances (caches that skip queries
// whose answer is known, never change one) hold after a push.

// Tracking and motion (Stage::kTrack, kMove), each robot alone. Flattened (as is the serial contacts
// stage): with the split stages beside them in this file, LTO no longer inlines the tracking law, the arc and
// the grid update into them by itself, and the calls cost the paper's scale about 5%.
[[gnu::flatten]] void move_serially(const Scenario& s, World& w) {
  for (Robot& r : w.robots) integrate_arc(r, track(s, w, r), s.motion.dt_s);
}

// Contacts (SPEC 1): walls first, then robot-robot penetration removed pair by pair in index order (the
// lower index pushes), passes repeated until no pair overlaps, to settle chains of contacts.
[[gnu::flatten]] void resolve_contacts_serially(const Scenario& s, World& w) {
  // A jam of several robots settles geometrically, a pass at a time (14 passes at most in 20-robot runs of
  // the immune navigator); the loop stops at the first pass without an overlap, so the bound costs nothing.
  constexpr int kPasses = 64;
  const double R = s.robots.radius_m;
  const double min_d = 2.0 * R;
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
        for (int it = 0; it < kPairIterations && push_pair(s, a, b); ++it) {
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

// Rule 1 and Rule 2 (as operate_grippers below), each robot asking and acting in its turn.
[[gnu::flatten]] void operate_grippers_serially(const Scenario& s, World& w) {
  const int m = static_cast<int>(w.robots.size());
  // Before the stage's first drop (lay_puck), every strayed clearance forgotten: the robots have not moved
  // since the stage began, so this is as if done at its start, and a step without a drop (nearly every step
  // at the paper's scale) pays nothing for it.
  bool strays_forgotten = false;
  for (int i = 0; i < m; ++i) {
    Robot& r = w.robots[i];
    if (r.backup_steps_left > 0) continue;
    if (r.held_puck < 0) {
      const int p = scoop_through_clearance(s, w, i);
      if (p < 0) continue;
      take_puck(w, p, i);
      r.held_puck = p;
      ++w.counters.pickups;
    } else if (r.command.drop_allowed && microswitch_through_clearance(s, w, i)) {
      const int p = r.held_puck;
      puck_at_gripper(s, w, r, w.puck_x[p], w.puck_y[p]);
      if (!strays_forgotten) {
        for (Robot& q : w.robots) forget_strayed_clearance(w, q);
        strays_forgotten = true;
      }
      lay_puck(w, p, w.puck_x[p], w.puck_y[p]);
      r.held_puck = -1;
      ++w.counters.drops;
      r.backup_steps_left = w.derived.backup_steps;
      r.command.motion = Motion::kReverse;
      continue;
    }
    puck_at_gripper(s, w, r, w.puck_x[r.held_puck], w.puck_y[r.held_puck]);
  }
  note_scoop_frames(w);
}

}  // namespace

void step(const Scenario& s, World& w) {
  StepThreads one(1);  // the calling thread alone: starts nothing, allocates nothing
  step(s, w, one);
}

void step(const Scenario& s, World& w, StepThreads& threads) {
  if (w.step % w.derived.steps_per_decision == 0) sense_and_decide(s, w, threads);  // Stage::kSense, kDecide
  if (threads.size() == 1 || static_cast<int>(w.robots.size()) < 2 * kMinRobotsPerChunk) {
    move_serially(s, w);               // kTrack, kMove
    resolve_contacts_serially(s, w);   // kContacts
    operate_grippers_serially(s, w);   // kGripper
  } else {
    move(s, w, threads);               // the same stages, each robot's share in parallel, the shared
    resolve_contacts(s, w, threads);   // effects committed in index order
    operate_grippers(s, w, threads);
  }
  ++w.step;
  w.time_s = static_cast<double>(w.step) * s.motion.dt_s;
}

}  // namespace stigmergy
