// One run: step until one cluster of all pucks or the cap, recording every simulated minute.
#include "stigmergy/experiment.hpp"

#include "stigmergy/invariants.hpp"
#include "stigmergy/step.hpp"

namespace stigmergy {

RunResult run_experiment(const Scenario& s, const RunOptions& options) {
  World w = make_world(s, options.run);
  StepThreads threads(options.threads);
  if (options.check_invariants) {
    if (const std::string broken = check_invariants(s, w); !broken.empty()) throw InvariantViolation(broken);
  }
  if (options.on_start) options.on_start(w);
  RunResult result;
  const int n = s.pucks.count;
  const int observe_every = options.on_observe ? options.observe_every_steps : 0;
  if (observe_every > 0) options.on_observe(w);
  for (int minute = 0;; ++minute) {
    if (minute > 0) {
      for (int k = 0; k < w.derived.steps_per_record; ++k) {
        step(s, w, threads);
        if (observe_every > 0 && w.step % observe_every == 0) options.on_observe(w);
        if (options.check_invariants) {
          if (const std::string broken = check_invariants(s, w); !broken.empty()) throw InvariantViolation(broken);
        }
      }
    }
    const ClusterCount c = count_clusters(s, w);
    const MinuteRecord record{minute, c.clusters, c.largest};
    result.minutes.push_back(record);
    if (options.on_record) options.on_record(w, record);
    if (c.clusters == 1 && c.largest == n) {
      result.minutes_to_single_cluster = minute;
      break;
    }
    if (minute >= s.measure.max_minutes) break;
  }
  result.counters = w.counters;
  result.steps = w.step;
  result.simulated_s = w.time_s;
  return result;
}

}  // namespace stigmergy
