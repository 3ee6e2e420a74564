// The Slurm scripts of scripts/cluster/ run for real, with the environment Slurm would give them: the job
// array's tasks (sweep-shards.sbatch) and the merge job (merge.sbatch) give the files of the sweep on one
// machine; submit-shards.sh submits the array and a merge that waits for it (afterok), checked through a
// stand-in sbatch that records its arguments; sweep-mpi.sbatch runs mpirun (when stigmergy has MPI).
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cli.hpp"
#include "sweep_files.hpp"

namespace {

namespace fs = std::filesystem;
using stigmergy::testing::read_file;
using stigmergy::testing::kGrid;
using stigmergy::testing::write_file;

const fs::path kScripts = fs::path(STIGMERGY_DATA_DIR) / ".." / "scripts" / "cluster";
const std::vector<std::string> kSweepFiles{"design.csv", "runs.csv", "points.csv", "response.csv", "main_effects.csv",
                                           "interaction.csv"};

class ClusterScripts : public stigmergy::testing::CliTest {
 protected:
  void SetUp() override {
    CliTest::SetUp();
    write_file(scratch_ / "g.toml", kGrid);
  }
  // Runs `command` with sh in the scratch directory, the binary as STIGMERGY; the exit status.
  int shell(const std::string& command) {
    const std::string line = "cd '" + scratch_.string() + "' && export STIGMERGY='" + STIGMERGY_BINARY + "' && " + command +
                             " >>'" + (scratch_ / "out.txt").string() + "' 2>>'" + (scratch_ / "err.txt").string() +
                             "'";
    const int raw = std::system(line.c_str());
    return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  }
  std::string script(const std::string& name) const { return "'" + (kScripts / name).string() + "'"; }
  void expect_same_files(const fs::path& a, const fs::path& b) {
    for (const std::string& name : kSweepFiles) {
      ASSERT_TRUE(fs::exists(b / name)) << b / name << "\n" << read_file(scratch_ / "err.txt");
      EXPECT_EQ(read_file(a / name), read_file(b / name)) << name;
    }
  }
};

TEST_F(ClusterScripts, AnArrayOfShardsAndItsMergeGiveTheFilesOfOneMachine) {
  ASSERT_EQ(shell("\"$STIGMERGY\" sweep g.toml --out whole --no-figures --jobs 1"), 0);
  for (int k : {2, 3, 1})
    ASSERT_EQ(shell("SLURM_ARRAY_TASK_ID=" + std::to_string(k) +
                    " SLURM_ARRAY_TASK_MIN=1 SLURM_ARRAY_TASK_MAX=3 SLURM_CPUS_PER_TASK=1 bash " +
                    script("sweep-shards.sbatch") + " g.toml out"),
              0)
        << read_file(scratch_ / "err.txt");
  // Task 2 resubmitted alone (sbatch --array=2, SHARDS=3): it resumes and adds nothing.
  ASSERT_EQ(shell("SHARDS=3 SLURM_ARRAY_TASK_ID=2 SLURM_ARRAY_TASK_MIN=2 SLURM_ARRAY_TASK_MAX=2 bash " +
                  script("sweep-shards.sbatch") + " g.toml out"),
            0)
      << read_file(scratch_ / "err.txt");
  EXPECT_EQ(stigmergy::testing::count_lines(scratch_ / "out" / "shard-2" / ".journal.jsonl"), 1 + 4);
  // ...but without SHARDS, an array that is not 1-N is refused rather than run as another shard count.
  EXPECT_EQ(shell("SLURM_ARRAY_TASK_ID=2 SLURM_ARRAY_TASK_MIN=2 SLURM_ARRAY_TASK_MAX=2 bash " +
                  script("sweep-shards.sbatch") + " g.toml out"),
            2);
  ASSERT_EQ(shell("bash " + script("merge.sbatch") + " out --no-figures"), 0) << read_file(scratch_ / "err.txt");
  expect_same_files(scratch_ / "whole", scratch_ / "out" / "merged");
}

TEST_F(ClusterScripts, SubmitShardsSubmitsTheArrayAndAMergeAfterIt) {
  // A stand-in sbatch: records its arguments, answers a job id as --parsable does.
  fs::create_directories(scratch_ / "bin");
  write_file(scratch_ / "bin" / "sbatch",
             "#!/bin/sh\necho \"$*\" >> \"$(dirname \"$0\")/../sbatch.log\"\n"
             "n=$(wc -l < \"$(dirname \"$0\")/../sbatch.log\")\necho $((100 + n))\n");
  fs::permissions(scratch_ / "bin" / "sbatch", fs::perms::owner_all);
  ASSERT_EQ(shell("PATH=\"$PWD/bin:$PATH\" SBATCH_OPTIONS='--partition=short' bash " + script("submit-shards.sh") +
                  " 16 g.toml out --replicates 3"),
            0)
      << read_file(scratch_ / "err.txt");
  const std::string log = read_file(scratch_ / "sbatch.log");
  EXPECT_NE(log.find("--parsable --partition=short --array=1-16 "), std::string::npos) << log;
  EXPECT_NE(log.find("sweep-shards.sbatch g.toml out --replicates 3\n"), std::string::npos) << log;
  EXPECT_NE(log.find("--parsable --dependency=afterok:101 "), std::string::npos) << log;
  EXPECT_NE(log.find("merge.sbatch out\n"), std::string::npos) << log;
  EXPECT_EQ(shell("PATH=\"$PWD/bin:$PATH\" bash " + script("submit-shards.sh") + " 0 g.toml out"), 2);
}

TEST_F(ClusterScripts, SweepMpiRunsTheSweepAndACalibrationUnderMpirun) {
#ifndef STIGMERGY_MPIEXEC
  GTEST_SKIP() << "stigmergy was built without MPI";
#else
  ASSERT_EQ(shell("\"$STIGMERGY\" sweep g.toml --out whole --no-figures --jobs 1"), 0);
  const std::string root = ::geteuid() == 0 ? " --allow-run-as-root" : "";
  ASSERT_EQ(shell("PATH=\"$(dirname '" STIGMERGY_MPIEXEC "'):$PATH\" SLURM_CPUS_PER_TASK=1 MPIRUN_OPTIONS='-np 2 "
                  "--oversubscribe" + root + "' bash " + script("sweep-mpi.sbatch") + " g.toml mpi"),
            0)
      << read_file(scratch_ / "err.txt");
  EXPECT_NE(read_file(scratch_ / "out.txt").find("on 2 MPI ranks"), std::string::npos) << read_file(scratch_ / "out.txt");
  expect_same_files(scratch_ / "whole", scratch_ / "mpi");
  // A calibration: the same script with --calibrate FILE.
  write_file(scratch_ / "c.toml",
             "replicates = 1\nmax_minutes = 5\n[abc]\npopulation = 3\ngenerations = 2\n"
             "[[parameter]]\nkey = \"robots.speed_mps\"\nrange = { from = 0.04, to = 0.08 }\n"
             "[[target]]\nname = \"c\"\nstatistic = \"clusters_at\"\nminute = 5\nsetting = { controller = \"rules\" }\n"
             "observed = 30\nscale = 5\n");
  ASSERT_EQ(shell("PATH=\"$(dirname '" STIGMERGY_MPIEXEC "'):$PATH\" SLURM_CPUS_PER_TASK=1 MPIRUN_OPTIONS='-np 2 "
                  "--oversubscribe" + root + "' bash " + script("sweep-mpi.sbatch") + " --calibrate c.toml cal"),
            0)
      << read_file(scratch_ / "err.txt");
  EXPECT_NE(read_file(scratch_ / "out.txt").find("calibrate: 2 generations"), std::string::npos)
      << read_file(scratch_ / "out.txt");
  EXPECT_TRUE(fs::exists(scratch_ / "cal" / "posterior.csv"));
#endif
}

}  // namespace
