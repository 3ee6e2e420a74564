// calibrated.toml's writer: a scenario written as a file reads back as the same scenario (every key run.json
// echoes), with its comments; a network likewise.
#include <gtest/gtest.h>

#include "io/scenario_toml.hpp"
#include "stigmergy/outputs.hpp"

namespace stigmergy {
namespace {

nlohmann::ordered_json without_source(const Scenario& s) {
  nlohmann::ordered_json j = to_json(s);
  j.erase("source");
  j["network"] = to_json(s.network);
  j["network"].erase("source");
  return j;
}

TEST(ScenarioToml, AScenarioReadsBackAsItself) {
  // Every kind of value away from its default: a float that is a whole number, an integer, a bool, a string,
  // shortest decimals (0.1 + 0.2 - 0.25), an array, and the largest seed a file can hold (TOML's integers are
  // 64-bit signed).
  const Scenario s = override_scenario(paper_scenario(),
                                       {{"controller", std::string("immune")},
                                        {"robots.count", std::int64_t{3}},
                                        {"robots.speed_mps", 0.1 + 0.2 - 0.25},
                                        {"arena.width_m", 1.0},
                                        {"behaviour.corner_escape", false},
                                        {"pucks.layout", std::string("random")},
                                        {"gripper.microswitch_tolerance_m", 1e-5},
                                        {"measure.max_minutes", std::int64_t{77}}},
                                       "test");
  Scenario big = s;
  big.seed = 9223372036854775807ULL;
  for (const Scenario& x : {s, big}) {
    const std::string text = scenario_toml(x, "", {{"robots.speed_mps", "calibrated"}});
    EXPECT_NE(text.find("speed_mps = 0.050000000000000044  # calibrated\n"), std::string::npos) << text;
    const Scenario back = parse_scenario(text, "back.toml");
    EXPECT_EQ(without_source(back).dump(), without_source(x).dump()) << text;
  }
}

TEST(ScenarioToml, ANetworkReadsBackAsItselfAndTheScenarioNamesItsFile) {
  Network n = default_network();
  n.alpha = 2.75;
  n.antibodies[3].natural_death = 4.125;
  const std::string text = network_toml(n);
  const Network back = parse_network(text, "net.toml");
  n.source = back.source;
  EXPECT_EQ(back, n);
  const std::string scenario = scenario_toml(paper_scenario(), "calibrated-network.toml");
  EXPECT_NE(scenario.find("controller = \"random\"\nnetwork = \"calibrated-network.toml\"\n"), std::string::npos)
      << scenario;
}

}  // namespace
}  // namespace stigmergy
