// The scenario's defaults and its validation: every problem reported at once, with key, value and range.
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "stigmergy/error.hpp"
#include "stigmergy/controller.hpp"
#include "stigmergy/scenario.hpp"
#include "world/layout.hpp"

namespace stigmergy {

Scenario paper_scenario() { return Scenario{}; }

const char* to_string(PuckLayout layout) { return layout == PuckLayout::kGrid ? "grid" : "random"; }

const char* to_string(Capture capture) { return capture == Capture::kMouth ? "mouth" : "window"; }

bool parse_capture(const std::string& text, Capture& capture) {
  if (text == "mouth") capture = Capture::kMouth;
  else if (text == "window") capture = Capture::kWindow;
  else return false;
  return true;
}

int steps_in(double interval_s, double dt_s) { return static_cast<int>(std::llround(interval_s / dt_s)); }

namespace {

// Whole-number multiples of dt, to within rounding.
bool whole_steps(double interval_s, double dt_s) {
  const double n = std::round(interval_s / dt_s);
  return n >= 1.0 && n < 2e9 && std::abs(n * dt_s - interval_s) <= 1e-9 * std::max(1.0, interval_s);
}

class Checker {
 public:
  explicit Checker(ProblemList& p) : p_(p) {}
  // A finite number in [lo, hi] (open ends when the flags say so).
  bool number(const std::string& key, double v, double lo, double hi, bool lo_open = false, bool hi_open = false) {
    const bool ok = std::isfinite(v) && (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
    if (!ok)
      p_.add(key, fmt::format("{}", v),
             fmt::format("must be a finite number in {}{}, {}{}", lo_open ? "(" : "[", lo, hi, hi_open ? ")" : "]"));
    return ok;
  }
  bool integer(const std::string& key, long long v, long long lo, long long hi) {
    const bool ok = v >= lo && v <= hi;
    if (!ok) p_.add(key, fmt::format("{}", v), fmt::format("must be an integer in [{}, {}]", lo, hi));
    return ok;
  }
  void multiple_of_dt(const std::string& key, double v, double dt) {
    if (std::isfinite(v) && std::isfinite(dt) && dt > 0 && !whole_steps(v, dt))
      p_.add(key, fmt::format("{}", v), fmt::format("must be a positive whole number of physics steps (dt_s = {})", dt));
  }
  ProblemList& problems() { return p_; }

 private:
  ProblemList& p_;
};

}  // namespace

void validate(const Scenario& s) {
  ProblemList problems(s.source);
  Checker c(problems);
  constexpr double kBig = 1e6;
  // Every key checked, so that one message names every problem: no short-circuit.
  const bool width_ok = c.number("arena.width_m", s.arena.width_m, 0, 1000, true);
  const bool height_ok = c.number("arena.height_m", s.arena.height_m, 0, 1000, true);
  const bool arena_ok = width_ok && height_ok;
  const double area = s.arena.width_m * s.arena.height_m;

  const bool puck_count_ok = c.integer("pucks.count", s.pucks.count, 1, 100000);
  const bool puck_radius_ok = c.number("pucks.radius_m", s.pucks.radius_m, 0, 1, true);
  const bool pucks_ok = puck_count_ok && puck_radius_ok;
  if (arena_ok && pucks_ok) {
    const double r = s.pucks.radius_m;
    if (s.pucks.layout == PuckLayout::kGrid) {
      int cols = 0, rows = 0;
      grid_shape(s.pucks.count, cols, rows);
      const double pitch = std::min(s.arena.width_m / (cols + 1), s.arena.height_m / (rows + 1));
      if (pitch < 2.0 * r) {
        // The layout's grid is near square (grid_shape), so the bound is the largest count whose grid fits,
        // not the arena's rectangle of cells.
        int most = s.pucks.count - 1;
        for (; most > 0; --most) {
          int c2 = 0, r2 = 0;
          grid_shape(most, c2, r2);
          if (std::min(s.arena.width_m / (c2 + 1), s.arena.height_m / (r2 + 1)) >= 2.0 * r) break;
        }
        problems.add("pucks.count", fmt::format("{}", s.pucks.count),
                     fmt::format("more pucks than fit on the layout's {} x {} grid in a {} x {} m arena with radius "
                                 "{} m (at most {})",
                                 cols, rows, s.arena.width_m, s.arena.height_m, r, most));
      }
    } else if (s.pucks.count * std::numbers::pi * r * r > 0.4 * area) {
      // Random sequential placement jams near 55% cover; 40% keeps it quick and sure.
      problems.add("pucks.count", fmt::format("{}", s.pucks.count),
                   "more pucks than fit a random layout (their discs may cover at most 40% of the arena)");
    }
  }

  const double R = s.robots.radius_m;
  const bool robot_count_ok = c.integer("robots.count", s.robots.count, 1, 100000);
  const bool robot_radius_ok = c.number("robots.radius_m", R, 0, 1, true);
  const bool robots_ok = robot_count_ok && robot_radius_ok;
  c.number("robots.wheel_base_m", s.robots.wheel_base_m, 0, 10, true);
  c.number("robots.max_wheel_speed_mps", s.robots.max_wheel_speed_mps, 0, 100, true);
  if (c.number("robots.speed_mps", s.robots.speed_mps, 0, 100, true) &&
      std::isfinite(s.robots.max_wheel_speed_mps) && s.robots.speed_mps > s.robots.max_wheel_speed_mps)
    problems.add("robots.speed_mps", fmt::format("{}", s.robots.speed_mps),
                 fmt::format("must not exceed robots.max_wheel_speed_mps = {}", s.robots.max_wheel_speed_mps));
  if (arena_ok && robots_ok) {
    if (2 * R >= s.arena.width_m || 2 * R >= s.arena.height_m)
      problems.add("robots.radius_m", fmt::format("{}", R), "a robot must fit inside the arena");
    else if (s.robots.initial_poses.empty() && s.robots.count * std::numbers::pi * R * R > 0.4 * area)
      problems.add("robots.count", fmt::format("{}", s.robots.count),
                   "more robots than fit at random (their discs may cover at most 40% of the arena)");
    if (!s.robots.initial_poses.empty() &&
        static_cast<int>(s.robots.initial_poses.size()) != s.robots.count)
      problems.add("robots.pose", fmt::format("{} poses", s.robots.initial_poses.size()),
                   fmt::format("must give one pose per robot (robots.count = {})", s.robots.count));
    for (std::size_t i = 0; i < s.robots.initial_poses.size(); ++i) {
      const Pose& p = s.robots.initial_poses[i];
      const std::string key = fmt::format("robots.pose[{}]", i);
      c.number(key + ".theta_deg", p.theta_rad * 180.0 / std::numbers::pi, -1e6, 1e6);
      if (!(p.x_m >= R && p.x_m <= s.arena.width_m - R))
        problems.add(key + ".x_m", fmt::format("{}", p.x_m),
                     fmt::format("the robot must lie inside the arena: x in [{}, {}]", R, s.arena.width_m - R));
      if (!(p.y_m >= R && p.y_m <= s.arena.height_m - R))
        problems.add(key + ".y_m", fmt::format("{}", p.y_m),
                     fmt::format("the robot must lie inside the arena: y in [{}, {}]", R, s.arena.height_m - R));
      for (std::size_t j = 0; j < i; ++j) {
        const Pose& q = s.robots.initial_poses[j];
        if (std::hypot(p.x_m - q.x_m, p.y_m - q.y_m) < 2 * R)
          problems.add(key, fmt::format("({}, {})", p.x_m, p.y_m),
                       fmt::format("overlaps robots.pose[{}]: centres must be at least 2 R = {} m apart", j, 2 * R));
      }
    }
  }

  for (int k = 0; k < kSectors; ++k)
    c.number(fmt::format("sensors.sector_centres_deg[{}]", k), s.sensors.sector_centres_deg[k], -180, 180);
  c.number("sensors.sector_width_deg", s.sensors.sector_width_deg, 0, 180, true, true);
  c.number("sensors.ir_range_m", s.sensors.ir_range_m, 0, kBig);

  c.number("gripper.scoop_tolerance_m", s.gripper.scoop_tolerance_m, 0, 1);
  c.number("gripper.mouth_half_width_m", s.gripper.mouth_half_width_m, 0, 1);
  c.number("gripper.microswitch_tolerance_m", s.gripper.microswitch_tolerance_m, 0, 1);

  const double dt = s.motion.dt_s;
  if (c.number("motion.dt_s", dt, 0, 1, true)) {
    c.multiple_of_dt("motion.decision_period_s", s.motion.decision_period_s, dt);
    c.multiple_of_dt("measure.record_period_s", s.measure.record_period_s, dt);
    if (s.behaviour.backup_s > 0) c.multiple_of_dt("behaviour.backup_s", s.behaviour.backup_s, dt);
  }
  c.number("motion.decision_period_s", s.motion.decision_period_s, 0, 3600, true);
  c.number("motion.k_x", s.motion.gains.k_x, 0, kBig);
  c.number("motion.k_y", s.motion.gains.k_y, 0, kBig);
  c.number("motion.k_theta", s.motion.gains.k_theta, 0, kBig);
  c.number("motion.reanchor_distance_m", s.motion.reanchor_distance_m, 0, kBig, true);

  c.number("behaviour.turn_rate_radps", s.behaviour.turn_rate_radps, 0, 100, true);
  c.number("behaviour.extra_turn_max_deg", s.behaviour.extra_turn_max_deg, 0, 360);
  c.number("behaviour.backup_s", s.behaviour.backup_s, 0, 3600);
  c.number("behaviour.heading_tolerance_deg", s.behaviour.heading_tolerance_deg, 0, 180);
  c.number("behaviour.turn_back_deg", s.behaviour.turn_back_deg, 0, 180, true);
  c.number("behaviour.reached_heading_rad", s.behaviour.reached_heading_rad, 0, std::numbers::pi, true);

  c.number("measure.cluster_distance_m", s.measure.cluster_distance_m, 0, kBig, true);
  c.number("measure.record_period_s", s.measure.record_period_s, 0, 1e6, true);
  c.integer("measure.max_minutes", s.measure.max_minutes, 0, 10000000);

  if (!is_controller(s.controller))
    problems.add("controller", s.controller, fmt::format("one of {}", fmt::join(controller_names(), ", ")));
  problems.throw_if_any();
  validate(s.network);
}

}  // namespace stigmergy
