// Scenarios: the shipped paper.toml is the paper's defaults, and validation lists every problem at once.
#include "stigmergy/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <unistd.h>

#include <gtest/gtest.h>

#include "stigmergy/error.hpp"

namespace stigmergy {
namespace {

const std::string kPaperToml = std::string(STIGMERGY_DATA_DIR) + "/scenarios/paper.toml";

void expect_same_network(const Network& a, const Network& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.alpha, b.alpha);
  EXPECT_EQ(a.beta, b.beta);
  EXPECT_EQ(a.euler_step, b.euler_step);
  EXPECT_EQ(a.sub_iterations, b.sub_iterations);
  EXPECT_EQ(a.level_min, b.level_min);
  EXPECT_EQ(a.level_max, b.level_max);
  EXPECT_EQ(a.squash_offset, b.squash_offset);
  EXPECT_EQ(a.selection_threshold, b.selection_threshold);
  ASSERT_EQ(a.antibodies.size(), b.antibodies.size());
  for (std::size_t i = 0; i < a.antibodies.size(); ++i) {
    SCOPED_TRACE(::testing::Message() << "antibody " << i + 1);
    const Antibody &x = a.antibodies[i], &y = b.antibodies[i];
    EXPECT_EQ(x.paratope_type, y.paratope_type);
    EXPECT_EQ(x.paratope, y.paratope);
    EXPECT_EQ(x.action, y.action);
    EXPECT_EQ(x.idiotope_type, y.idiotope_type);
    EXPECT_EQ(x.idiotope, y.idiotope);
    EXPECT_EQ(x.natural_death, y.natural_death);
  }
}

// Every field but `source` (where it came from).
void expect_same_scenario(const Scenario& a, const Scenario& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.arena.width_m, b.arena.width_m);
  EXPECT_EQ(a.arena.height_m, b.arena.height_m);
  EXPECT_EQ(a.pucks.count, b.pucks.count);
  EXPECT_EQ(a.pucks.radius_m, b.pucks.radius_m);
  EXPECT_EQ(a.pucks.layout, b.pucks.layout);
  EXPECT_EQ(a.robots.count, b.robots.count);
  EXPECT_EQ(a.robots.radius_m, b.robots.radius_m);
  EXPECT_EQ(a.robots.wheel_base_m, b.robots.wheel_base_m);
  EXPECT_EQ(a.robots.max_wheel_speed_mps, b.robots.max_wheel_speed_mps);
  EXPECT_EQ(a.robots.speed_mps, b.robots.speed_mps);
  EXPECT_EQ(a.robots.initial_poses.size(), b.robots.initial_poses.size());
  EXPECT_EQ(a.sensors.sector_centres_deg, b.sensors.sector_centres_deg);
  EXPECT_EQ(a.sensors.sector_width_deg, b.sensors.sector_width_deg);
  EXPECT_EQ(a.sensors.ir_range_m, b.sensors.ir_range_m);
  EXPECT_EQ(a.gripper.scoop_tolerance_m, b.gripper.scoop_tolerance_m);
  EXPECT_EQ(a.gripper.microswitch_tolerance_m, b.gripper.microswitch_tolerance_m);
  EXPECT_EQ(a.motion.dt_s, b.motion.dt_s);
  EXPECT_EQ(a.motion.decision_period_s, b.motion.decision_period_s);
  EXPECT_EQ(a.motion.gains.k_x, b.motion.gains.k_x);
  EXPECT_EQ(a.motion.gains.k_y, b.motion.gains.k_y);
  EXPECT_EQ(a.motion.gains.k_theta, b.motion.gains.k_theta);
  EXPECT_EQ(a.motion.reanchor_distance_m, b.motion.reanchor_distance_m);
  EXPECT_EQ(a.behaviour.turn_rate_radps, b.behaviour.turn_rate_radps);
  EXPECT_EQ(a.behaviour.extra_turn_max_deg, b.behaviour.extra_turn_max_deg);
  EXPECT_EQ(a.behaviour.backup_s, b.behaviour.backup_s);
  EXPECT_EQ(a.behaviour.heading_tolerance_deg, b.behaviour.heading_tolerance_deg);
  EXPECT_EQ(a.behaviour.turn_back_deg, b.behaviour.turn_back_deg);
  EXPECT_EQ(a.behaviour.reached_heading_rad, b.behaviour.reached_heading_rad);
  EXPECT_EQ(a.behaviour.corner_escape, b.behaviour.corner_escape);
  EXPECT_EQ(a.behaviour.random_turn_after_backup, b.behaviour.random_turn_after_backup);
  EXPECT_EQ(a.measure.cluster_distance_m, b.measure.cluster_distance_m);
  EXPECT_EQ(a.measure.record_period_s, b.measure.record_period_s);
  EXPECT_EQ(a.measure.max_minutes, b.measure.max_minutes);
  EXPECT_EQ(a.controller, b.controller);
  EXPECT_EQ(a.seed, b.seed);
  expect_same_network(a.network, b.network);
}

TEST(Scenario, PaperTomlIsThePaperScenario) {
  const Scenario file = load_scenario(kPaperToml);
  EXPECT_EQ(file.source, kPaperToml);
  expect_same_scenario(file, paper_scenario());
}

