// The run record (stigmergy/run_record.hpp) is the one definition of run.json: `stigmergy run --out` and the
// viewer's --out write exactly its fields, in its order, with its values (the viewer adding only its own four),
// and run_record() takes them from a run's result. Python's Outcome is checked against the command line's
// run.json in python/tests/test_simulation.py.
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli.hpp"
#include "stigmergy/experiment.hpp"
#include "stigmergy/run_record.hpp"
#include "stigmergy/staged_output.hpp"
#include "view/model/live_run.hpp"
#include "view/model/view_output.hpp"

namespace stigmergy {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> keys_of(const nlohmann::ordered_json& j) {
  std::vector<std::string> keys;
  for (const auto& [key, value] : j.items()) keys.push_back(key);
  return keys;
}

nlohmann::ordered_json read_json(const fs::path& path) { return nlohmann::ordered_json::parse(testing::read_file(path)); }

Scenario short_rules_run() {
  Scenario s = paper_scenario();
  s.controller = "rules";
  s.seed = 5;
  s.measure.max_minutes = 3;
  return s;
}

class RunRecordTest : public testing::CliTest {};

TEST(RunRecord, IsBuiltFromARunsResult) {
  RunResult result;
  result.minutes = {{0, 20, 1}, {1, 12, 4}, {2, 9, 6}};
  result.minutes_to_single_cluster = std::nullopt;
  result.counters = {3, 2, 40, 5};
  result.steps = 12000;
  const RunRecord r = run_record(result);
  EXPECT_FALSE(r.minutes_to_single_cluster);
  EXPECT_EQ(r.minutes_recorded, 2);
  EXPECT_EQ(r.final_clusters, 9);
  EXPECT_EQ(r.final_largest_cluster, 6);
  EXPECT_EQ(r.counters.pickups, 3);
  EXPECT_EQ(r.counters.robot_contacts, 5);
  EXPECT_EQ(r.steps, 12000);
  const nlohmann::ordered_json j = outcome_json(r);
  EXPECT_TRUE(j["minutes_to_single_cluster"].is_null());
  EXPECT_EQ(j["drops"], 2);
  EXPECT_EQ(j["wall_contacts"], 40);
  // The outcome's fields are outcome_fields(), in its order.
  std::vector<std::string> names;
  for (const OutcomeField& f : outcome_fields()) names.emplace_back(f.name);
  EXPECT_EQ(keys_of(j), names);
  result.minutes_to_single_cluster = 2;
  EXPECT_EQ(outcome_json(run_record(result))["minutes_to_single_cluster"], 2);
}

// run.json from the command line and from the viewer: the record's fields, in its order, with the values the
// same run gives in process; the viewer adds "written_by", "finished", "edited" and "edits", and nothing else.
TEST_F(RunRecordTest, TheCommandLineAndTheViewerWriteTheOneRecord) {
  const Scenario s = short_rules_run();
  const RunResult result = run_experiment(s);
  const nlohmann::ordered_json expected = run_json(s, run_record(result));

  const testing::CliResult cli = testing::run_cli(
      {"run", "--controller", "rules", "--seed", "5", "--max-minutes", "3", "--no-figures", "--out",
       (scratch_ / "ran").string()},
      scratch_);
  ASSERT_EQ(cli.status, 0) << cli.err;
  const nlohmann::ordered_json ran = read_json(scratch_ / "ran" / "run.json");
  EXPECT_EQ(keys_of(ran), keys_of(expected));
  EXPECT_EQ(ran["scenario"], expected["scenario"]);
  EXPECT_EQ(ran.dump(), expected.dump());

  view::LiveRun live(s, true, 50);
  while (!live.finished()) live.advance_minutes(1);
  {
    StagedOutput staged((scratch_ / "viewed").string());
    view::write_view_output(live, staged);
  }
  nlohmann::ordered_json viewed = read_json(scratch_ / "viewed" / "run.json");
  std::vector<std::string> own;
  for (const char* key : {"written_by", "finished", "edited", "edits"}) {
    ASSERT_TRUE(viewed.contains(key)) << key;
    own.emplace_back(key);
  }
  const std::vector<std::string> all = keys_of(viewed);
  ASSERT_GE(all.size(), own.size());
  EXPECT_EQ(std::vector<std::string>(all.end() - static_cast<std::ptrdiff_t>(own.size()), all.end()), own);
  for (const std::string& key : own) viewed.erase(key);
  EXPECT_EQ(viewed.dump(), ran.dump());
}

}  // namespace
}  // namespace stigmergy
