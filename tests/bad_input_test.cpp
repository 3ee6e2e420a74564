// Bad input through the real binary, one row per case (after Box2D's test_invalid_input.c): exit status 2,
// a stderr line naming the key and the offending value, nothing on stdout, and no output written.
#include <algorithm>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cli.hpp"

namespace stigmergy {
namespace {

using testing::CliTest;
using testing::read_file;
using testing::run_cli;
using testing::write_file;

// In `body`, `args` and `lines`, {file} stands for the scenario file's path and {dir} for the scratch
// directory.
struct BadInput {
  const char* name;
  const char* body;               // the scenario file's text; nullptr: no file is written
  std::vector<std::string> args;  // the command line, subcommand first; "--scenario {file}" comes first
                                  // when there is a body, and "run" gets "--out {dir}/out" unless given one
  std::vector<std::vector<std::string>> lines;  // each: substrings that one stderr line must all contain
};

const std::vector<BadInput>& cases() {
  static const std::vector<BadInput> rows{
      // Values out of range, with the value as the program printed it.
      {"NegativeRadius", "[robots]\nradius_m = -0.01\n", {"run"}, {{"{file}", "robots.radius_m = -0.01"}}},
      {"ZeroRadius", "[pucks]\nradius_m = 0\n", {"run"}, {{"{file}", "pucks.radius_m = 0"}}},
      {"NaN", "[robots]\nspeed_mps = nan\n", {"run"}, {{"robots.speed_mps = nan", "finite"}}},
      {"Infinity", "[arena]\nwidth_m = inf\n", {"run"}, {{"arena.width_m = inf", "finite"}}},
      {"MinusInfinity", "[sensors]\nir_range_m = -inf\n", {"run"}, {{"sensors.ir_range_m = -inf"}}},
      {"MorePucksThanFitOnTheGrid", "[pucks]\ncount = 5000\n", {"run"}, {{"pucks.count = 5000", "at most"}}},
      {"MorePucksThanFitAtRandom", "[pucks]\ncount = 2000\nlayout = \"random\"\n", {"run"}, {{"pucks.count = 2000"}}},
      {"ZeroPucks", "[pucks]\ncount = 0\n", {"run"}, {{"pucks.count = 0"}}},
      {"SpeedAboveTheWheelLimit", "[robots]\nspeed_mps = 0.2\n", {"run"}, {{"robots.speed_mps = 0.2", "0.13"}}},
      {"DecisionPeriodNotAMultipleOfDt", "[motion]\ndecision_period_s = 0.015\n", {"run"},
       {{"motion.decision_period_s = 0.015", "dt_s = 0.01"}}},
      {"RecordPeriodNotAMultipleOfDt", "[measure]\nrecord_period_s = 60.005\n", {"run"},
       {{"measure.record_period_s = 60.005"}}},
      {"NegativeSeedInFile", "seed = -1\n", {"run"}, {{"seed = -1"}}},
      // Keys and types.
      {"UnknownKey", "colour = \"red\"\n", {"run"}, {{"colour = \"red\"", "unknown key", "line 1"}}},
      {"UnknownTableKey", "[robots]\ncount = 2\ncolour = 1\n", {"run"}, {{"robots.colour = 1", "unknown key", "line 3"}}},
      {"UnknownTable", "[robot]\ncount = 2\n", {"run"}, {{"robot = a table", "unknown key"}}},
      {"WrongTypeStringForInteger", "[robots]\ncount = \"two\"\n", {"run"}, {{"robots.count = \"two\"", "integer"}}},
      {"WrongTypeFloatForInteger", "[robots]\ncount = 2.5\n", {"run"}, {{"robots.count = 2.5", "integer"}}},
      {"WrongTypeStringForNumber", "[arena]\nwidth_m = \"wide\"\n", {"run"}, {{"arena.width_m = \"wide\"", "number"}}},
      {"WrongTypeNumberForTable", "robots = 3\n", {"run"}, {{"robots = 3", "table"}}},
      {"UnknownLayout", "[pucks]\nlayout = \"hex\"\n", {"run"}, {{"pucks.layout = \"hex\"", "grid, random"}}},
      {"UnknownGains", "[motion]\ngains = \"fast\"\n", {"run"}, {{"motion.gains = \"fast\""}}},
      {"WrongSectorCount", "[sensors]\nsector_centres_deg = [90, 0]\n", {"run"},
       {{"sensors.sector_centres_deg = 2 values"}}},
      {"UnknownControllerInFile", "controller = \"nope\"\n", {"run"}, {{"{file}", "controller = nope", "random"}}},
      // Poses.
      {"PoseOutsideTheArena", "[robots]\ncount = 1\n[[robots.pose]]\nx_m = 0.95\ny_m = 0.5\n", {"run"},
       {{"robots.pose[0].x_m = 0.95", "inside the arena"}}},
      {"PoseInsideAWall", "[robots]\ncount = 1\n[[robots.pose]]\nx_m = 0.5\ny_m = 0.01\n", {"run"},
       {{"robots.pose[0].y_m = 0.01"}}},
      {"OverlappingPoses",
       "[robots]\ncount = 2\n[[robots.pose]]\nx_m = 0.5\ny_m = 0.5\n[[robots.pose]]\nx_m = 0.55\ny_m = 0.5\n",
       {"run"}, {{"robots.pose[1] = (0.55, 0.5)", "overlaps robots.pose[0]"}}},
      {"WrongPoseCount", "[robots]\ncount = 2\n[[robots.pose]]\nx_m = 0.5\ny_m = 0.5\n", {"run"},
       {{"robots.pose = 1 poses", "robots.count = 2"}}},
      {"PoseMissingACoordinate", "[robots]\ncount = 1\n[[robots.pose]]\nx_m = 0.5\n", {"run"},
       {{"robots.pose[0].y_m = missing"}}},
      // Files.
      {"MissingScenarioFile", nullptr, {"run", "--scenario", "{dir}/missing.toml"}, {{"{dir}/missing.toml", "no such file"}}},
      {"ScenarioIsADirectory", nullptr, {"run", "--scenario", "{dir}"}, {{"{dir}", "not a regular file"}}},
      {"TomlSyntaxError", "[arena]\nwidth_m = 0.9\nheight_m = = 0.9\n", {"run"}, {{"{file}:3:12", "TOML syntax error"}}},
      {"TomlDuplicateKey", "[arena]\nwidth_m = 0.9\nwidth_m = 0.8\n", {"run"}, {{"{file}:3:", "width_m"}}},
      {"MissingNetworkFile", nullptr, {"run", "--network", "{dir}/none.toml"}, {{"{dir}/none.toml", "no such file"}}},
      {"OutIsARegularFile", nullptr, {"run", "--out", "{dir}/afile"}, {{"--out = {dir}/afile", "directory"}}},
      // The command line.
      {"NoSubcommand", nullptr, {}, {{"subcommand"}}},
      {"UnknownOption", nullptr, {"run", "--bogus"}, {{"--bogus"}}},
      {"UnknownControllerOption", nullptr, {"run", "--controller", "nope"}, {{"--controller = nope", "random"}}},
      {"NonNumericRobots", nullptr, {"run", "--robots", "two"}, {{"--robots", "two"}}},
      {"FractionalRobots", nullptr, {"run", "--robots", "1.5"}, {{"--robots", "1.5"}}},
      {"ZeroRobots", nullptr, {"run", "--robots", "0"}, {{"--robots", "robots.count = 0"}}},
      {"NegativeRobots", nullptr, {"run", "--robots", "-1"}, {{"--robots", "robots.count = -1"}}},
      {"TooManyRobots", nullptr, {"run", "--robots", "100"}, {{"--robots", "robots.count = 100"}}},
      {"NegativeMaxMinutes", nullptr, {"run", "--max-minutes", "-3"}, {{"--max-minutes", "measure.max_minutes = -3"}}},
      {"NonNumericMaxMinutes", nullptr, {"run", "--max-minutes", "abc"}, {{"--max-minutes", "abc"}}},
      {"NegativeSeedOption", nullptr, {"run", "--seed", "-1"}, {{"--seed", "-1"}}},
      {"BenchNegativeSimSeconds", nullptr, {"bench", "--sim-seconds", "-1"}, {{"--sim-seconds = -1"}}},
      {"BenchZeroRepeats", nullptr, {"bench", "--repeats", "0"}, {{"--repeats = 0"}}},
      // Several problems at once: every one is reported, each on its own line.
      {"EveryProblemAtOnce", "[robots]\nradius_m = -0.01\n[pucks]\nradius_m = 0\n[motion]\ndecision_period_s = 0.015\n",
       {"run"},
       {{"robots.radius_m = -0.01"}, {"pucks.radius_m = 0"}, {"motion.decision_period_s = 0.015"}}},
  };
  return rows;
}

// gtest prints a parameter with the failure; the name is all a reader needs.
void PrintTo(const BadInput& row, std::ostream* os) { *os << row.name; }

std::string substitute(std::string s, const std::string& file, const std::string& dir) {
  for (const auto& [key, value] : {std::pair<std::string, std::string>{"{file}", file}, {"{dir}", dir}}) {
    for (std::size_t at = s.find(key); at != std::string::npos; at = s.find(key, at + value.size()))
      s.replace(at, key.size(), value);
  }
  return s;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

class BadInputTest : public CliTest, public ::testing::WithParamInterface<BadInput> {};

TEST_P(BadInputTest, ExitsWithStatus2AndNamesKeyAndValue) {
  const BadInput& row = GetParam();
  const std::string file = (scratch_ / "bad.toml").string(), dir = scratch_.string();
  const std::filesystem::path out = scratch_ / "out", afile = scratch_ / "afile";
  write_file(afile, "not a directory\n");

  std::vector<std::string> args;
  for (const std::string& a : row.args) args.push_back(substitute(a, file, dir));
  if (row.body) {
    write_file(file, row.body);
    args.insert(args.begin() + (args.empty() ? 0 : 1), {"--scenario", file});
  }
  const bool is_run = !args.empty() && args[0] == "run";
  if (is_run && std::find(args.begin(), args.end(), "--out") == args.end()) {
    args.push_back("--out");
    args.push_back(out.string());
  }
  // Should a case wrongly pass, it must still end quickly.
  if (is_run && std::find(args.begin(), args.end(), "--max-minutes") == args.end()) {
    args.push_back("--max-minutes");
    args.push_back("1");
  }

  const testing::CliResult r = run_cli(args, scratch_);
  EXPECT_EQ(r.status, 2) << "stderr:\n" << r.err;
  EXPECT_EQ(r.out, "") << "nothing may be printed on stdout for bad input";
  const std::vector<std::string> err = lines_of(r.err);
  for (const std::vector<std::string>& wanted : row.lines) {
    std::vector<std::string> subs;
    for (const std::string& w : wanted) subs.push_back(substitute(w, file, dir));
    const bool found = std::any_of(err.begin(), err.end(), [&](const std::string& line) {
      return std::all_of(subs.begin(), subs.end(), [&](const std::string& s) { return line.find(s) != std::string::npos; });
    });
    EXPECT_TRUE(found) << "no stderr line contains all of: " << ::testing::PrintToString(subs) << "\nstderr:\n" << r.err;
  }
  for (const std::string& line : err) EXPECT_EQ(line.rfind("stigmergy: error: ", 0), 0u) << line;
  EXPECT_FALSE(std::filesystem::exists(out)) << "the output directory was created for bad input";
  EXPECT_EQ(read_file(afile), "not a directory\n");
}

INSTANTIATE_TEST_SUITE_P(Cases, BadInputTest, ::testing::ValuesIn(cases()),
                         [](const ::testing::TestParamInfo<BadInput>& p) { return std::string(p.param.name); });

class BadInputOutput : public CliTest {};

TEST_F(BadInputOutput, ExistingOutputDirectoryStaysEmpty) {
  const std::filesystem::path file = scratch_ / "bad.toml", out = scratch_ / "out";
  write_file(file, "[robots]\nradius_m = -0.01\n");
  std::filesystem::create_directories(out);
  const testing::CliResult r = run_cli({"run", "--scenario", file.string(), "--out", out.string()}, scratch_);
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(std::filesystem::is_empty(out));
}

TEST_F(BadInputOutput, GoodInputDoesWriteTheOutput) {
  // The counterpart of the table: the same command with a valid file succeeds and writes its three files.
  const std::filesystem::path file = scratch_ / "good.toml", out = scratch_ / "out";
  write_file(file, "[robots]\nradius_m = 0.036\n");
  const testing::CliResult r =
      run_cli({"run", "--scenario", file.string(), "--max-minutes", "1", "--out", out.string()}, scratch_);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "");
  for (const char* f : {"minutes.csv", "pucks.csv", "run.json"}) EXPECT_TRUE(std::filesystem::exists(out / f)) << f;
}

}  // namespace
}  // namespace stigmergy
