#include "view/model/live_run.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "stigmergy/clusters.hpp"
#include "stigmergy/error.hpp"
#include "stigmergy/network_trace.hpp"
#include "stigmergy/outputs.hpp"
#include "stigmergy/step.hpp"

namespace stigmergy::view {

void Trails::reset(int robot_count, int period, int slot_count) {
  robots = robot_count;
  period_steps = std::max(1, period);
  slots = std::max(2, slot_count);
  head = -1;
  filled = 0;
  xy.assign(static_cast<std::size_t>(slots) * robots * 2, 0.0f);
}

void Trails::sample(const World& w) {
  head = (head + 1) % slots;
  filled = std::min(filled + 1, slots);
  float* row = xy.data() + static_cast<std::size_t>(head) * robots * 2;
  for (int i = 0; i < robots; ++i) {
    row[2 * i] = static_cast<float>(w.robots[i].x_m);
    row[2 * i + 1] = static_cast<float>(w.robots[i].y_m);
  }
}

void Trails::restart(int robot, double x_m, double y_m) {
  for (int k = 0; k < slots; ++k) {
    float* p = xy.data() + (static_cast<std::size_t>(k) * robots + robot) * 2;
    p[0] = static_cast<float>(x_m);
    p[1] = static_cast<float>(y_m);
  }
}

void NetworkHistory::clear(int robot_index, int antibody_count) {
  robot = robot_index;
  antibodies = antibody_count;
  time_s.clear();
  concentration.clear();
  last_row.clear();
}

void NetworkHistory::add(const NetworkUpdate& u, double keep_s) {
  // Called inside step(): no throw, and the vectors reach their size within the first minute.
  time_s.push_back(u.time_s);
  concentration.insert(concentration.end(), u.concentration.begin(), u.concentration.end());
  std::size_t drop = 0;
  while (drop < time_s.size() && time_s[drop] < u.time_s - keep_s) ++drop;
  if (drop > 0) {
    time_s.erase(time_s.begin(), time_s.begin() + static_cast<std::ptrdiff_t>(drop));
    concentration.erase(concentration.begin(), concentration.begin() + static_cast<std::ptrdiff_t>(drop * antibodies));
  }
  last_row.clear();
  append_network_trace_row(last_row, robot, u);
  if (!last_row.empty() && last_row.back() == '\n') last_row.pop_back();
}

LiveRun::LiveRun(const Scenario& s, bool record_out, int trajectory_steps)
    : s_(s), w_(make_world(s_, 0)), record_out_(record_out), trajectory_steps_(record_out ? trajectory_steps : 0) {
  // A sample every half second (rounded to whole steps), 61 of them: the last 30 s of each robot's path.
  trails_.reset(s_.robots.count, static_cast<int>(std::lround(0.5 / s_.motion.dt_s)), 61);
  if (record_out_) {
    pucks_csv_ = kPucksCsvHeader;
    robots_csv_ = kRobotsCsvHeader;
  }
  if (trajectory_steps_ > 0) replay_.observe(w_, 0.0);
  trails_.sample(w_);
  record_minute();
}

// As run_experiment: the count after the minute's last step, then the end conditions.
void LiveRun::record_minute() {
  const int minute = static_cast<int>(w_.step / w_.derived.steps_per_record);
  const ClusterCount c = count_clusters(s_, w_);
  minutes_.push_back({minute, c.clusters, c.largest});
  if (record_out_) {
    append_pucks_csv(pucks_csv_, w_, minute);
    append_robots_csv(robots_csv_, w_, minute);
  }
  if (edited() && first_edited_minute_ < 0) first_edited_minute_ = minute;
  if (c.clusters == 1 && c.largest == s_.pucks.count) {
    single_cluster_minute_ = minute;
    finished_ = true;
  } else if (minute >= s_.measure.max_minutes) {
    finished_ = true;
  }
}

void LiveRun::step_once() {
  if (finished_) return;
  step(s_, w_);
  if (trajectory_steps_ > 0 && w_.step % trajectory_steps_ == 0)
    replay_.observe(w_, static_cast<double>(w_.step) * s_.motion.dt_s);
  if (w_.step % trails_.period_steps == 0) trails_.sample(w_);
  if (w_.step % w_.derived.steps_per_record == 0) record_minute();
}

std::int64_t LiveRun::advance_steps(std::int64_t count) {
  std::int64_t taken = 0;
  for (; taken < count && !finished_; ++taken) step_once();
  return taken;
}

std::int64_t LiveRun::advance_decisions(int count) {
  const std::int64_t period = w_.derived.steps_per_decision;
  const std::int64_t target = (w_.step / period + count) * period;
  return advance_steps(target - w_.step);
}

std::int64_t LiveRun::advance_minutes(int count) {
  const std::int64_t period = w_.derived.steps_per_record;
  const std::int64_t target = (w_.step / period + count) * period;
  return advance_steps(target - w_.step);
}

std::string LiveRun::robot_place_problem(int robot, double x_m, double y_m) const {
  const double R = s_.robots.radius_m;
  if (robot < 0 || robot >= static_cast<int>(w_.robots.size()))
    return fmt::format("no robot {}: robots are 0 to {}", robot, w_.robots.size() - 1);
  if (!std::isfinite(x_m) || !std::isfinite(y_m) || x_m < R || x_m > s_.arena.width_m - R || y_m < R ||
      y_m > s_.arena.height_m - R)
    return fmt::format("({}, {}) puts robot {} into a wall: its centre must lie in [{}, {}] x [{}, {}]", x_m, y_m,
                       robot, R, s_.arena.width_m - R, R, s_.arena.height_m - R);
  for (int j = 0; j < static_cast<int>(w_.robots.size()); ++j) {
    if (j == robot) continue;
    const double d = std::hypot(w_.robots[j].x_m - x_m, w_.robots[j].y_m - y_m);
    if (d < 2.0 * R) return fmt::format("({}, {}) puts robot {} onto robot {} ({:.4f} m apart, less than 2 R)", x_m,
                                        y_m, robot, j, d);
  }
  return {};
}

std::string LiveRun::puck_place_problem(int puck, double x_m, double y_m) const {
  const double r = s_.pucks.radius_m;
  if (puck < 0 || puck >= static_cast<int>(w_.puck_x.size()))
    return fmt::format("no puck {}: pucks are 0 to {}", puck, w_.puck_x.size() - 1);
  if (w_.puck_holder[puck] != kFloor)
    return fmt::format("puck {} is held by robot {}: move the robot instead", puck, w_.puck_holder[puck]);
  if (!std::isfinite(x_m) || !std::isfinite(y_m) || x_m < r || x_m > s_.arena.width_m - r || y_m < r ||
      y_m > s_.arena.height_m - r)
    return fmt::format("({}, {}) puts puck {} into a wall: its centre must lie in [{}, {}] x [{}, {}]", x_m, y_m, puck,
                       r, s_.arena.width_m - r, r, s_.arena.height_m - r);
  return {};
}

void LiveRun::move_robot(int robot, double x_m, double y_m) {
  if (const std::string why = robot_place_problem(robot, x_m, y_m); !why.empty())
    throw InputError(Problem{"drag robot", "", "", why});
  Robot& r = w_.robots[robot];
  r.x_m = x_m;
  r.y_m = y_m;
  w_.robot_grid.update(robot, x_m, y_m);
  // A held puck stays in the gripper, where the gripper stage puts it (at the scoop centre, inside the walls).
  if (r.held_puck >= 0) {
    double gx = 0.0, gy = 0.0;
    gripper_point(w_.derived, r, gx, gy);
    const double p = s_.pucks.radius_m;
    w_.puck_x[r.held_puck] = std::clamp(gx, p, s_.arena.width_m - p);
    w_.puck_y[r.held_puck] = std::clamp(gy, p, s_.arena.height_m - p);
  }
  // The reference line of Kanayama tracking starts again at the new place, on the same heading: otherwise
  // the robot would drive back to the line it was taken from (docs/model.md, "Edited runs").
  if (r.command.motion == Motion::kTrack) {
    r.command.x0_m = x_m;
    r.command.y0_m = y_m;
    r.command.t0_s = w_.time_s;
  }
  // A robot set down by hand did not drive there: no puck's path runs through its mouth (Capture::kMouth).
  r.scoop_frame = scoop_frame_of(r);
  trails_.restart(robot, x_m, y_m);
  after_edit(true, robot, x_m, y_m);
}

void LiveRun::move_puck(int puck, double x_m, double y_m) {
  if (const std::string why = puck_place_problem(puck, x_m, y_m); !why.empty())
    throw InputError(Problem{"drag puck", "", "", why});
  move_floor_puck(w_, puck, x_m, y_m);  // counts as an insertion: every gripper's cached clearance is void
  after_edit(false, puck, x_m, y_m);
}

void LiveRun::after_edit(bool robot, int index, double x_m, double y_m) {
  // The step's shortcuts assume that nothing moved between steps but by step(): measure everything again.
  for (Robot& r : w_.robots) {
    r.contact_clearance.slack_m = -1.0;
    r.gripper_clearance.scoop_slack2 = -1.0;
    r.gripper_clearance.microswitch_slack2 = -1.0;
  }
  // A drag moves its thing many times between two steps: one edit, at the place where it was let go.
  if (!edits_.empty() && edits_.back().step == w_.step && edits_.back().robot == robot && edits_.back().index == index)
    edits_.back() = {w_.time_s, w_.step, robot, index, x_m, y_m};
  else
    edits_.push_back({w_.time_s, w_.step, robot, index, x_m, y_m});
}

void LiveRun::follow_network(int index) {
  if (history_.robot >= 0 && history_.robot < static_cast<int>(w_.robots.size()))
    observe_network(*w_.controls[history_.robot].controller, {});
  history_.clear(-1, static_cast<int>(s_.network.antibodies.size()));
  if (index < 0 || index >= static_cast<int>(w_.robots.size())) return;
  history_.clear(index, static_cast<int>(s_.network.antibodies.size()));
  const double keep_s = 60.0;  // the scrolling plot shows the last minute
  observe_network(*w_.controls[index].controller, [this, keep_s](const NetworkUpdate& u) { history_.add(u, keep_s); });
}

Scenario with_changes(const Scenario& base, const std::string& controller, int robots, std::uint64_t seed) {
  Scenario s = base;
  if (!is_controller(controller))
    throw InputError(Problem{"controller", "", controller, fmt::format("one of {}", fmt::join(controller_names(), ", "))});
  s.controller = controller;
  if (robots != base.robots.count) s.robots.initial_poses.clear();
  s.robots.count = robots;
  s.seed = seed;
  validate(s);
  return s;
}

}  // namespace stigmergy::view
