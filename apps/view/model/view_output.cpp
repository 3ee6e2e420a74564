#include "view/model/view_output.hpp"

#include <fmt/format.h>

#include "stigmergy/outputs.hpp"
#include "stigmergy/run_record.hpp"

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
  // `stigmergy run`'s run.json, and what only the viewer knows.
  nlohmann::ordered_json j = run_json(run.scenario(), run_record(run.result()));
  j["written_by"] = "stigmergy view";
  j["finished"] = run.finished();
  j["edited"] = run.edited();
  nlohmann::ordered_json edits = nlohmann::ordered_json::array();
  for (const Edit& e : run.edits())
    edits.push_back({{"time_s", e.time_s}, {"step", e.step}, {"what", e.robot ? "robot" : "puck"}, {"index", e.index},
                     {"x_m", e.x_m}, {"y_m", e.y_m}});
  j["edits"] = std::move(edits);
  RunFiles files;
  files.minutes_csv = view_minutes_csv(run);
  files.pucks_csv = run.pucks_csv();
  files.robots_csv = run.robots_csv();
  if (run.trajectory_steps() > 0) {
    files.trajectory_csv = run.replay().trajectory_csv();
    files.puck_events_csv = run.replay().puck_events_csv();
  }
  write_run_files(staged.dir(), j, files);
  // A report.html or snapshots of an earlier run in DIR belong to that run: `stigmergy plot DIR` redraws.
  staged.commit([](const std::string& name) {
    return name == "report.html" || name.rfind("snapshot-", 0) == 0 || name.rfind("curves.", 0) == 0;
  });
}

}  // namespace stigmergy::view
