// Shards of a sweep for job arrays (sweep --shard K/N) and stigmergy merge, through the real binary: shards 1/3,
// 2/3 and 3/3 merged give the files of the sweep on one machine, whatever order the shards ran and are named in;
// a shard killed part way and rerun resumes and never repeats a run; a merge with a shard missing, a shard given
// twice, a shard of another experiment or an unfinished shard is refused with exit 2, naming what is wrong.
#include <signal.h>

#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cli.hpp"
#include "sweep_files.hpp"

namespace {

namespace fs = std::filesystem;
using namespace stigmergy::testing;  // NOLINT: the CLI helpers and the shared sweep files

class SweepShard : public stigmergy::testing::CliTest {
 protected:
  void SetUp() override {
    CliTest::SetUp();
    file_ = scratch_ / "g.toml";
    write_file(file_, kGrid);
  }
  std::string dir(const std::string& name) const { return (scratch_ / name).string(); }
  CliResult cli(const std::vector<std::string>& args) { return stigmergy::testing::run_cli(args, scratch_); }
  CliResult shard(const std::string& k, const std::string& out, const fs::path& file) {
    return cli({"sweep", file.string(), "--shard", k, "--out", dir(out), "--no-figures", "--jobs", "1"});
  }
  CliResult shard(const std::string& k, const std::string& out) { return shard(k, out, file_); }
  CliResult merge(const std::vector<std::string>& shards, const std::string& out) {
    std::vector<std::string> args{"merge"};
    for (const std::string& s : shards) args.push_back(dir(s));
    args.insert(args.end(), {"--out", dir(out), "--no-figures"});
    return cli(args);
  }
  void whole(const std::string& out) {
    const CliResult r = cli({"sweep", file_.string(), "--out", dir(out), "--no-figures", "--jobs", "1"});
    ASSERT_EQ(r.status, 0) << r.err;
  }
  void expect_same_files(const std::string& a, const std::string& b) {
    int compared = 0;
    for (const std::string& name : kSweepFiles) {
      if (!fs::exists(scratch_ / a / name)) {  // effects.csv: Morris only; main_effects.csv, interaction.csv: grids
        EXPECT_FALSE(fs::exists(scratch_ / b / name)) << b << "/" << name;
        continue;
      }
      ++compared;
      ASSERT_TRUE(fs::exists(scratch_ / b / name)) << b << "/" << name;
      EXPECT_EQ(read_file(scratch_ / a / name), read_file(scratch_ / b / name)) << name << " differs";
    }
    EXPECT_GE(compared, 4);
  }
  fs::path file_;
};

TEST_F(SweepShard, ThreeShardsMergedGiveTheFilesOfTheWholeSweepInAnyOrder) {
  whole("whole");
  // Run last shard first, and name them out of order: neither may matter.
  for (const char* k : {"3/3", "1/3", "2/3"}) {
    const CliResult r = shard(k, std::string("s") + k[0]);
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.out.find("4 runs"), std::string::npos) << r.out;  // 12 runs, 4 each
    EXPECT_FALSE(fs::exists(scratch_ / (std::string("s") + k[0]) / "runs.csv"));  // a shard writes no results
    EXPECT_EQ(count_lines(scratch_ / (std::string("s") + k[0]) / ".journal.jsonl"), 1 + 4);
  }
  const CliResult m = merge({"s2", "s3", "s1"}, "merged");
  ASSERT_EQ(m.status, 0) << m.err;
  expect_same_files("whole", "merged");
  // The merged directory is a finished sweep's: --resume finds all 12 runs and computes none.
  const CliResult resumed =
      cli({"sweep", file_.string(), "--out", dir("merged"), "--no-figures", "--jobs", "1", "--resume"});
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_NE(resumed.out.find("12 runs (12 resumed, 0 computed)"), std::string::npos) << resumed.out;
  expect_same_files("whole", "merged");
}

