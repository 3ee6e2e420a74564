// Calibration files (issue 25) against hand-worked cases: what a good file reads into (settings shared and in
// order, `robots` for robots.count, an integer key rounded), and one row per bad file with exactly the lines
// it gets, each naming the file, key, value, allowed range and line.
#include <algorithm>
#include <filesystem>
#include <set>
#include <sstream>

#include <gtest/gtest.h>

#include "calibration_bad_files.hpp"
#include "stigmergy/calibration.hpp"
#include "stigmergy/error.hpp"

namespace stigmergy {
namespace {

using testing::BadFile;
using testing::kGood;
using testing::with_line;
using testing::with_lines;

std::vector<std::string> problems_of(const std::string& text) {
  try {
    (void)parse_calibration(text, "c.toml");
  } catch (const InputError& e) {
    std::vector<std::string> out;
    for (const Problem& p : e.problems()) out.push_back(p.line());
    return out;
  }
  return {"(no error)"};
}

TEST(CalibrationFile, AGoodFileReadsIntoItsParametersSettingsAndTargets) {
  const std::string text = std::string(kGood) +
                           "[[parameter]]\nkey = \"network.sub_iterations\"\nrange = { from = 5, to = 40, scale = \"log\" }\n"
                           "[[target]]\nname = \"rules-over-immune\"\nstatistic = \"ratio\"\n"
                           "numerator = { robots = 2, controller = \"rules\" }\n"
                           "denominator = { robots.count = 2, controller = \"immune\" }\nobserved = 4.5\nscale = 1\n"
                           "[[target]]\nname = \"clusters-at-11\"\nstatistic = \"clusters_at\"\n"
                           "setting = { controller = \"immune\", robots = 2 }\nminute = 11\nobserved = 4\nscale = 2\n"
                           "[abc]\npopulation = 50\ngenerations = 3\nquantile = 0.4\nmin_acceptance = 0.05\n";
  const Calibration c = parse_calibration(text, "c.toml");
  EXPECT_EQ(c.name, "t");
  EXPECT_EQ(c.replicates, 2);
  EXPECT_EQ(c.scenario.measure.max_minutes, 30);
  EXPECT_EQ((std::vector<double>{c.quantile, c.min_acceptance}), (std::vector<double>{0.4, 0.05}));
  EXPECT_EQ(c.population, 50);
  EXPECT_EQ(c.generations, 3);
  ASSERT_EQ(c.parameters.size(), 2u);
  EXPECT_EQ(c.parameters[0].key, "robots.speed_mps");
  EXPECT_EQ(c.parameters[0].scale, FactorScale::kLinear);
  EXPECT_FALSE(c.parameters[0].integer);
  EXPECT_EQ(c.parameters[1].scale, FactorScale::kLog);
  EXPECT_TRUE(c.parameters[1].integer);
  // Two settings, in the order the targets first name them; `robots` is robots.count, and the order of the keys
  // in a setting does not matter.
  ASSERT_EQ(c.settings.size(), 2u);
  EXPECT_EQ(c.settings[0].label, "controller = immune, robots.count = 2");
  EXPECT_EQ(c.settings[1].label, "controller = rules, robots.count = 2");
  ASSERT_EQ(c.targets.size(), 3u);
  EXPECT_EQ(c.targets[0].setting, 0);
  EXPECT_EQ(c.targets[1].statistic, Statistic::kRatio);
  EXPECT_EQ(c.targets[1].setting, 1);
  EXPECT_EQ(c.targets[1].denominator, 0);
  EXPECT_EQ(c.targets[2].setting, 0);
  EXPECT_EQ(c.targets[2].minute, 11);
  EXPECT_EQ(c.targets[2].scale, 2.0);
  // A particle's scenario: the setting's keys and the parameters, an integer key rounded to the nearest.
  const Scenario s = calibration_scenario(c, 1, {0.07, 12.6});
  EXPECT_EQ(s.controller, "rules");
  EXPECT_EQ(s.robots.count, 2);
  EXPECT_EQ(s.robots.speed_mps, 0.07);
  EXPECT_EQ(s.network.sub_iterations, 13);
  EXPECT_EQ(s.measure.max_minutes, 30);
  // A combination that no value alone could refuse is an InputError when the scenario is made.
  Calibration wide = c;
  wide.parameters[0].key = "robots.max_wheel_speed_mps";
  EXPECT_THROW(calibration_scenario(wide, 0, {0.04, 10.0}), InputError);  // below the speed of 0.05
}

TEST(CalibrationFile, ADictsTableHasNoLinesAndTheDefaultsAreTheIssues) {
  const Calibration c = parse_calibration(
      "[[parameter]]\nkey = \"gripper.scoop_tolerance_m\"\nrange = { from = 0.01, to = 0.02 }\n"
      "[[target]]\nname = \"share\"\nstatistic = \"share_completed\"\nsetting = {}\nobserved = 1\nscale = 0.1\n",
      "dir/paper.toml");
  EXPECT_EQ(c.name, "paper");  // the file's stem
  EXPECT_EQ(c.replicates, 10);
  EXPECT_EQ(c.population, 200);
  EXPECT_EQ(c.generations, 8);
  EXPECT_EQ(c.scenario.measure.max_minutes, 1440);
  EXPECT_EQ(c.settings.at(0).label, "the scenario");
}

class BadCalibrationFile : public ::testing::TestWithParam<BadFile> {};

TEST_P(BadCalibrationFile, IsRefusedWithExactlyTheseLines) {
  const BadFile& row = GetParam();
  EXPECT_EQ(problems_of(row.text), row.lines) << row.text;
}

INSTANTIATE_TEST_SUITE_P(Rows, BadCalibrationFile, ::testing::ValuesIn(testing::bad_calibration_files()),
                         [](const ::testing::TestParamInfo<BadFile>& p) { return std::string(p.param.name); });

TEST(CalibrationFile, EveryProblemBeyondTheTopLevelIsReportedAtOnce) {
  // A parameter's and a target's problem together (the top level is read first: the scenario needs it).
  EXPECT_EQ(problems_of(with_line(6, "range = { from = 0.1, to = 0.03 }\n") +
                        "[[target]]\nname = \"x\"\nstatistic = \"nope\"\nobserved = 1\nscale = 1\n"),
            (std::vector<std::string>{
                "c.toml: parameter[1].range = from 0.1 to 0.03: from must be below to (a uniform prior over [from, to]) "
                "(line 6)",
                "c.toml: target[2].statistic = \"nope\": one of median_minutes, ratio, clusters_at, largest_at, "
                "share_completed (line 15)"}));
}

TEST(CalibrationFile, EveryShippedCalibrationFileLoads) {
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(std::string(STIGMERGY_DATA_DIR) + "/calibrations")) {
    if (entry.path().extension() != ".toml") continue;
    SCOPED_TRACE(entry.path().string());
    const Calibration c = load_calibration(entry.path().string());
    // The paper's study (issue 25): at least six unknowns, the gripper's tolerances and the speed among them.
    if (entry.path().filename() == "paper.toml") {
      EXPECT_GE(c.parameters.size(), 6u);
      for (const char* key : {"robots.speed_mps", "gripper.scoop_tolerance_m", "gripper.microswitch_tolerance_m"})
        EXPECT_TRUE(std::any_of(c.parameters.begin(), c.parameters.end(),
                                [&](const CalibrationParameter& p) { return p.key == key; }))
            << key;
    }
    std::vector<double> middle;
    for (const CalibrationParameter& p : c.parameters) middle.push_back(0.5 * (p.from + p.to));
    for (std::size_t s = 0; s < c.settings.size(); ++s) (void)calibration_scenario(c, static_cast<int>(s), middle);
    ++files;
  }
  EXPECT_GE(files, 1);
}

TEST(CalibrationFile, AtLeastFifteenBadFilesEachWithItsMessage) {
  std::set<std::string> names;
  for (const BadFile& row : testing::bad_calibration_files()) EXPECT_TRUE(names.insert(row.name).second) << row.name;
  EXPECT_GE(names.size(), 15u);
}

}  // namespace
}  // namespace stigmergy
