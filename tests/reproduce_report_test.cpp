// The verdicts of claims.md on synthetic sweeps whose answers are known: which claims hold, which do not,
// and that a setting that did not run makes the claims that need it "inconclusive (not run)".
#include "report/reproduce_report.hpp"

#include <algorithm>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace {

using stigmergy::ReproduceRun;
using stigmergy::SettingRuns;

constexpr int kCap = 1440;
constexpr int kRuns = 10;

// A run whose clusters fall linearly from 49 to 1 at minute `t` (empty t: censored at the cap with 7 left).
ReproduceRun linear_run(const std::string& controller, int robots, int run, std::optional<int> t) {
  ReproduceRun r;
  r.controller = controller;
  r.robots = robots;
  r.replicate = run;
  r.minutes_to_single_cluster = t;
  const int end = t ? *t : kCap;
  for (int m = 0; m <= end; ++m) {
    const int c = t ? 49 - (48 * m) / *t : std::max(7, 49 - m);
    r.clusters.push_back(c);
    r.largest.push_back(c == 1 ? 49 : std::min(49, 1 + 49 / c));
  }
  return r;
}

// The paper's Fig. 5 shape: 15 small clusters at 6 min, 4 large ones at 11, one at 16.
ReproduceRun fig5_run(int run) {
  ReproduceRun r;
  r.controller = "immune";
  r.robots = 2;
  r.replicate = run;
  r.minutes_to_single_cluster = 16;
  for (int m = 0; m <= 16; ++m) {
    const int c = m <= 6 ? 49 - (34 * m) / 6 : m <= 11 ? 15 - (11 * (m - 6)) / 5 : m < 16 ? 4 - (m - 11) / 2 : 1;
    r.clusters.push_back(c);
    r.largest.push_back(m <= 6 ? 6 : m <= 11 ? 20 : m < 16 ? 30 : 49);
  }
  return r;
}

std::vector<SettingRuns> synthetic_sweep() {
  std::vector<SettingRuns> settings;
  for (const stigmergy::ReproduceSetting& d : stigmergy::reproduce_design()) {
    SettingRuns s;
    s.setting = d;
    s.ran = true;
    for (int k = 0; k < kRuns; ++k) {
      if (d.controller == "random") s.runs.push_back(linear_run("random", d.robots, k, std::nullopt));
      if (d.controller == "rules") s.runs.push_back(linear_run("rules", d.robots, k, 150 + 5 * k));
      if (d.controller == "immune" && d.robots == 1) s.runs.push_back(linear_run("immune", 1, k, 30 + k));
      if (d.controller == "immune" && d.robots == 2) s.runs.push_back(fig5_run(k));
    }
    settings.push_back(std::move(s));
  }
  return settings;
}

std::vector<std::string> verdicts(const std::vector<SettingRuns>& settings) {
  stigmergy::Scenario base = stigmergy::paper_scenario();
  base.measure.max_minutes = kCap;
  const nlohmann::json j =
      nlohmann::json::parse(stigmergy::make_reproduce_files(base, kRuns, settings).summary_json);
  std::vector<std::string> out;
  for (const auto& c : j.at("claims"))
    out.push_back(c.at("claim").get<std::string>() + " " + c.at("setting").get<std::string>() + ": " +
                  c.at("verdict").get<std::string>());
  return out;
}

TEST(ReproduceReport, VerdictsOnASweepWithKnownAnswers) {
  const std::vector<std::string> v = verdicts(synthetic_sweep());
  const std::vector<std::string> expected{
      "1 1 robot: holds",  // random beyond 1440 min, rules about 170: ratio >= 8
      "1 2 robots: holds",
      "2a 1 robot: holds",  // random / immune >= 42, rules / immune about 5
      "2a 2 robots: holds",
      "2b 1 robot: holds",  // rules / immune: 170 / 34 = 5
      "2b 2 robots: holds",  // 170 / 16 = 10.6
      "3 random: inconclusive",  // both beyond the cap: the ratio is unknown
      "3 rules: holds",  // the same times with 1 and 2 robots: ratio 1
      "3 immune: does not hold",  // 34 / 16 = 2.1 with little spread
      "4 immune 2 robots: holds",
  };
  ASSERT_EQ(v.size(), expected.size());
  for (std::size_t k = 0; k < v.size(); ++k) EXPECT_EQ(v[k], expected[k]);
}

TEST(ReproduceReport, ClaimsOfASettingNotRunAreInconclusive) {
  std::vector<SettingRuns> settings = synthetic_sweep();
  for (SettingRuns& s : settings)
    if (s.setting.controller == "immune") {
      s.ran = false;
      s.runs.clear();
    }
  const std::vector<std::string> v = verdicts(settings);
  const std::string not_run = "inconclusive (not run: immune not registered)";
  EXPECT_EQ(v[0], "1 1 robot: holds");
  EXPECT_EQ(v[2], "2a 1 robot: " + not_run);
  EXPECT_EQ(v[5], "2b 2 robots: " + not_run);
  EXPECT_EQ(v[7], "3 rules: holds");
  EXPECT_EQ(v[8], "3 immune: " + not_run);
  EXPECT_EQ(v[9], "4 immune 2 robots: " + not_run);
}

TEST(ReproduceReport, CurvesHoldTheFinalValueOfFinishedRuns) {
  const std::vector<SettingRuns> settings = synthetic_sweep();
  stigmergy::Scenario base = stigmergy::paper_scenario();
  const std::string curves = stigmergy::make_reproduce_files(base, kRuns, settings).curves_csv;
  // rules 1 robot: runs end at 150..195; minute 195 is the last row, every run then at one cluster.
  EXPECT_NE(curves.find("\nrules,1,195,0,1,1,1,1,49,49,49,49\n"), std::string::npos);
  EXPECT_EQ(curves.find("\nrules,1,196,"), std::string::npos);
  // At minute 170, runs 0-4 (ending 150-170) have finished: 5 still running.
  EXPECT_NE(curves.find("\nrules,1,170,5,"), std::string::npos);
}

}  // namespace
