// One run of an experiment: the world stepped until one cluster or the cap, recorded every minute.
// Like ARGoS's loop functions, this owns the measurement; controllers never see it.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "stigmergy/clusters.hpp"
#include "stigmergy/invariants.hpp"
#include "stigmergy/world.hpp"

namespace stigmergy {

struct MinuteRecord {
  int minute = 0;
  int clusters = 0;
  int largest_cluster = 0;
};

struct RunOptions {
  std::uint64_t run = 0;  // the run number: with scenario.seed it derives every generator
  // Threads that each step's per-robot stages are spread over (StepThreads): the same bits for any number,
  // in [1, kMaxThreads]. Worth more than 1 from a few hundred robots on.
  int threads = 1;
  // Check the world's invariants after every step; a violation throws InvariantViolation. On by default in
  // Debug builds (the sanitizer suite runs every test with it), off in Release for speed.
  bool check_invariants = kInvariantsByDefault;
  // Called at minute 0 and at every record, after the count (pucks.csv, snapshots, replays).
  std::function<void(const World&, const MinuteRecord&)> on_record;
  // Called once on the fresh world, before the first step: attach observers to its controllers (--trace).
  std::function<void(World&)> on_start;
  // Called at time 0 and after every `observe_every_steps` physics steps, between steps, never inside one
  // (the replay's robot poses every second). 0 or no function: never.
  int observe_every_steps = 0;
  std::function<void(const World&)> on_observe;
};

struct RunResult {
  std::vector<MinuteRecord> minutes;
  std::optional<int> minutes_to_single_cluster;  // empty: censored at the cap
  Counters counters;
  std::int64_t steps = 0;
  double simulated_s = 0.0;
};

RunResult run_experiment(const Scenario& s, const RunOptions& options = {});

}  // namespace stigmergy

namespace stigmergy {

// The same densities with more robots: arena area and puck count scaled by robots / base.robots.count
// (for benchmarks of how the cost per robot grows).
Scenario scale_to_robots(const Scenario& base, int robots);

// Simulated robot-seconds per wall-clock second of `sim_seconds` of stepping (SPEC 8) on `threads`
// threads, one measurement.
double measure_speed(const Scenario& s, double sim_seconds, std::uint64_t run = 0, int threads = 1);

}  // namespace stigmergy
