// Network files (data/networks/*.toml): the shipped file is the built-in default, and a malformed file is
// bad input (exit status 2, through the real binary, naming the key and value).
#include <gtest/gtest.h>

#include "cli.hpp"
#include "stigmergy/network.hpp"
#include "stigmergy/outputs.hpp"
#include "stigmergy/scenario.hpp"

namespace stigmergy {
namespace {

using testing::CliTest;
using testing::read_file;
using testing::run_cli;
using testing::write_file;

const std::string kShipped = std::string(STIGMERGY_DATA_DIR) + "/networks/tsankova-topalov-1999.toml";

// Every field but where it came from.
nlohmann::ordered_json content(const Network& n) {
  nlohmann::ordered_json j = to_json(n);
  j.erase("source");
  return j;
}

TEST(NetworkFile, TheShippedFileIsTheDefaultNetwork) {
  const Network file = load_network(kShipped);
  const Network def = default_network();
  EXPECT_EQ(content(file), content(def));
  ASSERT_EQ(file.antibodies.size(), 12u);
  EXPECT_EQ(file.selection_threshold, def.selection_threshold);  // bit for bit
}

TEST(NetworkFile, ThePaperScenarioNamesIt) {
  const Scenario s = load_scenario(std::string(STIGMERGY_DATA_DIR) + "/scenarios/paper.toml");
  EXPECT_NE(s.network.source.find("tsankova-topalov-1999.toml"), std::string::npos) << s.network.source;
  EXPECT_EQ(content(s.network), content(default_network()));
}

struct BadNetwork {
  const char* name;
  std::string from, to;  // replace `from` by `to` in the shipped file (from empty: the whole file is `to`)
  std::string expect;    // a substring of the stderr line
};

std::string shipped_with(const BadNetwork& b) {
  if (b.from.empty()) return b.to;
  std::string text = read_file(kShipped);
  const auto at = text.find(b.from);
  EXPECT_NE(at, std::string::npos) << b.from;
  if (at != std::string::npos) text.replace(at, b.from.size(), b.to);
  return text;
}

class BadNetworkTest : public CliTest, public ::testing::WithParamInterface<BadNetwork> {};

TEST_P(BadNetworkTest, ExitsWithStatus2AndNamesTheKey) {
  const BadNetwork& b = GetParam();
  const auto file = scratch_ / "net.toml";
  write_file(file, shipped_with(b));
  const auto r = run_cli({"run", "--controller", "immune", "--max-minutes", "1", "--network", file.string(), "--out",
                          (scratch_ / "out").string()},
                         scratch_);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_NE(r.err.find(b.expect), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(file.string()), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(scratch_ / "out" / "run.json"));
}

void PrintTo(const BadNetwork& b, std::ostream* os) { *os << b.name; }

INSTANTIATE_TEST_SUITE_P(
    Cases, BadNetworkTest,
    ::testing::Values(
        BadNetwork{"BadPattern", "paratope = \"01100\"", "paratope = \"01x00\"", "antibody[2].paratope = \"01x00\""},
        BadNetwork{"ShortPattern", "idiotope = \"##1##\"", "idiotope = \"##1#\"", "antibody[9].idiotope = \"##1#\""},
        BadNetwork{"UnknownAction", "action = \"RM\"", "action = \"Jump\"", "antibody[3].action = \"Jump\""},
        BadNetwork{"UnknownType", "paratope_type = \"goal\"", "paratope_type = \"food\"",
                   "antibody[7].paratope_type = \"food\""},
        BadNetwork{"MissingAntibodyList", "", "name = \"empty\"\nalpha = 2.0\n", "antibody = missing"},
        BadNetwork{"NaNConstant", "alpha = 2.0", "alpha = nan", "alpha = nan"},
        BadNetwork{"InfiniteDeath", "natural_death = 4.0", "natural_death = inf", "antibody[2].natural_death = inf"},
        BadNetwork{"UnknownKey", "beta = 1.0", "beta = 1.0\ngamma = 3.0", "gamma = 3"},
        BadNetwork{"UnknownAntibodyKey", "action = \"Front\"", "action = \"Front\"\ncolour = \"red\"",
                   "antibody[1].colour"},
        BadNetwork{"LevelsReversed", "level_max = 1.5", "level_max = -2.0", "level_max = -2"},
        BadNetwork{"ZeroSubIterations", "sub_iterations = 20", "sub_iterations = 0", "sub_iterations = 0"}),
    [](const ::testing::TestParamInfo<BadNetwork>& row) { return std::string(row.param.name); });

}  // namespace
}  // namespace stigmergy
