#include "view/model/view_output.hpp"

#include <filesystem>

#include <fmt/format.h>

#include "stigmergy/outputs.hpp"

namespace stigmergy::view {

std::string view_minutes_csv(const LiveRun& run) {
  if (!run.edited()) return minutes_csv(run.minutes());
  std::string out = "minute,clusters,largest_cluster,edited\n";
  const int first = run.first_edited_minute();
  for (const MinuteRecord& m : run.minutes())
    out += fmt::format("{},{},{},{}\n", m.minute, m.clusters, m.largest_cluster,
                       first >= 0 && m.minute >= first ? 1 : 0);
  return out;
}

void write_view_output(const LiveRun& run, StagedOutput& staged) {
  namespace fs = std::filesystem;
  const fs::path dir(staged.dir());
  const Scenario& s = run.scenario();
  const World& w = run.world();
  const MinuteRecord& last = run.minutes().back();
  nlohmann::ordered_json j;
  j["scenario"] = to_json(s);
  j["controller"] = s.controller;
  j["robots"] = s.robots.count;
  j["seed"] = s.seed;
  j["minutes_to_single_cluster"] =
      run.minutes_to_single_cluster() ? nlohmann::ordered_json(*run.minutes_to_single_cluster()) : nullptr;
  j["minutes_recorded"] = last.minute;
  j["final_clusters"] = last.clusters;
  j["final_largest_cluster"] = last.largest_cluster;
  j["pickups"] = w.counters.pickups;
  j["drops"] = w.counters.drops;
  j["wall_contacts"] = w.counters.wall_contacts;
  j["robot_contacts"] = w.counters.robot_contacts;
  j["steps"] = w.step;
  j["written_by"] = "stigmergy view";
  j["finished"] = run.finished();
  j["edited"] = run.edited();
  nlohmann::ordered_json edits = nlohmann::ordered_json::array();
  for (const Edit& e : run.edits())
    edits.push_back({{"time_s", e.time_s}, {"step", e.step}, {"what", e.robot ? "robot" : "puck"}, {"index", e.index},
                     {"x_m", e.x_m}, {"y_m", e.y_m}});
  j["edits"] = std::move(edits);
  write_file_atomic((dir / "minutes.csv").string(), view_minutes_csv(run));
  write_file_atomic((dir / "pucks.csv").string(), run.pucks_csv());
  write_file_atomic((dir / "robots.csv").string(), run.robots_csv());
  if (run.trajectory_steps() > 0) {
    write_file_atomic((dir / "trajectory.csv").string(), run.replay().trajectory_csv());
    write_file_atomic((dir / "puck_events.csv").string(), run.replay().puck_events_csv());
  }
  write_file_atomic((dir / "run.json").string(), j.dump(2) + "\n");
  // A report.html or snapshots of an earlier run in DIR belong to that run: `stigmergy plot DIR` redraws.
  staged.commit([](const std::string& name) {
    return name == "report.html" || name.rfind("snapshot-", 0) == 0 || name.rfind("curves.", 0) == 0;
  });
}

}  // namespace stigmergy::view
