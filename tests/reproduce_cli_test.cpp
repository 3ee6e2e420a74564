// `stigmergy reproduce` through the real binary (STIGMERGY_BINARY): the files do not depend on --jobs, each
// has its header, and bad options or a mismatched journal are bad input (exit 2).

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli.hpp"

namespace {

namespace fs = std::filesystem;

const std::vector<std::string> kResultFiles{"runs.csv",     "curves.csv", "summary.csv", "comparisons.csv",
                                            "summary.json", "claims.md"};

using stigmergy::testing::CliTest;
using Result = stigmergy::testing::CliResult;

std::string read_text(const fs::path& p) { return stigmergy::testing::read_file(p); }

class ReproduceCli : public CliTest {
 protected:
  // A small sweep: 3 runs per setting, capped at 20 minutes.
  Result small(const std::string& out, const std::string& jobs, std::vector<std::string> extra = {},
               const std::string& cap = "20") {
    std::vector<std::string> args{"reproduce", "--runs", "3", "--max-minutes", cap, "--jobs", jobs, "--out",
                                  (scratch_ / out).string()};
    args.insert(args.end(), extra.begin(), extra.end());
    return stigmergy::testing::run_cli(args, scratch_);
  }
};

TEST_F(ReproduceCli, FilesAreByteIdenticalForOneAndTwoWorkers) {
  ASSERT_EQ(small("j1", "1").status, 0);
  ASSERT_EQ(small("j2", "2").status, 0);
  for (const std::string& name : kResultFiles) {
    const std::string a = read_text(scratch_ / "j1" / name), b = read_text(scratch_ / "j2" / name);
    EXPECT_FALSE(a.empty()) << name;
    EXPECT_EQ(a, b) << name << " differs between --jobs 1 and --jobs 2";
  }
}

// FNV-1a 64 of the six result files, in kResultFiles order, of
//   reproduce --runs 2 --max-minutes 30 --seed 11 --no-figures
// The same value with --jobs 1, 2 and 8, and in every build type: CI runs this test in the Release build and
// again in the Debug build with sanitizers, so both must give these bits (-ffp-contract=off, docs/model.md).
// It changes whenever the physics, a sensor, a controller or the statistics change on purpose; a failing test
// prints the new value.
constexpr std::uint64_t kPinnedReproduceHash = 0x144d04ddacf25266ULL;
// The pin of issues 1-21, 0x1bd5112d6b3e998e, is kept by data/scenarios/paper-v1.toml: the same command with
// `--scenario` that file gives those bytes but for the scenario's description of itself in summary.json and
// claims.md (its name and file, its network's file, and the two gripper keys that came with issue 22), which
// the test puts back as the built-in scenario wrote them before hashing.
constexpr std::uint64_t kPinnedReproduceHashV1 = 0x1bd5112d6b3e998eULL;

std::uint64_t fnv1a(const std::string& text, std::uint64_t h = 0xcbf29ce484222325ULL) {
  for (const char c : text) h = (h ^ static_cast<unsigned char>(c)) * 0x100000001b3ULL;
  return h;
}

std::uint64_t fnv1a_files(const fs::path& dir) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const std::string& name : kResultFiles) h = fnv1a(read_text(dir / name), h);
  return h;
}

// `text` with its first `from` replaced by `to`; fails the test if there is none.
std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "missing: " << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

TEST_F(ReproduceCli, PinnedHashIsTheSameForOneTwoAndEightWorkers) {
  for (const char* jobs : {"1", "2", "8"}) {
    const std::string out = std::string("jobs") + jobs;
    const Result r =
        stigmergy::testing::run_cli({"reproduce", "--runs", "2", "--max-minutes", "30", "--seed", "11", "--no-figures",
                                     "--check-invariants", "--jobs", jobs, "--out", (scratch_ / out).string()},
                                    scratch_);
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(fnv1a_files(scratch_ / out), kPinnedReproduceHash)
        << "--jobs " << jobs << ": 0x" << std::hex << fnv1a_files(scratch_ / out);
  }
}

TEST_F(ReproduceCli, PaperV1KeepsThePinnedHashOfIssues1To21) {
  const std::string v1 = std::string(STIGMERGY_DATA_DIR) + "/scenarios/paper-v1.toml";
  for (const char* jobs : {"1", "2"}) {
    const fs::path out = scratch_ / (std::string("v1-jobs") + jobs);
    const Result r = stigmergy::testing::run_cli({"reproduce", "--scenario", v1, "--runs", "2", "--max-minutes", "30",
                                                  "--seed", "11", "--no-figures", "--check-invariants", "--jobs", jobs,
                                                  "--out", out.string()},
                                                 scratch_);
    ASSERT_EQ(r.status, 0) << r.err;
    std::string summary = read_text(out / "summary.json");
    summary = replaced(summary, "\"name\": \"paper-v1\",", "\"name\": \"paper\",");
    summary = replaced(summary, "\"source\": \"" + v1 + "\",", "\"source\": \"<defaults>\",");
    summary = replaced(summary, "      \"capture\": \"window\",\n", "");
    summary = replaced(summary, "      \"mouth_half_width_m\": 0.03,\n", "");
    summary = replaced(summary, "\"source\": \"" + std::string(STIGMERGY_DATA_DIR) + "/scenarios/../networks/tsankova-topalov-1999.toml\"",
                       "\"source\": \"<built-in>\"");
    const std::string claims = replaced(read_text(out / "claims.md"), "scenario \"paper-v1\"", "scenario \"paper\"");
    std::uint64_t h = 0xcbf29ce484222325ULL;
    for (const std::string& name : kResultFiles)
      h = fnv1a(name == "summary.json" ? summary : name == "claims.md" ? claims : read_text(out / name), h);
    EXPECT_EQ(h, kPinnedReproduceHashV1) << "--jobs " << jobs << ": 0x" << std::hex << h;
  }
}

