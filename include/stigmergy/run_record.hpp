// What one run produced, defined once for every front end: run.json's fields and the files of a run directory.
// `stigmergy run --out`, `stigmergy view --out`, Python's Outcome and run_many, and the run's report.html all
// take them from here; the viewer adds only its own fields ("written_by", "finished", "edited", "edits"). A new
// counter is one new line in run_record.cpp.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "stigmergy/experiment.hpp"

namespace stigmergy {

// The outcome of a run, as run.json records it.
struct RunRecord {
  std::optional<int> minutes_to_single_cluster;  // empty: censored at the cap
  int minutes_recorded = 0;                      // the last record's minute
  int final_clusters = 0;
  int final_largest_cluster = 0;
  Counters counters;       // since time 0
  std::int64_t steps = 0;  // physics steps since time 0
};

// From a run's result (run_experiment, run_world, or the viewer's run so far); it has at least minute 0.
RunRecord run_record(const RunResult& result);

// run.json's outcome fields, in its order, each with what it means (Python documents its Outcome with these).
struct OutcomeField {
  const char* name;
  const char* meaning;
};
const std::vector<OutcomeField>& outcome_fields();

// The outcome fields as JSON, in outcome_fields()' order (minutes_to_single_cluster null when censored).
nlohmann::ordered_json outcome_json(const RunRecord& r);

// run.json: the effective scenario (to_json), its controller, robots and seed, then the outcome fields.
nlohmann::ordered_json run_json(const Scenario& s, const RunRecord& r);

// The record files of a run directory besides run.json, as the run made them.
struct RunFiles {
  std::string minutes_csv;
  std::string pucks_csv;
  std::string robots_csv;
  std::string trajectory_csv;   // empty: no replay record (a trajectory period of 0), and no puck_events.csv
  std::string puck_events_csv;
};

// Writes run.json (`run`, indented as every run.json is) and the record files into `dir` (the staging directory
// of --out), each atomically (write_file_atomic).
void write_run_files(const std::string& dir, const nlohmann::ordered_json& run, const RunFiles& files);

}  // namespace stigmergy
