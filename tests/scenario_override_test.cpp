// override_scenario: keys set one by one over a scenario read exactly as a scenario file reads them, with
// the same messages, naming the override's source and line; and `stigmergy run --set` through the binary.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "cli.hpp"
#include "stigmergy/error.hpp"
#include "stigmergy/outputs.hpp"
#include "stigmergy/scenario.hpp"

namespace stigmergy {
namespace {

std::string message(const std::vector<KeyOverride>& overrides, const Scenario& base = paper_scenario()) {
  try {
    override_scenario(base, overrides, "exp.toml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(ScenarioOverride, SetsTheKeyAndNothingElse) {
  const Scenario base = paper_scenario();
  const Scenario s = override_scenario(base, {{"robots.speed_mps", 0.08}, {"behaviour.corner_escape", false}}, "x");
  EXPECT_EQ(s.robots.speed_mps, 0.08);
  EXPECT_FALSE(s.behaviour.corner_escape);
  Scenario expected = base;
  expected.robots.speed_mps = 0.08;
  expected.behaviour.corner_escape = false;
  EXPECT_EQ(to_json(s).dump(), to_json(expected).dump());
}

TEST(ScenarioOverride, EqualsTheSameKeysInAFile) {
  const Scenario from_file = parse_scenario(
      "controller = \"immune\"\n[robots]\ncount = 4\nspeed_mps = 0.07\n[pucks]\nlayout = \"random\"\n"
      "[motion]\ngains = \"classic\"\n",
      "f.toml");
  const Scenario overridden = override_scenario(
      paper_scenario(),
      {{"controller", std::string("immune")}, {"robots.count", std::int64_t{4}}, {"robots.speed_mps", 0.07},
       {"pucks.layout", std::string("random")}, {"motion.gains", std::string("classic")}},
      "x");
  Scenario a = from_file, b = overridden;
  a.source = b.source = "";
  a.name = b.name = "";
  EXPECT_EQ(to_json(a).dump(), to_json(b).dump());
}

TEST(ScenarioOverride, AnIntegerIsANumberAsInAFile) {
  EXPECT_EQ(override_scenario(paper_scenario(), {{"behaviour.backup_s", std::int64_t{2}}}, "x").behaviour.backup_s, 2.0);
}

TEST(ScenarioOverride, NetworkConstantsAndTheNaturalDeathScale) {
  const Scenario base = paper_scenario();
  const Scenario s = override_scenario(
      base, {{"network.alpha", 1.5}, {"network.sub_iterations", std::int64_t{10}}, {"network.natural_death_scale", 1.1}},
      "x");
  EXPECT_EQ(s.network.alpha, 1.5);
  EXPECT_EQ(s.network.sub_iterations, 10);
  ASSERT_EQ(s.network.antibodies.size(), base.network.antibodies.size());
  for (std::size_t i = 0; i < s.network.antibodies.size(); ++i)
    EXPECT_EQ(s.network.antibodies[i].natural_death, base.network.antibodies[i].natural_death * 1.1);
  EXPECT_EQ(s.network.beta, base.network.beta);
}

TEST(ScenarioOverride, ANetworkFileIsRelativeToTheSource) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "stigmergy_override_net";
  std::filesystem::create_directories(dir / "nets");
  std::filesystem::copy_file(std::string(STIGMERGY_DATA_DIR) + "/networks/tsankova-topalov-1999.toml",
                             dir / "nets" / "n.toml", std::filesystem::copy_options::overwrite_existing);
  const Scenario s = override_scenario(paper_scenario(), {{"network", std::string("nets/n.toml")}, {"network.beta", 2.0}},
                                       (dir / "exp.toml").string());
  EXPECT_EQ(s.network.source, (dir / "nets" / "n.toml").string());
  EXPECT_EQ(s.network.beta, 2.0);
  std::filesystem::remove_all(dir);
}

TEST(ScenarioOverride, BadKeysTypesAndValuesNameTheSourceKeyAndLine) {
  EXPECT_EQ(message({{"robots.sped_mps", 0.08, 7}}), "exp.toml: robots.sped_mps = 0.08: unknown key (line 7)");
  EXPECT_EQ(message({{"robot.speed_mps", 0.08, 3}}), "exp.toml: robot.speed_mps = 0.08: unknown key (line 3)");
  EXPECT_EQ(message({{"robots.count", std::string("two"), 4}}),
            "exp.toml: robots.count = \"two\": must be an integer (line 4)");
  EXPECT_EQ(message({{"robots.speed_mps", -1.0, 5}}),
            "exp.toml: robots.speed_mps = -1: must be a finite number in (0, 100] (line 5)");
  EXPECT_EQ(message({{"network.alpha", -1.0, 9}}),
            "exp.toml: network.alpha = -1: must be a finite number in (0, 1000000] (line 9)");
  EXPECT_EQ(message({{"network.gamma", 1.0, 2}}), "exp.toml: network.gamma = 1: unknown key (line 2)");
  EXPECT_EQ(message({{"network.natural_death_scale", 0.0, 6}}),
            "exp.toml: network.natural_death_scale = 0: must be a positive number (a factor on every k_i) (line 6)");
  EXPECT_EQ(message({{"controller", std::string("fast"), 1}}),
            "exp.toml: controller = fast: one of immune, random, rules (line 1)");
  EXPECT_EQ(message({{"robots.pose[0].x_m", 0.1, 8}}),
            "exp.toml: robots.pose[0].x_m = 0.1: unknown key, or not a single value (arrays and poses are set in a "
            "scenario file) (line 8)");
  EXPECT_EQ(message({{"robots", 1.0, 8}}), "exp.toml: robots = 1: must be a table (line 8)");
  EXPECT_EQ(message({{"name", std::string("x"), 8}}),
            "exp.toml: name = \"x\": not a model parameter: an override sets what a run simulates (line 8)");
}

TEST(ScenarioOverride, ANaNIsRefused) {
  EXPECT_EQ(message({{"gripper.scoop_tolerance_m", std::nan(""), 3}}).rfind("exp.toml: gripper.scoop_tolerance_m = nan: ", 0),
            0u);
}

TEST(ScenarioOverride, ValuesParseAsTomlOrAsBareWords) {
  EXPECT_EQ(std::get<double>(parse_key_value("0.08")), 0.08);
  EXPECT_EQ(std::get<std::int64_t>(parse_key_value("4")), 4);
  EXPECT_EQ(std::get<bool>(parse_key_value("false")), false);
  EXPECT_EQ(std::get<std::string>(parse_key_value("\"immune\"")), "immune");
  EXPECT_EQ(std::get<std::string>(parse_key_value("immune")), "immune");
  EXPECT_EQ(std::get<double>(parse_key_value("1e-3")), 1e-3);
}

using testing::CliResult;
using testing::read_file;

struct RunSet : testing::CliTest {
  CliResult run_cli(const std::vector<std::string>& args) { return testing::run_cli(args, scratch_); }
};

TEST_F(RunSet, SetGivesTheRunOfTheSameScenarioFile) {
  const std::filesystem::path dir = scratch_;
  const std::filesystem::path file = dir / "fast.toml";
  testing::write_file(file, "controller = \"rules\"\n[robots]\nspeed_mps = 0.08\n");
  const CliResult by_file =
      run_cli({"run", "--scenario", file.string(), "--seed", "3", "--max-minutes", "20", "--out", (dir / "a").string()});
  const CliResult by_set = run_cli({"run", "--set", "robots.speed_mps=0.08", "--set", "controller=rules", "--seed", "3",
                                    "--max-minutes", "20", "--out", (dir / "b").string()});
  ASSERT_EQ(by_file.status, 0) << by_file.err;
  ASSERT_EQ(by_set.status, 0) << by_set.err;
  EXPECT_EQ(read_file(dir / "a" / "minutes.csv"), read_file(dir / "b" / "minutes.csv"));
  EXPECT_EQ(read_file(dir / "a" / "pucks.csv"), read_file(dir / "b" / "pucks.csv"));
}

TEST_F(RunSet, BadSetsAreBadInput) {
  const CliResult no_eq = run_cli({"run", "--set", "robots.speed_mps"});
  EXPECT_EQ(no_eq.status, 2);
  EXPECT_EQ(no_eq.err, "stigmergy: error: --set = robots.speed_mps: must be KEY=VALUE, e.g. robots.speed_mps=0.08\n");
  const CliResult unknown = run_cli({"run", "--set", "robots.sped=1"});
  EXPECT_EQ(unknown.status, 2);
  EXPECT_EQ(unknown.err, "stigmergy: error: --set: robots.sped = 1: unknown key\n");
}

}  // namespace
}  // namespace stigmergy