TEST_F(ReproduceCli, EveryFileExistsWithItsHeader) {
  const Result r = small("out", "2");
  ASSERT_EQ(r.status, 0) << r.err;
  const fs::path dir = scratch_ / "out";
  auto first_line = [&](const std::string& name) {
    const std::string text = read_text(dir / name);
    return text.substr(0, text.find('\n'));
  };
  EXPECT_EQ(first_line("runs.csv"),
            "controller,robots,run,seed,minutes_to_single_cluster,completed,minutes_recorded,final_clusters,"
            "final_largest_cluster,pickups,drops,contacts");
  EXPECT_EQ(first_line("curves.csv"),
            "controller,robots,minute,running,clusters_mean,clusters_median,clusters_p10,clusters_p90,"
            "largest_mean,largest_median,largest_p10,largest_p90");
  EXPECT_EQ(first_line("summary.csv"),
            "controller,robots,runs,completed,median_minutes,median_ci_low,median_ci_high,rmst_minutes,rmst_ci_low,"
            "rmst_ci_high,rmst_tau_minutes");
  EXPECT_EQ(first_line("comparisons.csv"),
            "a_controller,a_robots,b_controller,b_robots,median_ratio,median_ratio_low,median_ratio_high,"
            "ratio_ci_low,ratio_ci_high,logrank_chi2,logrank_p,mannwhitney_u,mannwhitney_p");
  EXPECT_EQ(first_line("claims.md"), "# The paper's claims, tested");
  EXPECT_TRUE(fs::exists(dir / ".journal.jsonl"));

  // Every setting that ran has its 3 runs, and a curve from minute 0.
  const nlohmann::json summary = nlohmann::json::parse(read_text(dir / "summary.json"));
  const std::size_t settings = summary.at("settings").size();
  EXPECT_EQ(settings + summary.at("design").at("not_run").size(), 6u);
  std::istringstream runs(read_text(dir / "runs.csv"));
  std::string line;
  int rows = -1;
  while (std::getline(runs, line)) ++rows;
  EXPECT_EQ(rows, static_cast<int>(3 * settings));
  for (const auto& s : summary.at("settings")) {
    EXPECT_EQ(s.at("runs"), 3);
    EXPECT_EQ(s.at("rmst_tau_minutes"), 20);
  }
  // claims.md: one table row per claim reading and setting (1, 2a, 2b: per robot count; 3: per controller; 4).
  std::istringstream claims(read_text(dir / "claims.md"));
  int table_rows = 0;
  while (std::getline(claims, line))
    if (line.rfind("| ", 0) == 0) ++table_rows;
  EXPECT_EQ(table_rows, 1 + 2 + 2 + 2 + 3 + 1);
  EXPECT_EQ(summary.at("claims").size(), 10u);
  for (const auto& c : summary.at("claims")) EXPECT_FALSE(c.at("verdict").get<std::string>().empty());
}

TEST_F(ReproduceCli, BadOptionsAndAMismatchedJournalAreBadInput) {
  EXPECT_EQ(small("bad", "1", {"--runs", "0"}).status, 2);
  EXPECT_EQ(small("bad", "0").status, 2);
  ASSERT_EQ(small("out", "2").status, 0);
  // The same directory resumed with another cap or seed: exit 2 with one clear line.
  for (const auto& [other, cap] : {std::pair<std::vector<std::string>, std::string>{{"--resume"}, "21"},
                                   std::pair<std::vector<std::string>, std::string>{{"--resume", "--seed", "2"}, "20"}}) {
    const Result r = small("out", "2", other, cap);
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.err.find("--resume"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("run without --resume"), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  // Resuming a finished sweep computes nothing and rewrites the same files.
  const std::string before = read_text(scratch_ / "out" / "summary.json");
  const Result again = small("out", "2", {"--resume"});
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_NE(again.err.find("resuming:"), std::string::npos);
  EXPECT_NE(again.out.find("0 computed"), std::string::npos);
  EXPECT_EQ(read_text(scratch_ / "out" / "summary.json"), before);
}

}  // namespace