TEST(Scenario, SpecOriginalTomlDiffersOnlyWhereDocsModelSays) {
  // The SPEC as first written: the paper scenario but for the three documented model changes.
  const Scenario file = load_scenario(std::string(STIGMERGY_DATA_DIR) + "/scenarios/spec-original.toml");
  Scenario expected = paper_scenario();
  expected.name = "spec-original";
  expected.gripper.scoop_tolerance_m = 0.0075;
  expected.behaviour.corner_escape = false;
  expected.behaviour.random_turn_after_backup = false;
  expect_same_scenario(file, expected);
}

TEST(Scenario, PaperDefaultsAreThePapersNumbers) {
  // Section 2 of the paper and SPEC 1-6, written out once more by hand so that a changed default is seen.
  const Scenario s = paper_scenario();
  EXPECT_EQ(s.arena.width_m, 0.9);
  EXPECT_EQ(s.pucks.count, 49);
  EXPECT_EQ(s.pucks.radius_m, 0.015);
  EXPECT_EQ(s.robots.radius_m, 0.036);
  EXPECT_EQ(s.sensors.ir_range_m, 0.072);
  EXPECT_EQ(s.gripper.scoop_tolerance_m, 0.015);  // calibrated from SPEC 2's 0.0075 (docs/model.md)
  EXPECT_EQ(s.gripper.microswitch_tolerance_m, 0.0075);
  EXPECT_EQ(s.motion.dt_s, 0.01);
  EXPECT_EQ(s.motion.decision_period_s, 0.1);
  EXPECT_EQ(s.measure.cluster_distance_m, 0.06);
  EXPECT_EQ(s.measure.max_minutes, 1440);
  EXPECT_NO_THROW(validate(s));
}

TEST(Scenario, ValidationReportsEveryProblemAtOnce) {
  Scenario s = paper_scenario();
  s.robots.radius_m = -0.01;
  s.pucks.radius_m = 0.0;
  s.robots.speed_mps = std::numeric_limits<double>::quiet_NaN();
  s.motion.decision_period_s = 0.015;
  s.measure.max_minutes = -1;
  s.controller = "nope";
  try {
    validate(s);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    std::vector<std::string> keys;
    for (const Problem& p : e.problems()) keys.push_back(p.key);
    for (const char* key : {"robots.radius_m", "pucks.radius_m", "robots.speed_mps", "motion.decision_period_s",
                            "measure.max_minutes", "controller"})
      EXPECT_NE(std::find(keys.begin(), keys.end(), key), keys.end()) << key << " not reported";
    // Each problem names its value and what is allowed.
    for (const Problem& p : e.problems()) {
      EXPECT_FALSE(p.value.empty()) << p.key;
      EXPECT_FALSE(p.allowed.empty()) << p.key;
    }
  }
}

class ScenarioFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("stigmergy-scenario-test-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string write(const std::string& body) {
    const std::string path = (dir_ / "s.toml").string();
    std::ofstream(path) << body;
    return path;
  }
  std::filesystem::path dir_;
};

TEST_F(ScenarioFile, KeysOverrideTheDefaults) {
  const Scenario s = load_scenario(write("seed = 42\n[robots]\ncount = 1\n[motion]\ngains = \"classic\"\n"));
  EXPECT_EQ(s.seed, 42u);
  EXPECT_EQ(s.robots.count, 1);
  EXPECT_EQ(s.motion.gains.k_y, 64.0);
  EXPECT_EQ(s.motion.gains.k_theta, 16.0);
  EXPECT_EQ(s.name, "s");  // the file's stem when no name is given
  EXPECT_EQ(s.pucks.count, 49);
}

TEST_F(ScenarioFile, PosesAreReadInDegrees) {
  const Scenario s = load_scenario(
      write("[robots]\ncount = 1\n[[robots.pose]]\nx_m = 0.2\ny_m = 0.3\ntheta_deg = 90\n"));
  ASSERT_EQ(s.robots.initial_poses.size(), 1u);
  EXPECT_EQ(s.robots.initial_poses[0].x_m, 0.2);
  EXPECT_EQ(s.robots.initial_poses[0].y_m, 0.3);
  EXPECT_NEAR(s.robots.initial_poses[0].theta_rad, std::acos(0.0), 1e-15);
}

TEST_F(ScenarioFile, EveryProblemOfAFileIsReportedAtOnce) {
  // A typo, a wrong type and two invalid values, in different tables: all four in one error.
  const std::string path = write(
      "colour = \"red\"\n"
      "[robots]\ncount = \"two\"\nradius_m = -1.0\n"
      "[pucks]\nradius_m = 0\n");
  try {
    load_scenario(path);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    std::vector<std::string> keys;
    for (const Problem& p : e.problems()) {
      keys.push_back(p.key);
      EXPECT_EQ(p.where, path);
    }
    for (const char* key : {"colour", "robots.count", "robots.radius_m", "pucks.radius_m"})
      EXPECT_NE(std::find(keys.begin(), keys.end(), key), keys.end()) << key << " not reported";
  }
}

}  // namespace
}  // namespace stigmergy
