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
  // The cap in simulated minutes instead of scenario.measure.max_minutes (Python's Simulation.run).
  std::optional<int> max_minutes;
};

struct RunResult {
  std::vector<MinuteRecord> minutes;
  std::optional<int> minutes_to_single_cluster;  // empty: censored at the cap
  Counters counters;
  std::int64_t steps = 0;
  double simulated_s = 0.0;
};

RunResult run_experiment(const Scenario& s, const RunOptions& options = {});

// Many runs on worker threads (Python's run_many): each scenario run as `stigmergy run` runs it (run number
// 0), the results in the order of the scenarios whatever the number of threads.
struct ManyOptions {
  int threads = 1;
  bool check_invariants = kInvariantsByDefault;
  // Called on the calling thread about every poll_period_s while the runs go on (Python checks for Ctrl-C
  // there); false stops them: no new run starts, and the runs under way stop at their next minute record.
  std::function<bool()> poll;
  double poll_period_s = 0.1;
};
struct ManyResult {
  std::vector<RunResult> runs;  // one per scenario; empty when stopped
  bool stopped = false;
};
// An exception in a run (an InvariantViolation) stops the others and is thrown here.
ManyResult run_many(const std::vector<Scenario>& scenarios, const ManyOptions& options = {});

// The same loop on a world that may already have been stepped (Python's Simulation.run): it steps `w` on
// until one cluster of all pucks or the cap, recording at every whole minute of simulated time from where
// the world stands (minute 0 only when it stands at time 0). The result's minutes are those recorded in
// this call; its counters, steps and time are the world's since time 0. run_experiment is make_world, then
// this: a fresh world gives exactly its records.
RunResult run_world(const Scenario& s, World& w, const RunOptions& options = {});

}  // namespace stigmergy

namespace stigmergy {

// The same densities with more robots: arena area and puck count scaled by robots / base.robots.count
// (for benchmarks of how the cost per robot grows).
Scenario scale_to_robots(const Scenario& base, int robots);

// Simulated robot-seconds per wall-clock second of `sim_seconds` of stepping (SPEC 8) on `threads`
// threads, one measurement.
double measure_speed(const Scenario& s, double sim_seconds, std::uint64_t run = 0, int threads = 1);

}  // namespace stigmergy
