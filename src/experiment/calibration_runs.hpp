// A calibration's runs and what its targets read of them: one particle's runs at each setting, kept compact (the
// outcome and the median curve's values at the minutes its targets ask for, not every minute), and each target's
// simulated value and share of the distance, computed as reproduce's claims compute theirs.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "experiment/sweep_journal.hpp"
#include "stigmergy/calibration.hpp"

namespace stigmergy {

struct CalibrationRun {
  bool done = false;  // simulated (or found in the journal)
  std::optional<int> minutes_to_single_cluster;  // empty: censored at the cap
  int minutes_recorded = 0;                      // the last minute recorded
  // The clusters and the largest cluster at each of setting_minutes(), a run that ended earlier holding its
  // final record (as claims.md reads Fig. 5).
  std::vector<int> clusters_at, largest_at;
  std::int64_t steps = 0;
  double wall_s = 0.0, cpu_s = 0.0;  // for the cost figures; never in the result files
};

// The minutes the targets of `setting` read (clusters_at, largest_at), ascending, each once.
std::vector<int> setting_minutes(const Calibration& c, int setting);

// A finished run of the runner as the calibration keeps it.
CalibrationRun compact_run(const SweepRun& run, const std::vector<int>& minutes);

// One particle's runs: [setting][replicate].
using ParticleRuns = std::vector<std::vector<CalibrationRun>>;

// The target's simulated value from the particle's runs (every run of its settings done):
// median_minutes, the Kaplan-Meier median of the minutes to one cluster, the cap when it is beyond the cap;
// ratio, the numerator's median over the denominator's, each so; clusters_at and largest_at, the median of the
// replicates' values at the minute (Hyndman and Fan's definition 7, as claims.md reads the median curve);
// share_completed, the share of the replicates that reach one cluster.
double target_value(const Calibration& c, const CalibrationTarget& t, const ParticleRuns& runs);

// ((simulated - observed) / scale)^2.
double target_distance(const CalibrationTarget& t, double simulated);

// Whether every setting the target reads is among the first `settings` (those simulated so far).
bool target_ready(const CalibrationTarget& t, int settings);

// How long the runs of `setting` need to go at tolerance `epsilon` (the cap when it is infinite): a median
// target of the setting adds more than epsilon once its median lies beyond observed + scale sqrt(epsilon), and
// the Kaplan-Meier median up to a minute does not depend on what happens after it, so runs stopped there give
// the same median when it is at most that minute, and "beyond the cap" (a rejection either way) when it is not.
// At least the minutes the setting's clusters_at and largest_at targets read; the cap with a share_completed
// target (it needs the whole run). The same for every particle: the runs stay common random numbers, each a
// prefix of its run to the cap.
int setting_horizon(const Calibration& c, int setting, double epsilon);

}  // namespace stigmergy
