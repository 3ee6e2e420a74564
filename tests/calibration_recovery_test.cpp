// Parameter recovery on the simulator itself (issue 25): the simulator makes the targets at a known setting (its
// own runs, with seeds apart from the calibration's), the calibration is run on them, and the true value lies in
// the posterior's 90% interval for the parameter the targets identify, while a parameter they cannot see (the
// immune network's alpha, which Rules 1-5 never read) keeps its prior's spread. Small: 20 simulated minutes.
// The identified parameter is the scoop tolerance: under issue 22's capture model the time of two rules robots
// hardly depends on their speed (docs/sensitivity.md, section 3), but falls steeply with the tolerance.
#include <cmath>
#include <filesystem>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "experiment/sweep_runner.hpp"
#include "render/csv.hpp"
#include "stigmergy/calibration.hpp"
#include "stigmergy/statistics.hpp"
#include "test_world.hpp"

namespace stigmergy {
namespace {

namespace fs = std::filesystem;

constexpr double kTrueScoop = 0.012;
constexpr int kDataRuns = 8;

TEST(CalibrationRecovery, TheTrueScoopToleranceLiesInThePosteriorsNinetyPercentInterval) {
  // The data: Rules 1-5, two robots, a scoop tolerance of 12 mm; the median curve at 10 and 20 minutes and its
  // largest cluster.
  Scenario truth = paper_scenario();
  truth.controller = "rules";
  truth.robots.count = 2;
  truth.gripper.scoop_tolerance_m = kTrueScoop;
  truth.measure.max_minutes = 20;
  std::vector<double> clusters_10, clusters_20, largest_20;
  for (int r = 0; r < kDataRuns; ++r) {
    SweepRun run;
    ASSERT_TRUE(execute_run(truth, mix_seed(991, 17, static_cast<std::uint64_t>(r)), 0, r, false, {}, run));
    auto at = [&](const std::vector<int>& v, int m) { return v[std::min<std::size_t>(m, v.size() - 1)]; };
    clusters_10.push_back(at(run.clusters, 10));
    clusters_20.push_back(at(run.clusters, 20));
    largest_20.push_back(at(run.largest, 20));
  }
  const std::string text = fmt::format(
      "name = \"recovery\"\nseed = 2\nreplicates = 3\nmax_minutes = 20\n"
      "[abc]\npopulation = 16\ngenerations = 3\nquantile = 0.5\nmin_acceptance = 0.05\n"
      "[[parameter]]\nkey = \"gripper.scoop_tolerance_m\"\nrange = {{ from = 0.0075, to = 0.0225 }}\n"
      "[[parameter]]\nkey = \"network.alpha\"\nrange = {{ from = 1.0, to = 3.0 }}\n"
      "[[target]]\nname = \"clusters-10\"\nstatistic = \"clusters_at\"\nsetting = {{ controller = \"rules\", robots = 2 }}\n"
      "minute = 10\nobserved = {}\nscale = 2\n"
      "[[target]]\nname = \"clusters-20\"\nstatistic = \"clusters_at\"\nsetting = {{ controller = \"rules\", robots = 2 }}\n"
      "minute = 20\nobserved = {}\nscale = 2\n"
      "[[target]]\nname = \"largest-20\"\nstatistic = \"largest_at\"\nsetting = {{ controller = \"rules\", robots = 2 }}\n"
      "minute = 20\nobserved = {}\nscale = 3\n",
      percentile(clusters_10, 0.5), percentile(clusters_20, 0.5), percentile(largest_20, 0.5));
  const fs::path out = fs::temp_directory_path() / fmt::format("stigmergy-recovery-{}", ::getpid());
  fs::remove_all(out);
  CalibrateOptions o;
  o.calibration = parse_calibration(text, "recovery.toml");
  o.jobs = 2;
  o.out_dir = out.string();
  o.check_invariants = false;
  std::vector<CalibrateProgress> ticks;
  o.progress_period_s = 0.01;
  o.on_progress = [&](const CalibrateProgress& p) { ticks.push_back(p); };
  const CalibrateOutcome outcome = calibrate(o);
  ASSERT_TRUE(outcome.complete);
  EXPECT_EQ(outcome.posterior, 2);
  // Progress: generation 0's runs are known in advance (16 proposals x 1 setting x 3 replicates), so the command
  // line has an ETA before it accepts its population at once; a later generation's are not. Each generation
  // counts its own runs.
  int in_generation_0 = 0;
  for (const CalibrateProgress& p : ticks) {
    EXPECT_EQ(p.generation_runs_planned, p.generation == 0 ? 48 : 0);
    EXPECT_EQ(p.generation_runs, p.generation_computed_runs);  // nothing resumed
    EXPECT_LE(p.generation_runs, outcome.runs - 48);  // a later generation's without generation 0's
    if (p.generation == 0) {
      EXPECT_LE(p.generation_runs, 48);
      ++in_generation_0;
    }
  }
  EXPECT_GT(in_generation_0, 0);
  const Csv summary = read_csv((out / "posterior_summary.csv").string());
  SCOPED_TRACE(read_whole_file((out / "posterior_summary.csv").string()));
  const int q05 = summary.column("q05"), q95 = summary.column("q95"), sd = summary.column("sd");
  // A uniform prior's standard deviation: its width over sqrt(12).
  const double scoop_prior_sd = (0.0225 - 0.0075) / std::sqrt(12.0), alpha_prior_sd = (3.0 - 1.0) / std::sqrt(12.0);
  // The scoop tolerance: identified (its posterior well narrower than its prior), the truth inside the 90% interval.
  EXPECT_LE(summary.number(0, q05), kTrueScoop) << text;
  EXPECT_GE(summary.number(0, q95), kTrueScoop) << text;
  EXPECT_LT(summary.number(0, sd), 0.75 * scoop_prior_sd);
  // alpha: the rules never read it, so with common random numbers it changes no bit of any run; its posterior is
  // its prior.
  EXPECT_GT(summary.number(1, sd), 0.75 * alpha_prior_sd);
  // calibrated.toml reads back with both values; alpha through the network file written beside it.
  const Scenario calibrated = load_scenario((out / "calibrated.toml").string());
  const int value = summary.column("calibrated");
  EXPECT_EQ(calibrated.gripper.scoop_tolerance_m, summary.number(0, value));
  EXPECT_EQ(calibrated.network.alpha, summary.number(1, value));
  EXPECT_TRUE(fs::exists(out / "calibrated-network.toml"));
  fs::remove_all(out);
}

}  // namespace
}  // namespace stigmergy
