// What an experiment's runs are, before any runs: the design, every point's scenario and every run's seed, the
// journal header that ties a journal to them, and which runs a shard holds. Every rank of an MPI job and every
// shard of a job array makes the same plan from the same experiment, and merge remakes it.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "experiment/sweep_journal.hpp"
#include "experiment/sweep_runner.hpp"
#include "stigmergy/sweep.hpp"

namespace stigmergy {

struct SweepPlan {
  Design design;
  std::vector<Scenario> scenarios;               // by point, validated
  std::vector<std::vector<std::uint64_t>> seeds;  // [point][replicate]
  int points = 0;
  int replicates = 0;
  std::string fingerprint;  // experiment_fingerprint
  int total_runs() const { return points * replicates; }
};

// Throws InputError naming the design point whose values make an invalid scenario.
SweepPlan make_plan(const Experiment& e);

// The header of the journal of `shard` ({0, 0}: the whole sweep).
JournalHeader journal_header(const Experiment& e, const SweepPlan& plan, const Shard& shard, const std::string& recipe);

// A run's place in the sweep's order: replicate-major, so that every prefix of the work (and every shard)
// mixes all points; an interrupted sweep then has some runs of each, and the ETA by count is fair.
inline int run_order(const SweepPlan& plan, int point, int replicate) { return replicate * plan.points + point; }

// Whether the run belongs to the shard (every run belongs to {0, 0}).
inline bool in_shard(const SweepPlan& plan, const Shard& shard, int point, int replicate) {
  return shard.count == 0 || run_order(plan, point, replicate) % shard.count == shard.index - 1;
}

// The shard's runs in the sweep's order, leaving out those `done` ([point][replicate]) marks.
std::vector<RunTask> shard_tasks(const SweepPlan& plan, const Shard& shard,
                                 const std::vector<std::vector<bool>>& done);

// "K/N", as the command line writes it.
std::string to_string(const Shard& shard);

}  // namespace stigmergy