TEST_F(SweepShard, AShardKilledPartWayAndRerunResumesAndNeverRepeatsARun) {
  // Runs of 45 minutes (some 50 ms each), so that the shard is killed with runs left.
  std::string longer = kGrid;
  longer.replace(longer.find("max_minutes = 12"), 16, "max_minutes = 45");
  write_file(file_, longer);
  whole("whole");
  ASSERT_EQ(shard("1/3", "s1").status, 0);
  ASSERT_EQ(shard("3/3", "s3").status, 0);
  const std::vector<std::string> args{"sweep", file_.string(), "--shard", "2/3", "--out", dir("s2"),
                                      "--no-figures", "--jobs", "1"};
  const fs::path journal = scratch_ / "s2" / ".journal.jsonl";
  ASSERT_TRUE(kill_at_lines(args, scratch_ / "o.txt", scratch_ / "e.txt", journal, 1 + 1));
  const int kept = count_lines(journal) - 1;
  ASSERT_LT(kept, 4);
  // Merging now is refused: shard 2/3 is incomplete.
  const CliResult early = merge({"s1", "s2", "s3"}, "early");
  EXPECT_EQ(early.status, 2);
  EXPECT_NE(early.err.find("shard 2/3 is incomplete: " + std::to_string(kept) + " of its 4 runs"), std::string::npos)
      << early.err;
  EXPECT_FALSE(fs::exists(scratch_ / "early" / "runs.csv"));
  // The same command again (a job array's task resubmitted) continues where it stopped.
  const CliResult rerun = stigmergy::testing::run_cli(args, scratch_);
  ASSERT_EQ(rerun.status, 0) << rerun.err;
  EXPECT_NE(rerun.err.find("resuming shard 2/3: " + std::to_string(kept) + " of 4 runs"), std::string::npos)
      << rerun.err;
  EXPECT_EQ(count_lines(journal), 1 + 4);  // each run journalled once
  // Rerun once more when complete: nothing computed, nothing added.
  const CliResult again = stigmergy::testing::run_cli(args, scratch_);
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_EQ(count_lines(journal), 1 + 4);
  const CliResult m = merge({"s1", "s2", "s3"}, "merged");
  ASSERT_EQ(m.status, 0) << m.err;
  expect_same_files("whole", "merged");
}

TEST_F(SweepShard, MergesOfTheWrongShardsAreRefusedNamingWhatIsWrong) {
  ASSERT_EQ(shard("1/3", "s1").status, 0);
  ASSERT_EQ(shard("2/3", "s2").status, 0);
  ASSERT_EQ(shard("3/3", "s3").status, 0);
  // Another experiment: the same design with another seed.
  const fs::path other = scratch_ / "other.toml";
  write_file(other, std::string("seed = 99\n") + kGrid);  // before the tables, so at the top level
  ASSERT_EQ(shard("2/3", "foreign", other).status, 0);
  ASSERT_EQ(shard("1/2", "half").status, 0);

  struct Refusal {
    std::vector<std::string> shards;
    std::string message;
  };
  const std::vector<Refusal> refusals{
      {{"s1", "s3"}, "merge: shard 2/3 is missing: every shard of the sweep must be given"},
      {{"s1", "s2", "s2", "s3"}, "shard 2/3 is given 2 times"},
      {{"s1", "foreign", "s3"}, "is a shard of another experiment"},
      {{"s1", "s2", "s3", "half"}, "is shard 1/2, but"},
      {{"s1", "s2", "s3", "nowhere"}, "holds no journal"},
  };
  for (const Refusal& r : refusals) {
    const CliResult m = merge(r.shards, "merged");
    EXPECT_EQ(m.status, 2) << r.message;
    EXPECT_NE(m.err.find(r.message), std::string::npos) << "expected \"" << r.message << "\" in: " << m.err;
    EXPECT_EQ(m.err.find("internal error"), std::string::npos) << m.err;
    EXPECT_FALSE(fs::exists(scratch_ / "merged")) << "a refused merge wrote " << r.message;
  }
  // A shard's directory rerun with another experiment, or another shard, is refused too: never mixed.
  const CliResult mixed = shard("2/3", "s2", other);
  EXPECT_EQ(mixed.status, 2);
  EXPECT_NE(mixed.err.find("--shard"), std::string::npos) << mixed.err;
  const CliResult moved = shard("1/3", "s2");
  EXPECT_EQ(moved.status, 2);
  EXPECT_NE(moved.err.find("shard 2/3, now shard 1/3"), std::string::npos) << moved.err;
  // Bad --shard values.
  for (const char* bad : {"0/3", "4/3", "3", "a/b", "1/0", "-1/2", "1/13"}) {
    const CliResult b = shard(bad, "bad");
    EXPECT_EQ(b.status, 2) << bad;
    EXPECT_NE(b.err.find("--shard"), std::string::npos) << bad << ": " << b.err;
  }
}

}  // namespace
