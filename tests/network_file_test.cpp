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
  std::string expect;    // the stderr line, exactly, after "stigmergy: error: "; {file} is the network file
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

TEST_P(BadNetworkTest, ExitsWithStatus2AndExactlyThisLine) {
  const BadNetwork& b = GetParam();
  const auto file = scratch_ / "net.toml";
  write_file(file, shipped_with(b));
  const auto r = run_cli({"run", "--controller", "immune", "--max-minutes", "1", "--network", file.string(), "--out",
                          (scratch_ / "out").string()},
                         scratch_);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  std::string expect = "stigmergy: error: " + b.expect + "\n";
  if (const auto at = expect.find("{file}"); at != std::string::npos) expect.replace(at, 6, file.string());
  EXPECT_EQ(r.err, expect);
  EXPECT_FALSE(std::filesystem::exists(scratch_ / "out" / "run.json"));
}

void PrintTo(const BadNetwork& b, std::ostream* os) { *os << b.name; }

INSTANTIATE_TEST_SUITE_P(
    Cases, BadNetworkTest,
    ::testing::Values(
        BadNetwork{"BadPattern", "paratope = \"01100\"", "paratope = \"01x00\"",
                   "{file}: antibody[2].paratope = \"01x00\": must be 5 characters of '0', '1' or '#' (sectors S1..S5) "
                   "(line 32)"},
        BadNetwork{"ShortPattern", "idiotope = \"##1##\"", "idiotope = \"##1#\"",
                   "{file}: antibody[9].idiotope = \"##1#\": must be 5 characters of '0', '1' or '#' (sectors S1..S5) "
                   "(line 87)"},
        BadNetwork{"UnknownAction", "action = \"RM\"", "action = \"Jump\"",
                   "{file}: antibody[3].action = \"Jump\": one of Front, LS, LM, RS, RM, TurnBack (line 40)"},
        BadNetwork{"UnknownType", "paratope_type = \"goal\"", "paratope_type = \"food\"",
                   "{file}: antibody[7].paratope_type = \"food\": one of obstacle, goal (line 67)"},
        BadNetwork{"MissingAntibodyList", "", "name = \"empty\"\nalpha = 2.0\n",
                   "{file}: antibody = missing: a network file lists its antibodies as [[antibody]] tables"},
        BadNetwork{"NaNConstant", "alpha = 2.0", "alpha = nan",
                   "{file}: alpha = nan: must be a finite number in (0, 1000000] (line 12)"},
        BadNetwork{"InfiniteDeath", "natural_death = 4.0", "natural_death = inf",
                   "{file}: antibody[2].natural_death = inf: must be a finite number in [-1000000, 1000000] (line 35)"},
        BadNetwork{"UnknownKey", "beta = 1.0", "beta = 1.0\ngamma = 3.0", "{file}: gamma = 3: unknown key (line 14)"},
        BadNetwork{"UnknownAntibodyKey", "action = \"Front\"", "action = \"Front\"\ncolour = \"red\"",
                   "{file}: antibody[1].colour = \"red\": unknown key (line 26)"},
        BadNetwork{"LevelsReversed", "level_max = 1.5", "level_max = -2.0",
                   "{file}: level_max = -2: must exceed level_min = -1 (line 17)"},
        BadNetwork{"ZeroSubIterations", "sub_iterations = 20", "sub_iterations = 0",
                   "{file}: sub_iterations = 0: must be an integer in [1, 100000] (line 15)"}),
    [](const ::testing::TestParamInfo<BadNetwork>& row) { return std::string(row.param.name); });

}  // namespace
}  // namespace stigmergy
