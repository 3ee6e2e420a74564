// `mpirun -np N stigmergy sweep/reproduce` through the real binary, on this one machine (--oversubscribe):
// 1, 2 and 3 ranks give the files of --jobs 1 byte for byte, for a sweep and for reproduce; a worker rank
// SIGKILLed part way ends the job with a message naming the rank and its run, the journal stays whole and
// --resume gives the same files; a command that does not run across ranks is refused under mpirun.
// Skipped, saying why, when stigmergy was built without MPI (STIGMERGY_MPIEXEC undefined).
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "cli.hpp"
#include "sweep_files.hpp"

namespace {

namespace fs = std::filesystem;
using namespace stigmergy::testing;  // NOLINT: the CLI helpers and the shared sweep files

#ifdef STIGMERGY_MPIEXEC
// mpirun on this machine: more ranks than cores, as root when the tests run as root.
std::vector<std::string> mpirun(int ranks) {
  std::vector<std::string> words{STIGMERGY_MPIEXEC, "--oversubscribe", "-np", std::to_string(ranks)};
  if (::geteuid() == 0) words.push_back("--allow-run-as-root");
  return words;
}
#endif

class SweepMpi : public stigmergy::testing::CliTest {
 protected:
  void SetUp() override {
#ifndef STIGMERGY_MPIEXEC
    GTEST_SKIP() << "stigmergy was built without MPI (no libopenmpi-dev, or STIGMERGY_MPI=OFF)";
#else
    CliTest::SetUp();
    file_ = scratch_ / "g.toml";
    write_file(file_, kGrid);
#endif
  }
  std::string dir(const std::string& name) const { return (scratch_ / name).string(); }
  // The binary under `ranks` MPI processes.
  CliResult under_mpi(int ranks, const std::vector<std::string>& args) {
    std::string prefix;
#ifdef STIGMERGY_MPIEXEC
    for (const std::string& w : mpirun(ranks)) prefix += "'" + w + "' ";
#else
    (void)ranks;  // without MPI every test skips in SetUp
#endif
    return stigmergy::testing::run_cli(args, scratch_, prefix);
  }
  std::vector<std::string> sweep_args(const std::string& out, std::vector<std::string> extra = {}) const {
    std::vector<std::string> args{"sweep", file_.string(), "--out", dir(out), "--no-figures", "--jobs", "1"};
    args.insert(args.end(), extra.begin(), extra.end());
    return args;
  }
  void expect_same_files(const std::vector<std::string>& names, const std::string& a, const std::string& b) {
    for (const std::string& name : names) {
      if (!fs::exists(scratch_ / a / name)) {  // effects.csv: Morris only; main_effects.csv, interaction.csv: grids
        EXPECT_FALSE(fs::exists(scratch_ / b / name)) << b << "/" << name;
        continue;
      }
      ASSERT_TRUE(fs::exists(scratch_ / b / name)) << b << "/" << name;
      EXPECT_EQ(read_file(scratch_ / a / name), read_file(scratch_ / b / name)) << b << "/" << name << " differs";
    }
  }
  fs::path file_;
};

// The runs each rank did, from the summary line "... runs per rank 4, 5, 3) ...".
std::vector<int> runs_per_rank(const std::string& out) {
  std::smatch m;
  std::vector<int> counts;
  if (!std::regex_search(out, m, std::regex("runs per rank ([0-9, ]+)\\)"))) return counts;
  std::istringstream in(m[1].str());
  for (std::string n; std::getline(in, n, ',');) counts.push_back(std::stoi(n));
  return counts;
}

TEST_F(SweepMpi, OneTwoAndThreeRanksGiveTheFilesOfOneWorker) {
  const CliResult one = stigmergy::testing::run_cli(sweep_args("jobs1"), scratch_);
  ASSERT_EQ(one.status, 0) << one.err;
  for (int ranks : {1, 2, 3}) {
    const std::string out = "np" + std::to_string(ranks);
    const CliResult r = under_mpi(ranks, sweep_args(out));
    ASSERT_EQ(r.status, 0) << "mpirun -np " << ranks << ": " << r.err;
    expect_same_files(kSweepFiles, "jobs1", out);
    const std::vector<int> shares = runs_per_rank(r.out);
    ASSERT_EQ(shares.size(), static_cast<std::size_t>(ranks)) << r.out;
    int total = 0;
    for (int s : shares) total += s;
    EXPECT_EQ(total, 12) << r.out;
    // Rank 0 alone writes: one summary line, one journal of 12 runs.
    EXPECT_EQ(count_lines(scratch_ / out / ".journal.jsonl"), 1 + 12);
  }
}

TEST_F(SweepMpi, ReproduceUnderTwoAndThreeRanksGivesTheFilesOfOneWorker) {
  auto args = [&](const std::string& out) {
    return std::vector<std::string>{"reproduce", "--runs", "2", "--max-minutes", "15", "--jobs", "1", "--no-figures",
                                    "--out", dir(out)};
  };
  const CliResult one = stigmergy::testing::run_cli(args("jobs1"), scratch_);
  ASSERT_EQ(one.status, 0) << one.err;
  for (int ranks : {2, 3}) {
    const std::string out = "np" + std::to_string(ranks);
    const CliResult r = under_mpi(ranks, args(out));
    ASSERT_EQ(r.status, 0) << "mpirun -np " << ranks << ": " << r.err;
    expect_same_files(kReproduceFiles, "jobs1", out);
  }
}

TEST_F(SweepMpi, OtherCommandsAreRefusedAcrossRanks) {
  const CliResult r = under_mpi(2, {"run", "--scenario", std::string(STIGMERGY_DATA_DIR) + "/scenarios/paper.toml"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("only sweep, reproduce and calibrate run across MPI ranks"), std::string::npos) << r.err;
}

#ifdef STIGMERGY_MPIEXEC
// The pid of the process of MPI rank `rank` whose environment holds `tag` (this test's job, not another's).
int pid_of_rank(int rank, const std::string& tag) {
  const std::string want_rank = "OMPI_COMM_WORLD_RANK=" + std::to_string(rank);
  for (const fs::directory_entry& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream in(e.path() / "environ", std::ios::binary);
    std::string env((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    bool has_rank = false, has_tag = false;
    std::istringstream vars(env);
    for (std::string v; std::getline(vars, v, '\0');) {
      has_rank = has_rank || v == want_rank;
      has_tag = has_tag || v == tag;
    }
    if (has_rank && has_tag) return std::stoi(name);
  }
  return -1;
}
#endif

TEST_F(SweepMpi, AKilledWorkerRankStopsTheJobNamingItAndResumeFinishes) {
#ifdef STIGMERGY_MPIEXEC
  // Runs of 45 minutes (some 50 ms each), so that rank 2 is killed with runs left.
  std::string longer = kGrid;
  longer.replace(longer.find("max_minutes = 12"), 16, "max_minutes = 45");
  write_file(file_, longer);
  const CliResult one = stigmergy::testing::run_cli(sweep_args("jobs1"), scratch_);
  ASSERT_EQ(one.status, 0) << one.err;
  // This job's ranks carry a tag of their own in their environment (mpirun -x), to find rank 2's pid.
  const std::string tag = "STIGMERGY_TEST_JOB=" + std::to_string(::getpid());
  std::vector<std::string> command = mpirun(3);
  command.insert(command.end(), {"-x", tag, STIGMERGY_BINARY});
  const std::vector<std::string> args = sweep_args("cut", {"--resume"});
  command.insert(command.end(), args.begin(), args.end());
  // mpirun through the shell (spawn() starts the binary itself).
  std::string line = "exec";
  for (const std::string& w : command) line += " '" + w + "'";
  const fs::path journal = scratch_ / "cut" / ".journal.jsonl";
  const pid_t job = ::fork();
  if (job == 0) {
    const std::string out = (scratch_ / "o.txt").string(), err = (scratch_ / "e.txt").string();
    std::freopen(out.c_str(), "w", stdout);
    std::freopen(err.c_str(), "w", stderr);
    ::execl("/bin/sh", "sh", "-c", line.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  int victim = -1;
  for (int tries = 0; tries < 5000 && victim < 0; ++tries) {
    victim = pid_of_rank(2, tag);
    if (victim < 0) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ASSERT_GT(victim, 0) << "rank 2 not found";
  ASSERT_TRUE(stigmergy::testing::wait_for_lines(journal, 1 + 2, job)) << read_file(scratch_ / "e.txt");
  ::kill(victim, SIGKILL);
  const int status = stigmergy::testing::wait_for(job);
  const std::string err = read_file(scratch_ / "e.txt");
  EXPECT_NE(status, 0) << err;
  EXPECT_NE(err.find("rank 2 (pid " + std::to_string(victim)), std::string::npos) << err;
  EXPECT_NE(err.find("was lost part way through the sweep"), std::string::npos) << err;
  EXPECT_NE(err.find("--resume finishes the sweep"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(scratch_ / "cut" / "runs.csv"));
  const int kept = count_lines(journal) - 1;
  EXPECT_LT(kept, 12);
  // The same command again, with --resume: the files of one worker, each run journalled once.
  const CliResult resumed = under_mpi(3, args);
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_NE(resumed.err.find("resuming: " + std::to_string(kept) + " of 12 runs"), std::string::npos) << resumed.err;
  expect_same_files(kSweepFiles, "jobs1", "cut");
  EXPECT_EQ(count_lines(journal), 1 + 12);
#endif
}

}  // namespace

// Issue 23: bad input under mpirun was the right line and exit 2, then Open MPI's MPI_ABORT banner or (3 runs
// of 6) "ORTE_ERROR_LOG ... Data unpack would read past end of buffer" as the ranks were killed. Now the ranks
// agree through rank 0, which prints the lines once, and each calls MPI_Finalize and exits 2. mpirun still
// reports a non-zero status in a box of its own, which `mpirun -q` leaves out: with -q stderr is exactly the
// line. Under the plain mpirun every case runs three times, since the errors came and went.
TEST_F(SweepMpi, BadInputIsOneLineAndStatus2OnEveryRankWithoutAnAbort) {
#ifdef STIGMERGY_MPIEXEC
  const fs::path bad = scratch_ / "bad.toml";
  write_file(bad, "desing = \"grid\"\n");
  write_file(scratch_ / "afile", "not a directory\n");
  struct Case {
    const char* name;
    std::string command;  // each rank's, through sh -c; $R is its rank
    std::string line;     // the one line of stderr, after "stigmergy: error: "
  };
  const std::string binary = std::string("'") + STIGMERGY_BINARY + "'";
  auto sweep = [&](const fs::path& file, const std::string& out) {
    return binary + " sweep '" + file.string() + "' --out '" + dir(out) + "' --no-figures --jobs 1";
  };
  const std::vector<Case> cases{
      // Every rank reads the same bad file.
      {"a bad experiment file", sweep(bad, "res"), bad.string() + ": desing = \"grid\": unknown key (line 1)"},
      // Only rank 0 writes: only it finds --out unusable, while the others wait for runs.
      {"an --out only rank 0 uses", sweep(file_, "afile"),
       "--out = " + dir("afile") + ": a file is in the way: the output must be a directory"},
      // Only rank 1 cannot read its file (another node's view, say): rank 0 names it.
      {"a file only rank 1 finds bad",
       "if [ \"$R\" = 1 ]; then exec " + sweep(bad, "res") + "; else exec " + sweep(file_, "res") + "; fi",
       "rank 1: " + bad.string() + ": desing = \"grid\": unknown key (line 1)"},
  };
  for (const Case& c : cases) {
    // -q: mpirun's own box about a non-zero status left out; "every": mpirun waits for every rank instead of
    // killing the others once one has ended non-zero, so that each rank's status is its own. The plain mpirun,
    // where the noise was, three times.
    for (const char* variant : {"", "", "", "-q", "every"}) {
      {
        const bool quiet = *variant != 0, every = std::string(variant) == "every";
        fs::remove(scratch_ / "statuses");
        // Each rank's own exit status, written once it has ended.
        const std::string per_rank = "R=$OMPI_COMM_WORLD_RANK; (" + c.command + "); s=$?; echo \"$R $s\" >> '" +
                                     (scratch_ / "statuses").string() + "'; exit $s";
        std::string line;
        for (const std::string& w : mpirun(3)) line += "'" + w + "' ";
        if (quiet) line += "-q ";
        if (every) line += "--mca orte_abort_on_non_zero_status 0 ";
        line += "sh -c '" + [&] {
          std::string quoted;
          for (char ch : per_rank) quoted += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
          return quoted;
        }() + "' > '" + (scratch_ / "o.txt").string() + "' 2> '" + (scratch_ / "e.txt").string() + "'";
        const int raw = std::system(line.c_str());
        ASSERT_TRUE(WIFEXITED(raw)) << c.name;
        const std::string err = read_file(scratch_ / "e.txt");
        const std::string what = std::string(c.name) + " (mpirun " + variant + ")";
        if (quiet) {
          EXPECT_EQ(err, "stigmergy: error: " + c.line + "\n") << what;
        } else {
          EXPECT_EQ(err.rfind("stigmergy: error: " + c.line + "\n", 0), 0u) << what << ": " << err;
          for (const char* noise : {"MPI_ABORT", "ORTE_ERROR_LOG", "PMIX ERROR", "unpack", "killed"})
            EXPECT_EQ(err.find(noise), std::string::npos) << what << ": " << noise << " in " << err;
          std::size_t lines = 0;
          for (std::size_t at = err.find("stigmergy: error:"); at != std::string::npos;
               at = err.find("stigmergy: error:", at + 1))
            ++lines;
          EXPECT_EQ(lines, 1u) << what << ": " << err;
        }
        if (every) {
          std::vector<std::string> statuses;
          std::istringstream in(read_file(scratch_ / "statuses"));
          for (std::string s; std::getline(in, s);) statuses.push_back(s);
          std::sort(statuses.begin(), statuses.end());
          EXPECT_EQ(statuses, (std::vector<std::string>{"0 2", "1 2", "2 2"})) << what;
        } else {
          EXPECT_EQ(WEXITSTATUS(raw), 2) << what << ": " << err;
        }
        EXPECT_FALSE(fs::exists(scratch_ / "res")) << what << ": bad input left a directory";
      }
    }
  }
#endif
}
