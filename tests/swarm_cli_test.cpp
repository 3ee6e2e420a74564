// The swarm scenarios end to end through the binary (issue 11): `run` writes byte-identical files for any
// --threads, the thinning options keep the first and the last record, and every shipped swarm file loads
// and lays out (10,000 robots and 100,000 pucks: placement is not quadratic).
#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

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
  // `run` of a scenario for one minute (unless `extra` says otherwise) on `threads` threads into
  // {scratch}/CONTROLLER-THREADS; returns its directory.
  fs::path run(const std::string& scenario, const std::string& controller, int threads,
               const std::vector<std::string>& extra) {
    const fs::path out = scratch_ / (controller + "-" + std::to_string(threads));
    std::vector<std::string> args = {"run",     "--scenario",   kScenarios + scenario, "--controller", controller,
                                     "--threads", std::to_string(threads), "--out", out.string(), "--no-figures"};
    if (std::find(extra.begin(), extra.end(), "--seed") == extra.end()) args.insert(args.end(), {"--seed", "3"});
    if (std::find(extra.begin(), extra.end(), "--max-minutes") == extra.end())
      args.insert(args.end(), {"--max-minutes", "1"});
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
  const std::vector<std::string> checked = {"--trajectory-period", "5", "--check-invariants"};
  const fs::path one = run("swarm-200.toml", controller, 1, checked);
  for (int threads : {2, 4, 8}) {
    const fs::path many = run("swarm-200.toml", controller, threads, checked);
    for (const char* name : kRunFiles)
      EXPECT_EQ(read_file(many / name), read_file(one / name)) << threads << " threads: " << name;
  }
}

TEST_F(SwarmCli, RunOf2000RobotsWritesTheSameFilesOnOneTwoFourAndEightThreads) {
  // From 512 robots on (two chunks of kMinRobotsPerChunk, step.cpp) the move, contact and gripper stages
  // run split, each robot's share in parallel and the shared effects in index order: at 200 robots they never
  // do. The random walk, for the time under ThreadSanitizer: its steps use every stage but the detectors,
  // whose counts are pure reads (ConcentrationIndex.*; StepThreads.* steps 2,000 robots of Rules 1-5 and of
  // the immune navigator on 1, 2 and 8 threads in process).
  // For the time under ThreadSanitizer: without the trajectory (compared at 200 robots) and the invariants
  // (SwarmRuns below), and over 20 simulated seconds (records every 20 s: 2,000 steps, a few thousand pick-ups
  // and drops), about 7 s a run there instead of 86. (Without a trajectory there are no puck events either:
  // run.json's counters stand for them.)
  const std::string controller = "random";
  // Seed 2: robot-robot contacts are rare in 20 s (seed 3 has none in the first 40 s of the mouth model).
  const std::vector<std::string> short_run = {"--trajectory-period", "0", "--set", "measure.record_period_s=20",
                                              "--seed", "2"};
  const fs::path one = run("swarm-2000.toml", controller, 1, short_run);
  for (int threads : {2, 4, 8}) {
    const fs::path many = run("swarm-2000.toml", controller, threads, short_run);
    for (const char* name : {"minutes.csv", "pucks.csv", "robots.csv", "run.json"}) {
      ASSERT_TRUE(fs::exists(one / name)) << name;
      EXPECT_EQ(read_file(many / name), read_file(one / name)) << threads << " threads: " << name;
    }
  }
  // The run did what a swarm does: thousands of pucks taken and laid, robots pushing each other.
  const auto counters = nlohmann::json::parse(read_file(one / "run.json"));
  EXPECT_GT(counters.at("pickups").get<int>(), 1000);
  EXPECT_GT(counters.at("drops").get<int>(), 1000);
  EXPECT_GT(counters.at("robot_contacts").get<int>(), 0);
}

// --check-invariants after every step of three simulated minutes of 2,000 robots of the random walk on two
// threads (the split stages; the detectors' counts are tested on their own): pucks conserved and held once,
// robots inside the arena and apart, every value finite. Release only: the sanitizer suites leave out
// TwoThousand (minutes of a swarm take many minutes there), and `make tsan` runs SwarmCli, not SwarmRuns.
class SwarmRuns : public SwarmCli {};
TEST_F(SwarmRuns, TwoThousandRobotsKeepEveryInvariantForThreeMinutes) {
  const fs::path out = run("swarm-2000.toml", "random", 2,
                           {"--max-minutes", "3", "--check-invariants", "--trajectory-period", "0"});
  EXPECT_EQ(count_lines(out / "minutes.csv"), 1 + 4);  // the header, minutes 0 to 3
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
