// Scaled scenarios and the speed measurement behind `stigmergy bench`.
#include <chrono>
#include <cmath>

#include "stigmergy/experiment.hpp"
#include "stigmergy/step.hpp"

namespace stigmergy {

Scenario scale_to_robots(const Scenario& base, int robots) {
  Scenario s = base;
  const double factor = static_cast<double>(robots) / base.robots.count;
  s.robots.count = robots;
  s.robots.initial_poses.clear();
  s.arena.width_m = base.arena.width_m * std::sqrt(factor);
  s.arena.height_m = base.arena.height_m * std::sqrt(factor);
  s.pucks.count = static_cast<int>(std::lround(base.pucks.count * factor));
  return s;
}

double measure_speed(const Scenario& s, double sim_seconds, std::uint64_t run, int threads) {
  World w = make_world(s, run);
  StepThreads team(threads);
  const auto steps = static_cast<std::int64_t>(std::llround(sim_seconds / s.motion.dt_s));
  const auto start = std::chrono::steady_clock::now();
  for (std::int64_t k = 0; k < steps; ++k) step(s, w, team);
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return static_cast<double>(s.robots.count) * w.time_s / wall_s;
}

}  // namespace stigmergy
