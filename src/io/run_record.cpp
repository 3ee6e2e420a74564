#include "stigmergy/run_record.hpp"

#include <filesystem>

#include "stigmergy/outputs.hpp"

namespace stigmergy {

namespace {

// Every outcome field once: its name, what it means and its value. outcome_fields() and outcome_json() both
// read this list, so that a field cannot be in one and not the other.
template <class Visit>
void each_outcome_field(const RunRecord& r, Visit&& visit) {
  visit("minutes_to_single_cluster", "The minute all pucks first formed one cluster; none when censored at the cap.",
        r.minutes_to_single_cluster ? nlohmann::ordered_json(*r.minutes_to_single_cluster) : nlohmann::ordered_json());
  visit("minutes_recorded", "The last minute recorded.", r.minutes_recorded);
  visit("final_clusters", "Clusters at the last record.", r.final_clusters);
  visit("final_largest_cluster", "The largest cluster at the last record.", r.final_largest_cluster);
  visit("pickups", "Pucks taken (Rule 1), since time 0.", r.counters.pickups);
  visit("drops", "Pucks dropped (Rule 2), since time 0.", r.counters.drops);
  visit("wall_contacts", "Steps in which a robot touched a wall, summed over robots.", r.counters.wall_contacts);
  visit("robot_contacts", "Robot-robot contacts resolved.", r.counters.robot_contacts);
  visit("steps", "Physics steps since time 0.", r.steps);
}

}  // namespace

RunRecord run_record(const RunResult& result) {
  const MinuteRecord& last = result.minutes.back();
  RunRecord r;
  r.minutes_to_single_cluster = result.minutes_to_single_cluster;
  r.minutes_recorded = last.minute;
  r.final_clusters = last.clusters;
  r.final_largest_cluster = last.largest_cluster;
  r.counters = result.counters;
  r.steps = result.steps;
  return r;
}

const std::vector<OutcomeField>& outcome_fields() {
  static const std::vector<OutcomeField> fields = [] {
    std::vector<OutcomeField> out;
    each_outcome_field(RunRecord{}, [&](const char* name, const char* meaning, const auto&) {
      out.push_back({name, meaning});
    });
    return out;
  }();
  return fields;
}

nlohmann::ordered_json outcome_json(const RunRecord& r) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  each_outcome_field(r, [&](const char* name, const char*, const auto& value) { j[name] = value; });
  return j;
}

nlohmann::ordered_json run_json(const Scenario& s, const RunRecord& r) {
  nlohmann::ordered_json j;
  j["scenario"] = to_json(s);
  j["controller"] = s.controller;
  j["robots"] = s.robots.count;
  j["seed"] = s.seed;
  j.update(outcome_json(r));
  return j;
}

void write_run_files(const std::string& dir, const nlohmann::ordered_json& run, const RunFiles& files) {
  namespace fs = std::filesystem;
  const fs::path d(dir);
  write_file_atomic((d / "minutes.csv").string(), files.minutes_csv);
  write_file_atomic((d / "pucks.csv").string(), files.pucks_csv);
  write_file_atomic((d / "robots.csv").string(), files.robots_csv);
  if (!files.trajectory_csv.empty()) {
    write_file_atomic((d / "trajectory.csv").string(), files.trajectory_csv);
    write_file_atomic((d / "puck_events.csv").string(), files.puck_events_csv);
  }
  write_file_atomic((d / "run.json").string(), run.dump(2) + "\n");
}

}  // namespace stigmergy
