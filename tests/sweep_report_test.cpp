// A grid's main effects (main_effects.csv) and the interaction of the two factors ranked first
// (interaction.csv), on synthetic runs whose restricted means are worked by hand.
#include "report/sweep_report.hpp"

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cli.hpp"
#include "render/csv.hpp"
#include "stigmergy/sweep.hpp"

namespace stigmergy {
namespace {

// Every run reaches one cluster before the cap, so each restricted mean is the plain mean of its minutes.
// minutes = 10 + 40 (immune) + 20 (one robot) + 1 (0.05 m/s): the controller moves the pooled restricted mean
// by 40 minutes, the robots by 20, the speed by 1.
constexpr const char* kGrid =
    "replicates = 2\nmax_minutes = 100\n"
    "[[factor]]\nkey = \"robots.speed_mps\"\nvalues = [0.05, 0.08]\n"
    "[[factor]]\nkey = \"controller\"\nvalues = [\"rules\", \"immune\"]\n"
    "[[factor]]\nkey = \"robots.count\"\nvalues = [2, 1]\n";

int minutes_at(const DesignPoint& p) {
  return 10 + (to_string(p.values[1]) == "immune" ? 40 : 0) + (to_string(p.values[2]) == "1" ? 20 : 0) +
         (to_string(p.values[0]) == "0.05" ? 1 : 0);
}

int ten_minutes(const DesignPoint&) { return 10; }

SweepRuns runs_of(const Design& d, int replicates, int (*minutes)(const DesignPoint&)) {
  SweepRuns runs(d.points.size());
  for (const DesignPoint& p : d.points)
    for (int r = 0; r < replicates; ++r) {
      SweepRun run;
      run.point = p.index;
      run.replicate = r;
      run.minutes_to_single_cluster = minutes(p);
      run.clusters.assign(static_cast<std::size_t>(*run.minutes_to_single_cluster) + 1, 2);
      run.clusters.back() = 1;
      run.largest.assign(run.clusters.size(), 25);
      runs[p.index].push_back(run);
    }
  return runs;
}

SweepFiles files_of(const std::string& experiment, int replicates, int (*minutes)(const DesignPoint&)) {
  const Experiment e = parse_experiment(experiment, "e.toml");
  const Design d = make_design(e);
  return make_sweep_files(e, d, runs_of(d, replicates, minutes));
}

Csv parse_csv(const std::string& text, const std::string& name) {
  const std::string path = ::testing::TempDir() + name;
  testing::write_file(path, text);
  return read_csv(path);
}

TEST(SweepReport, AGridRanksItsFactorsByTheRangeOfThePooledRestrictedMean) {
  const SweepFiles files = files_of(kGrid, 2, minutes_at);
  // Values in the drawn order: numbers sorted, so robots.count's 1 comes before its 2.
  EXPECT_EQ(files.main_effects_csv,
            "rank,factor,levels,rmst_range_minutes,fastest_value,fastest_rmst_minutes,slowest_value,"
            "slowest_rmst_minutes\n"
            "1,controller,2,40,rules,20.5,immune,60.5\n"
            "2,robots.count,2,20,2,30.5,1,50.5\n"
            "3,robots.speed_mps,2,1,0.08,40,0.05,41\n");
}

TEST(SweepReport, TheInteractionIsTheFirstAgainstTheSecondTheOthersPooled) {
  const SweepFiles files = files_of(kGrid, 2, minutes_at);
  const Csv csv = parse_csv(files.interaction_csv, "sweep_report_test-interaction.csv");
  // response.csv's columns, so that the response figures' code draws it.
  EXPECT_EQ(files.interaction_csv.substr(0, files.interaction_csv.find('\n')),
            files.response_csv.substr(0, files.response_csv.find('\n')));
  ASSERT_EQ(csv.rows.size(), 4u);
  const int factor = csv.column("factor"), value = csv.column("value"), group = csv.column("group");
  const int x = csv.column("x"), runs = csv.column("runs"), median = csv.column("median_minutes");
  const int rmst = csv.column("rmst_minutes");
  // One line per value of robots.count (in its drawn order), controller on the x axis, the speed pooled:
  // rules with 1 robot is 30 or 31 minutes, two runs of each.
  const std::vector<std::vector<std::string>> expected{
      {"controller", "rules", "0", "robots.count = 1", "4", "30", "30.5"},
      {"controller", "immune", "1", "robots.count = 1", "4", "70", "70.5"},
      {"controller", "rules", "0", "robots.count = 2", "4", "10", "10.5"},
      {"controller", "immune", "1", "robots.count = 2", "4", "50", "50.5"}};
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const auto& r = csv.rows[i];
    EXPECT_EQ((std::vector<std::string>{r[factor], r[value], r[x], r[group], r[runs], r[median], r[rmst]}), expected[i])
        << "row " << i;
  }
}

TEST(SweepReport, NoInteractionWithOneFactorOfTwoValuesAndNoneOutsideAGrid) {
  const SweepFiles f1 = files_of(
      "replicates = 2\nmax_minutes = 100\n"
      "[[factor]]\nkey = \"controller\"\nvalues = [\"rules\", \"immune\"]\n"
      "[[factor]]\nkey = \"robots.count\"\nvalues = [2]\n",
      1, ten_minutes);
  EXPECT_TRUE(f1.interaction_csv.empty());
  EXPECT_NE(f1.main_effects_csv.find("\n2,robots.count,1,0,"), std::string::npos) << f1.main_effects_csv;
  const SweepFiles f2 = files_of(
      "design = \"one-at-a-time\"\nreplicates = 1\nmax_minutes = 100\n"
      "[[factor]]\nkey = \"controller\"\nvalues = [\"rules\", \"immune\"]\n"
      "[[factor]]\nkey = \"robots.count\"\nvalues = [1, 2]\n",
      1, ten_minutes);
  EXPECT_TRUE(f2.interaction_csv.empty());
  EXPECT_TRUE(f2.main_effects_csv.empty());
  EXPECT_FALSE(f2.response_csv.empty());
}

}  // namespace
}  // namespace stigmergy
