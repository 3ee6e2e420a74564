#include "experiment/calibration_runs.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include "stigmergy/statistics.hpp"

namespace stigmergy {

namespace {

// The Kaplan-Meier median minutes of a setting's runs (right-censored at the cap), the cap when it lies beyond
// (issue 25: "a median beyond the cap counts as the cap").
double median_minutes(const std::vector<CalibrationRun>& runs, int cap) {
  std::vector<Observation> obs;
  for (const CalibrationRun& r : runs)
    obs.push_back({static_cast<double>(r.minutes_to_single_cluster.value_or(r.minutes_recorded)),
                   r.minutes_to_single_cluster.has_value()});
  return km_median(kaplan_meier(obs)).value_or(static_cast<double>(cap));
}

}  // namespace

std::vector<int> setting_minutes(const Calibration& c, int setting) {
  std::set<int> minutes;
  for (const CalibrationTarget& t : c.targets)
    if (t.setting == setting && (t.statistic == Statistic::kClustersAt || t.statistic == Statistic::kLargestAt))
      minutes.insert(t.minute);
  return {minutes.begin(), minutes.end()};
}

CalibrationRun compact_run(const SweepRun& run, const std::vector<int>& minutes) {
  CalibrationRun r;
  r.done = true;
  r.minutes_to_single_cluster = run.minutes_to_single_cluster;
  r.minutes_recorded = static_cast<int>(run.clusters.size()) - 1;
  for (int m : minutes) {
    const std::size_t k = std::min<std::size_t>(static_cast<std::size_t>(m), run.clusters.size() - 1);
    r.clusters_at.push_back(run.clusters[k]);
    r.largest_at.push_back(run.largest[k]);
  }
  r.steps = run.steps;
  r.wall_s = run.wall_s;
  r.cpu_s = run.cpu_s;
  return r;
}

double target_value(const Calibration& c, const CalibrationTarget& t, const ParticleRuns& runs) {
  const int cap = c.settings[t.setting].max_minutes;
  const std::vector<CalibrationRun>& at = runs[t.setting];
  switch (t.statistic) {
    case Statistic::kMedianMinutes:
      return median_minutes(at, cap);
    case Statistic::kRatio:
      return median_minutes(at, cap) / median_minutes(runs[t.denominator], c.settings[t.denominator].max_minutes);
    case Statistic::kClustersAt:
    case Statistic::kLargestAt: {
      const std::vector<int> minutes = setting_minutes(c, t.setting);
      const std::size_t k = static_cast<std::size_t>(
          std::lower_bound(minutes.begin(), minutes.end(), t.minute) - minutes.begin());
      std::vector<double> values;
      for (const CalibrationRun& r : at)
        values.push_back(t.statistic == Statistic::kClustersAt ? r.clusters_at[k] : r.largest_at[k]);
      return percentile(values, 0.5);
    }
    case Statistic::kShareCompleted: {
      int completed = 0;
      for (const CalibrationRun& r : at) completed += r.minutes_to_single_cluster ? 1 : 0;
      return static_cast<double>(completed) / static_cast<double>(at.size());
    }
  }
  return 0.0;
}

double target_distance(const CalibrationTarget& t, double simulated) {
  const double z = (simulated - t.observed) / t.scale;
  return z * z;
}

int setting_horizon(const Calibration& c, int setting, double epsilon) {
  const int cap = c.settings[setting].max_minutes;
  if (!std::isfinite(epsilon)) return cap;
  double horizon = cap;
  int minutes = 0;
  for (const CalibrationTarget& t : c.targets) {
    if (t.setting != setting) continue;
    if (t.statistic == Statistic::kShareCompleted) return cap;
    if (t.statistic == Statistic::kClustersAt || t.statistic == Statistic::kLargestAt) minutes = std::max(minutes, t.minute);
    if (t.statistic == Statistic::kMedianMinutes) horizon = std::min(horizon, t.observed + t.scale * std::sqrt(epsilon));
  }
  return std::clamp(std::max(static_cast<int>(std::ceil(horizon)), minutes), 1, cap);
}

bool target_ready(const CalibrationTarget& t, int settings) {
  return t.setting < settings && (t.statistic != Statistic::kRatio || t.denominator < settings);
}

}  // namespace stigmergy
