// The swarm scenarios end to end through the binary (issue 11): `run` writes byte-identical files for any
// --threads, the thinning options keep the first and the last record, and every shipped swarm file loads
// and lays out (10,000 robots and 100,000 pucks: placement is not quadratic).
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cli.hpp"
#include "stigmergy/scenario.hpp"
#include "stigmergy/world.hpp"

namespace stigmergy {
namespace {

namespace fs = std::filesystem;
using testing::count_lines;
using testing::read_file;
using testing::run_cli;

const std::string kScenarios = std::string(STIGMERGY_DATA_DIR) + "/scenarios/";

class SwarmCli : public testing::CliTest {
 protected:
  // `run` of a scenario for one minute on `threads` threads into {scratch}/NAME; returns its directory.
  fs::path run(const std::string& scenario, const std::string& controller, int threads,
               const std::vector<std::string>& extra = {}) {
    const fs::path out = scratch_ / (controller + "-" + std::to_string(threads));
    std::vector<std::string> args = {"run",     "--scenario",   kScenarios + scenario, "--controller", controller,
                                     "--seed",  "3",            "--max-minutes",       "1",            "--threads",
                                     std::to_string(threads), "--out", out.string(), "--no-figures",
                                     "--trajectory-period", "5", "--check-invariants"};
    args.insert(args.end(), extra.begin(), extra.end());
    const testing::CliResult r = run_cli(args, scratch_);
    EXPECT_EQ(r.status, 0) << r.err;
    return out;
  }
};

const char* const kRunFiles[] = {"minutes.csv", "pucks.csv", "robots.csv", "trajectory.csv", "puck_events.csv"};

TEST_F(SwarmCli, RunOf200RobotsWritesTheSameFilesOnOneTwoFourAndEightThreads) {
  // The immune navigator (every stage in use); Rules 1-5 and the random walk are compared field by field in
  // process (StepThreads.*), which is cheaper.
  const std::string controller = "immune";
  const fs::path one = run("swarm-200.toml", controller, 1);
  for (int threads : {2, 4, 8}) {
    const fs::path many = run("swarm-200.toml", controller, threads);
    for (const char* name : kRunFiles)
      EXPECT_EQ(read_file(many / name), read_file(one / name)) << threads << " threads: " << name;
  }
}

TEST_F(SwarmCli, ThinnedOutputsKeepTheFirstAndTheLastRecord) {
  // Two minutes, every second record: minutes 0 and 2; with 0: the first and the last only, also 0 and 2.
  for (const std::string every : {"2", "0"}) {
    const fs::path out = scratch_ / ("every-" + every);
    const testing::CliResult r =
        run_cli({"run", "--scenario", kScenarios + "swarm-200.toml", "--controller", "random", "--max-minutes", "2",
                 "--out", out.string(), "--no-figures", "--pucks-every", every, "--robots-every", every},
                scratch_);
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(count_lines(out / "pucks.csv"), 1 + 2 * 4900) << every;
    EXPECT_EQ(count_lines(out / "robots.csv"), 1 + 2 * 200) << every;
    const std::string pucks = read_file(out / "pucks.csv");
    EXPECT_NE(pucks.find("\n0,0,"), std::string::npos);
    EXPECT_NE(pucks.find("\n2,0,"), std::string::npos);
    EXPECT_EQ(pucks.find("\n1,0,"), std::string::npos);
  }
}

TEST(SwarmScenarios, EveryShippedSwarmFileLoadsAndLaysOut) {
  for (const auto& [file, robots, pucks] : {std::tuple{"swarm-200.toml", 200, 4900},
                                             std::tuple{"swarm-2000.toml", 2000, 49000},
                                             std::tuple{"swarm-10k.toml", 10000, 100000}}) {
    SCOPED_TRACE(file);
    const Scenario s = load_scenario(kScenarios + file);
    EXPECT_EQ(s.robots.count, robots);
    EXPECT_EQ(s.pucks.count, pucks);
    const World w = make_world(s, 0);
    EXPECT_EQ(static_cast<int>(w.robots.size()), robots);
    EXPECT_EQ(w.puck_rows.rows_below[w.puck_rows.rows], pucks);  // every puck filed for the detectors
  }
}

}  // namespace
}  // namespace stigmergy
