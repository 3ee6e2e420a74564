// What a calibration's targets read of its runs, by hand: the Kaplan-Meier median (one beyond the cap counts as
// the cap), the ratio of two, the median curve at a minute (a run that ended earlier holds its final record), the
// share completed, the distance, and which targets a setting completes (early rejection's order).
#include <limits>

#include <gtest/gtest.h>

#include "experiment/calibration_runs.hpp"

namespace stigmergy {
namespace {

Calibration two_settings() {
  return parse_calibration(
      "max_minutes = 100\nreplicates = 3\n"
      "[[parameter]]\nkey = \"robots.speed_mps\"\nrange = { from = 0.03, to = 0.1 }\n"
      "[[target]]\nname = \"median\"\nstatistic = \"median_minutes\"\nsetting = { controller = \"immune\" }\n"
      "observed = 30\nscale = 10\n"
      "[[target]]\nname = \"ratio\"\nstatistic = \"ratio\"\nnumerator = { controller = \"rules\" }\n"
      "denominator = { controller = \"immune\" }\nobserved = 2\nscale = 0.5\n"
      "[[target]]\nname = \"clusters\"\nstatistic = \"clusters_at\"\nsetting = { controller = \"immune\" }\n"
      "minute = 20\nobserved = 5\nscale = 1\n"
      "[[target]]\nname = \"largest\"\nstatistic = \"largest_at\"\nsetting = { controller = \"immune\" }\n"
      "minute = 5\nobserved = 10\nscale = 1\n"
      "[[target]]\nname = \"share\"\nstatistic = \"share_completed\"\nsetting = { controller = \"rules\" }\n"
      "observed = 1\nscale = 0.1\n",
      "c.toml");
}

// A run ending at `minute` (or censored at the cap when 0) with one cluster fewer each minute from 49.
SweepRun run(int minute, int cap) {
  SweepRun r;
  const int last = minute > 0 ? minute : cap;
  if (minute > 0) r.minutes_to_single_cluster = minute;
  for (int m = 0; m <= last; ++m) {
    r.clusters.push_back(m == minute ? 1 : std::max(2, 49 - m));
    r.largest.push_back(m == minute ? 49 : std::min(48, 1 + m));
  }
  return r;
}

TEST(CalibrationRuns, TargetsReadTheRunsAsClaimsDo) {
  const Calibration c = two_settings();
  ASSERT_EQ(c.settings.size(), 2u);  // immune first: the first target names it
  EXPECT_EQ(setting_minutes(c, 0), (std::vector<int>{5, 20}));
  EXPECT_TRUE(setting_minutes(c, 1).empty());
  ParticleRuns runs(2);
  // immune: one cluster at 10, 40, and censored at the cap; rules: at 80, censored, censored.
  for (int m : {10, 40, 0}) runs[0].push_back(compact_run(run(m, 100), setting_minutes(c, 0)));
  for (int m : {80, 0, 0}) runs[1].push_back(compact_run(run(m, 100), setting_minutes(c, 1)));
  // Kaplan-Meier: S drops to 2/3 at 10 and 1/3 at 40: the median is 40.
  EXPECT_EQ(target_value(c, c.targets[0], runs), 40.0);
  // rules: S = 2/3 from 80 on, never reaching 1/2: beyond the cap, counted as the cap, 100. 100 / 40.
  EXPECT_EQ(target_value(c, c.targets[1], runs), 100.0 / 40.0);
  // At minute 20: 1 (ended at 10, holding its final record), 29, 29: the median is 29.
  EXPECT_EQ(target_value(c, c.targets[2], runs), 29.0);
  // Largest at minute 5: 6, 6, 6.
  EXPECT_EQ(target_value(c, c.targets[3], runs), 6.0);
  EXPECT_DOUBLE_EQ(target_value(c, c.targets[4], runs), 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(target_distance(c.targets[0], 40.0), 1.0);   // ((40 - 30) / 10)^2
  EXPECT_DOUBLE_EQ(target_distance(c.targets[1], 2.5), 1.0);    // ((2.5 - 2) / 0.5)^2
  // After the first setting (immune) the median, clusters and largest are complete; the ratio and the share
  // need the rules' runs too.
  const std::vector<bool> ready{true, false, true, true, false};
  for (std::size_t k = 0; k < c.targets.size(); ++k) {
    EXPECT_EQ(target_ready(c.targets[k], 1), ready[k]) << c.targets[k].name;
    EXPECT_TRUE(target_ready(c.targets[k], 2)) << c.targets[k].name;
  }
}

TEST(CalibrationRuns, AllCensoredIsTheCapAndAllFinishedIsKaplanMeiersMedian) {
  const Calibration c = two_settings();
  ParticleRuns runs(2);
  for (int i = 0; i < 3; ++i) runs[0].push_back(compact_run(run(0, 100), setting_minutes(c, 0)));
  EXPECT_EQ(target_value(c, c.targets[0], runs), 100.0);
  runs[0].clear();
  for (int m : {30, 10, 20}) runs[0].push_back(compact_run(run(m, 100), setting_minutes(c, 0)));
  EXPECT_EQ(target_value(c, c.targets[0], runs), 20.0);
}

TEST(CalibrationRuns, ASettingsOwnCapIsItsMediansCap) {
  const Calibration c = parse_calibration(
      "max_minutes = 100\nreplicates = 3\n"
      "[[parameter]]\nkey = \"robots.speed_mps\"\nrange = { from = 0.03, to = 0.1 }\n"
      "[[target]]\nname = \"median\"\nstatistic = \"median_minutes\"\n"
      "setting = { controller = \"immune\", measure.max_minutes = 50 }\nobserved = 30\nscale = 10\n",
      "c.toml");
  ASSERT_EQ(c.settings.size(), 1u);
  EXPECT_EQ(c.settings[0].max_minutes, 50);
  EXPECT_EQ(calibration_scenario(c, 0, {0.05}).measure.max_minutes, 50);
  EXPECT_EQ(setting_horizon(c, 0, std::numeric_limits<double>::infinity()), 50);
  ParticleRuns runs(1);
  for (int i = 0; i < 3; ++i) runs[0].push_back(compact_run(run(0, 50), setting_minutes(c, 0)));
  EXPECT_EQ(target_value(c, c.targets[0], runs), 50.0);  // beyond its cap of 50: 50
}

TEST(CalibrationRuns, RunsStopWhereNoMedianWithinEpsilonCanLie) {
  const Calibration c = two_settings();
  // immune: its median target is 30 +- 10 and its curve is read at minutes 5 and 20.
  EXPECT_EQ(setting_horizon(c, 0, std::numeric_limits<double>::infinity()), 100);
  EXPECT_EQ(setting_horizon(c, 0, 1e6), 100);  // beyond the cap
  EXPECT_EQ(setting_horizon(c, 0, 4.0), 50);   // 30 + 10 sqrt(4)
  EXPECT_EQ(setting_horizon(c, 0, 0.01), 31);
  EXPECT_EQ(setting_horizon(c, 0, 0.0), 30);
  // rules: its share completed needs every run to the cap.
  EXPECT_EQ(setting_horizon(c, 1, 0.0), 100);
  // The runs stopped at the horizon give the same median when it lies within, "the cap" when it does not.
  ParticleRuns full(2), cut(2);
  for (int m : {10, 40, 0}) {
    full[0].push_back(compact_run(run(m, 100), setting_minutes(c, 0)));
    cut[0].push_back(compact_run(run(m > 0 && m <= 50 ? m : 0, 50), setting_minutes(c, 0)));
  }
  EXPECT_EQ(target_value(c, c.targets[0], cut), target_value(c, c.targets[0], full));
  EXPECT_EQ(target_value(c, c.targets[2], cut), target_value(c, c.targets[2], full));
  ParticleRuns slow(2), slow_cut(2);
  for (int m : {60, 70, 0}) {
    slow[0].push_back(compact_run(run(m, 100), setting_minutes(c, 0)));
    slow_cut[0].push_back(compact_run(run(0, 50), setting_minutes(c, 0)));
  }
  EXPECT_EQ(target_value(c, c.targets[0], slow), 70.0);
  EXPECT_EQ(target_value(c, c.targets[0], slow_cut), 100.0);
  EXPECT_GT(target_distance(c.targets[0], 70.0), 4.0);  // rejected at epsilon 4 either way
}

}  // namespace
}  // namespace stigmergy
