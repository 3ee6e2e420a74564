// The result files of a sweep, computed from the finished runs alone (never from timing, workers or the order
// of arrival), so that they are byte-identical for any number of workers and after any resume.
#pragma once

#include <string>
#include <vector>

#include "experiment/sweep_journal.hpp"
#include "report/reproduce_report.hpp"
#include "stigmergy/sweep.hpp"

namespace stigmergy {

// runs[point][replicate], every run done.
using SweepRuns = std::vector<std::vector<SweepRun>>;

struct SweepFiles {
  std::string design_csv;   // one row per design point
  std::string runs_csv;     // one row per run
  std::string points_csv;   // per point: survival statistics of the minutes to one cluster
  std::string response_csv; // grid and one-at-a-time: the response to each factor, for the figures
  std::string effects_csv;  // Morris only: mu, mu*, sigma and mu*'s interval per factor and metric
  std::string claims_csv;   // claims = true only: the paper's claims at every combination of the other factors
  std::string main_effects_csv;  // grid only: each factor's range of the pooled restricted mean, ranked
  std::string interaction_csv;   // grid only: the two factors ranked first, together (response.csv's columns)
};

SweepFiles make_sweep_files(const Experiment& e, const Design& d, const SweepRuns& runs);

// The paper's settings (reproduce_design() order) among `points`: each (controller, robots) with its runs as
// reproduce's report takes them; a setting the points lack is marked not run.
std::vector<SettingRuns> reproduce_settings(const Experiment& e, const Design& d, const SweepRuns& runs,
                                            const std::vector<int>& points);

// A CSV field: quoted when it holds a comma, a quote or a line break.
std::string csv_field(const std::string& text);

}  // namespace stigmergy
