// One run: step until one cluster of all pucks or the cap, recording every simulated minute.
#include "stigmergy/experiment.hpp"

#include "stigmergy/invariants.hpp"
#include "stigmergy/step.hpp"

namespace stigmergy {

RunResult run_experiment(const Scenario& s, const RunOptions& options) {
  World w = make_world(s, options.run);
  return run_world(s, w, options);
}

RunResult run_world(const Scenario& s, World& w, const RunOptions& options) {
  auto check = [&] {
    if (options.check_invariants) {
      if (const std::string broken = check_invariants(s, w); !broken.empty()) throw InvariantViolation(broken);
    }
  };
  check();
  StepThreads threads(options.threads);
  if (options.on_start) options.on_start(w);
  RunResult result;
  const int n = s.pucks.count;
  const int cap = options.max_minutes.value_or(s.measure.max_minutes);
  const int observe_every = options.on_observe ? options.observe_every_steps : 0;
  const std::int64_t per_record = w.derived.steps_per_record;
  auto advance = [&](std::int64_t steps) {
    for (std::int64_t k = 0; k < steps; ++k) {
      step(s, w, threads);
      if (observe_every > 0 && w.step % observe_every == 0) options.on_observe(w);
      check();
    }
  };
  if (observe_every > 0 && w.step % observe_every == 0) options.on_observe(w);
  // A world stopped between records first steps on to the next whole minute.
  if (w.step % per_record != 0) advance(per_record - w.step % per_record);
  for (auto minute = static_cast<int>(w.step / per_record);; ++minute) {
    const ClusterCount c = count_clusters(s, w);
    const MinuteRecord record{minute, c.clusters, c.largest};
    result.minutes.push_back(record);
    if (options.on_record) options.on_record(w, record);
    if (c.clusters == 1 && c.largest == n) {
      result.minutes_to_single_cluster = minute;
      break;
    }
    if (minute >= cap) break;
    advance(per_record);
  }
  result.counters = w.counters;
  result.steps = w.step;
  result.simulated_s = w.time_s;
  return result;
}

}  // namespace stigmergy
