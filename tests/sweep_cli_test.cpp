// `stigmergy sweep` through the real binary: each design end to end, byte-identical files for any --jobs and
// after a SIGKILL and --resume, a run of a sweep is exactly `stigmergy run` with its scenario and seed, a factor
// the model never reads has an elementary effect of exactly 0, and paper.toml gives reproduce's files.
#include <signal.h>

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli.hpp"
#include "render/csv.hpp"
#include "sweep_files.hpp"

namespace {

namespace fs = std::filesystem;
using namespace stigmergy::testing;  // NOLINT: the CLI helpers and the shared sweep files

constexpr const char* kOneAtATime =
    "name = \"oat\"\ndesign = \"one-at-a-time\"\nreplicates = 2\nmax_minutes = 12\n"
    "scenario = \"scenarios/paper.toml\"\n"
    "[[factor]]\nkey = \"controller\"\nvalues = [\"rules\", \"immune\"]\n"
    "[[factor]]\nkey = \"behaviour.backup_s\"\nvalues = [0.5, 2.0]\n";
// Under rules, the network's constants are never read: their effects must be exactly 0.
constexpr const char* kMorris =
    "name = \"screen\"\ndesign = \"morris\"\nreplicates = 2\nmax_minutes = 12\nseed = 3\n"
    "[morris]\ntrajectories = 3\nlevels = 4\n"
    "[[factor]]\nkey = \"controller\"\nvalues = [\"rules\"]\ncross = true\n"
    "[[factor]]\nkey = \"robots.speed_mps\"\nrange = { from = 0.04, to = 0.08 }\n"
    "[[factor]]\nkey = \"network.alpha\"\nrange = { from = 1.0, to = 3.0 }\n";

class SweepCli : public stigmergy::testing::CliTest {
 protected:
  fs::path experiment(const std::string& name, const std::string& text) {
    const fs::path p = scratch_ / name;
    write_file(p, text);
    return p;
  }
  CliResult sweep(const fs::path& file, const std::string& out, std::vector<std::string> extra = {}) {
    std::vector<std::string> args{"sweep", file.string(), "--out", (scratch_ / out).string()};
    args.insert(args.end(), extra.begin(), extra.end());
    return stigmergy::testing::run_cli(args, scratch_);
  }
  void expect_same_files(const std::string& a, const std::string& b) {
    int compared = 0;
    for (const std::string& name : kSweepFiles) {
      if (!fs::exists(scratch_ / a / name)) continue;
      ++compared;
      EXPECT_EQ(read_file(scratch_ / a / name), read_file(scratch_ / b / name)) << name << " differs";
    }
    EXPECT_GE(compared, 3);
  }
};

TEST_F(SweepCli, EachDesignEndToEndWithItsFiguresAndReport) {
  // The shipped scenario refers to its network as ../networks/..., so both keep their places.
  fs::create_directories(scratch_ / "scenarios");
  fs::copy_file(std::string(STIGMERGY_DATA_DIR) + "/scenarios/paper.toml", scratch_ / "scenarios" / "paper.toml");
  fs::create_directories(scratch_ / "networks");
  fs::copy_file(std::string(STIGMERGY_DATA_DIR) + "/networks/tsankova-topalov-1999.toml",
                scratch_ / "networks" / "tsankova-topalov-1999.toml");
  struct Case {
    const char* name;
    const char* text;
    int points;
    std::vector<std::string> figures;
  };
  const std::vector<Case> cases{
      {"grid", kGrid, 6, {"response-controller.png", "response-robots.speed_mps.png"}},
      // The base point (the scenario's random walk, 1 s back-up), then two controllers and two back-ups.
      {"oat", kOneAtATime, 5, {"response-controller.png", "response-behaviour.backup_s.png"}},
      {"screen", kMorris, 3 * 3, {"morris.png"}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const CliResult r = sweep(experiment(std::string(c.name) + ".toml", c.text), c.name, {"--jobs", "2"});
    ASSERT_EQ(r.status, 0) << r.err;
    const fs::path dir = scratch_ / c.name;
    const stigmergy::Csv design = stigmergy::read_csv((dir / "design.csv").string());
    EXPECT_EQ(static_cast<int>(design.rows.size()), c.points);
    const stigmergy::Csv runs = stigmergy::read_csv((dir / "runs.csv").string());
    EXPECT_EQ(static_cast<int>(runs.rows.size()), 2 * c.points);
    EXPECT_EQ(runs.header[0] + runs.header[1] + runs.header[2], "pointreplicateseed");
    EXPECT_GE(runs.find("minutes_to_single_cluster"), 3);
    const stigmergy::Csv points = stigmergy::read_csv((dir / "points.csv").string());
    for (const char* col : {"median_minutes", "median_ci_low", "median_ci_high", "rmst_minutes", "share_completed"})
      EXPECT_GE(points.find(col), 0) << col;
    for (const std::string& f : c.figures) EXPECT_TRUE(fs::exists(dir / f)) << f;
    EXPECT_TRUE(fs::exists(dir / "report.html"));
    EXPECT_TRUE(fs::exists(dir / ".journal.jsonl"));
  }
  const stigmergy::Csv effects = stigmergy::read_csv((scratch_ / "screen" / "effects.csv").string());
  EXPECT_EQ(effects.header, (std::vector<std::string>{"controller", "factor", "metric", "r", "mu", "mu_star", "sigma",
                                                      "mu_star_lo", "mu_star_hi"}));
}

TEST_F(SweepCli, AFactorTheModelNeverReadsHasAnEffectOfExactlyZero) {
  ASSERT_EQ(sweep(experiment("m.toml", kMorris), "m", {"--no-figures", "--jobs", "2"}).status, 0);
  const stigmergy::Csv effects = stigmergy::read_csv((scratch_ / "m" / "effects.csv").string());
  const int factor = effects.column("factor"), metric = effects.column("metric"), mu_star = effects.column("mu_star");
  int alpha = 0, speed_nonzero = 0;
  for (std::size_t i = 0; i < effects.rows.size(); ++i) {
    if (effects.rows[i][factor] == "network.alpha") {
      ++alpha;
      EXPECT_EQ(effects.rows[i][mu_star], "0") << effects.rows[i][metric];
      EXPECT_EQ(effects.rows[i][effects.column("sigma")], "0");
    }
    if (effects.rows[i][factor] == "robots.speed_mps") speed_nonzero += effects.number(i, mu_star) > 0.0 ? 1 : 0;
  }
  EXPECT_EQ(alpha, 3);
  EXPECT_GE(speed_nonzero, 1);  // the speed matters: the final clusters at the 12-minute cap, at least
  // Common random numbers: the runs of points that differ only in network.alpha are the same runs.
  const stigmergy::Csv design = stigmergy::read_csv((scratch_ / "m" / "design.csv").string());
  const stigmergy::Csv runs = stigmergy::read_csv((scratch_ / "m" / "runs.csv").string());
  const int varied = design.column("varied");
  auto run_row = [&](int point, int replicate) {
    std::string row;
    for (const auto& r : runs.rows)
      if (r[0] == std::to_string(point) && r[1] == std::to_string(replicate))
        for (std::size_t c = 6; c < r.size(); ++c) row += r[c] + ",";  // after point, replicate, seed, 3 factors
    return row;
  };
  int same = 0;
  for (std::size_t p = 1; p < design.rows.size(); ++p)
    if (design.rows[p][varied] == "network.alpha")
      for (int r = 0; r < 2; ++r) {
        EXPECT_EQ(run_row(static_cast<int>(p), r), run_row(static_cast<int>(p) - 1, r));
        ++same;
      }
  EXPECT_EQ(same, 6);
}

TEST_F(SweepCli, FilesAreByteIdenticalForOneAndTwoWorkers) {
  const fs::path file = experiment("m.toml", kMorris);
  ASSERT_EQ(sweep(file, "j1", {"--no-figures", "--jobs", "1"}).status, 0);
  ASSERT_EQ(sweep(file, "j2", {"--no-figures", "--jobs", "2"}).status, 0);
  expect_same_files("j1", "j2");
  const fs::path grid = experiment("g.toml", kGrid);
  ASSERT_EQ(sweep(grid, "g1", {"--no-figures", "--jobs", "1"}).status, 0);
  ASSERT_EQ(sweep(grid, "g2", {"--no-figures", "--jobs", "2"}).status, 0);
  expect_same_files("g1", "g2");
}

TEST_F(SweepCli, KilledPartWayAndResumedGivesTheSameFiles) {
  const fs::path file = experiment("g.toml", kGrid);
  ASSERT_EQ(sweep(file, "whole", {"--no-figures", "--jobs", "1"}).status, 0);
  const std::vector<std::string> args{"sweep", file.string(), "--out", (scratch_ / "cut").string(), "--no-figures",
                                      "--jobs", "1", "--resume"};
  const fs::path journal = scratch_ / "cut" / ".journal.jsonl";
  ASSERT_TRUE(kill_at_lines(args, scratch_ / "o.txt", scratch_ / "e.txt", journal, 1 + 3));
  EXPECT_FALSE(fs::exists(scratch_ / "cut" / "runs.csv"));
  const int kept = stigmergy::testing::count_lines(journal) - 1;
  EXPECT_LT(kept, 12);
  const CliResult resumed = stigmergy::testing::run_cli(args, scratch_);
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_NE(resumed.err.find("resuming: " + std::to_string(kept) + " of 12 runs"), std::string::npos) << resumed.err;
  expect_same_files("whole", "cut");
  EXPECT_EQ(stigmergy::testing::count_lines(journal), 1 + 12);  // each run journalled once
}

// "reproduce" is data/experiments/paper.toml: the sweep of the file gives reproduce's six files.
TEST_F(SweepCli, PaperTomlGivesReproducesFiles) {
  const std::string file = std::string(STIGMERGY_DATA_DIR) + "/experiments/paper.toml";
  ASSERT_EQ(sweep(file, "sweep", {"--no-figures", "--replicates", "2", "--max-minutes", "20", "--jobs", "2"}).status, 0);
  const CliResult r = stigmergy::testing::run_cli(
      {"reproduce", "--runs", "2", "--max-minutes", "20", "--jobs", "2", "--no-figures", "--out",
       (scratch_ / "reproduce").string()},
      scratch_);
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* name : {"runs.csv", "curves.csv", "summary.csv", "comparisons.csv", "summary.json", "claims.md",
                           "sample_runs.csv"})
    EXPECT_EQ(read_file(scratch_ / "sweep" / name), read_file(scratch_ / "reproduce" / name)) << name;
}

// A run of a sweep is `stigmergy run` with the point's scenario (its factors as --set) and the run's seed: the
// same minutes and counters.
TEST_F(SweepCli, ARunOfASweepIsExactlyStigmergyRun) {
  ASSERT_EQ(sweep(experiment("g.toml", kGrid), "g", {"--no-figures", "--jobs", "2"}).status, 0);
  std::istringstream journal(read_file(scratch_ / "g" / ".journal.jsonl"));
  std::string line;
  std::getline(journal, line);  // the header
  const stigmergy::Csv design = stigmergy::read_csv((scratch_ / "g" / "design.csv").string());
  int checked = 0;
  while (std::getline(journal, line) && checked < 3) {
    const nlohmann::json j = nlohmann::json::parse(line);
    const int point = j.at("point").get<int>();
    if (point % 2 == 0) continue;  // a few points, of both controllers
    const auto& row = design.rows.at(point);
    const fs::path out = scratch_ / ("run" + std::to_string(checked));
    const CliResult r = stigmergy::testing::run_cli(
        {"run", "--set", "controller=" + row[1], "--set", "robots.speed_mps=" + row[2], "--seed",
         std::to_string(j.at("seed").get<std::uint64_t>()), "--max-minutes", "12", "--out", out.string(),
         "--no-figures"},
        scratch_);
    ASSERT_EQ(r.status, 0) << r.err;
    const stigmergy::Csv minutes = stigmergy::read_csv((out / "minutes.csv").string());
    const std::vector<int> clusters = j.at("clusters").get<std::vector<int>>();
    const std::vector<int> largest = j.at("largest").get<std::vector<int>>();
    ASSERT_EQ(minutes.rows.size(), clusters.size());
    for (std::size_t m = 0; m < clusters.size(); ++m) {
      EXPECT_EQ(minutes.rows[m][1], std::to_string(clusters[m])) << m;
      EXPECT_EQ(minutes.rows[m][2], std::to_string(largest[m])) << m;
    }
    const nlohmann::json run = nlohmann::json::parse(read_file(out / "run.json"));
    EXPECT_EQ(run.at("pickups"), j.at("pickups"));
    EXPECT_EQ(run.at("drops"), j.at("drops"));
    EXPECT_EQ(run.at("robot_contacts"), j.at("robot_contacts"));
    EXPECT_EQ(run.at("steps"), j.at("steps"));
    ++checked;
  }
  EXPECT_EQ(checked, 3);
}

}  // namespace
