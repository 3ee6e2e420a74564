// An interrupted `stigmergy reproduce` resumes without recomputing or duplicating a run, and ends with the
// same files, byte for byte, as a sweep that was never interrupted: after SIGKILL (with a torn last journal
// line), after SIGINT (a clean stop, exit 130), and after several SIGKILLs in a row at random moments.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "cli.hpp"
#include <nlohmann/json.hpp>

namespace {

namespace fs = std::filesystem;

const std::vector<std::string> kResultFiles{"runs.csv",     "curves.csv", "summary.csv", "comparisons.csv",
                                            "summary.json", "claims.md"};

std::string read_text(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

using stigmergy::testing::count_lines;
using stigmergy::testing::spawn;
using stigmergy::testing::wait_for;
using stigmergy::testing::wait_for_lines;

class ReproduceResume : public stigmergy::testing::CliTest {
 protected:
  // 3 runs per setting, capped at 60 minutes: long enough for a kill to land in the middle, short enough for
  // the sanitizer builds.
  std::vector<std::string> sweep(const std::string& out, const std::string& jobs, bool resume) const {
    std::vector<std::string> args{"reproduce", "--runs",      "3", "--max-minutes", "60",  "--seed", "5",
                                  "--jobs",    jobs,          "--out", (scratch_ / out).string()};
    if (resume) args.push_back("--resume");
    return args;
  }
  std::vector<std::string> quick(const std::string& out) const {
    std::vector<std::string> args = sweep(out, "2", true);
    args.push_back("--no-figures");
    return args;
  }
  int run(const std::vector<std::string>& args) {
    return wait_for(spawn(args, scratch_ / "stdout.txt", scratch_ / "stderr.txt"));
  }
};

TEST_F(ReproduceResume, KilledAndInterruptedSweepsResumeToTheSameFiles) {
  ASSERT_EQ(run(sweep("whole", "2", false)), 0) << read_text(scratch_ / "stderr.txt");
  const int total_lines = count_lines(scratch_ / "whole" / ".journal.jsonl");  // header + every run
  ASSERT_GE(total_lines, 1 + 6);

  // 1. SIGKILL once a few runs are journalled: nothing but the journal is written.
  const fs::path dir = scratch_ / "cut", journal = dir / ".journal.jsonl";
  ASSERT_TRUE(stigmergy::testing::kill_at_lines(sweep("cut", "1", false), scratch_ / "cut-out.txt",
                                                scratch_ / "cut-err.txt", journal, 1 + 3));
  const int kept = count_lines(journal);
  ASSERT_LT(kept, total_lines) << "the sweep finished before the kill landed";
  for (const std::string& name : kResultFiles) EXPECT_FALSE(fs::exists(dir / name)) << name;
  {
    // As if killed in the middle of a line.
    std::ofstream torn(journal, std::ios::app | std::ios::binary);
    torn << R"({"point":0,"replicate":2,"se)";
  }

  // 2. Resume, and stop it cleanly with SIGINT after a few more runs: exit 130, whole lines only.
  const pid_t pid = spawn(sweep("cut", "2", true), scratch_ / "int-out.txt", scratch_ / "int-err.txt");
  ASSERT_TRUE(wait_for_lines(journal, kept + 2, pid)) << "the resumed sweep ended before it could be interrupted";
  ::kill(pid, SIGINT);
  EXPECT_EQ(wait_for(pid), 130) << read_text(scratch_ / "int-err.txt");
  const std::string interrupted_err = read_text(scratch_ / "int-err.txt");
  EXPECT_NE(interrupted_err.find("a torn last line was discarded"), std::string::npos) << interrupted_err;
  EXPECT_NE(interrupted_err.find("--resume"), std::string::npos) << interrupted_err;
  const std::string text = read_text(journal);
  ASSERT_FALSE(text.empty());
  EXPECT_EQ(text.back(), '\n');
  for (const std::string& name : kResultFiles) EXPECT_FALSE(fs::exists(dir / name)) << name;

  // 3. Resume to the end: the same files as the uninterrupted sweep, and each run journalled once.
  ASSERT_EQ(run(sweep("cut", "2", true)), 0) << read_text(scratch_ / "stderr.txt");
  for (const std::string& name : kResultFiles)
    EXPECT_EQ(read_text(dir / name), read_text(scratch_ / "whole" / name)) << name << " differs after resuming";
  std::istringstream lines(read_text(journal));
  std::string line;
  std::getline(lines, line);  // header
  std::set<std::pair<int, int>> seen;
  int runs = 0;
  while (std::getline(lines, line)) {
    const nlohmann::json j = nlohmann::json::parse(line);
    EXPECT_TRUE(seen.insert({j.at("point").get<int>(), j.at("replicate").get<int>()}).second) << "duplicate: " << line;
    ++runs;
  }
  EXPECT_EQ(runs + 1, total_lines);
}

// A journal with every run exactly once, each line whole; returns the number of runs.
int journalled_runs(const fs::path& journal) {
  std::istringstream lines(read_text(journal));
  std::string line;
  std::getline(lines, line);
  EXPECT_NE(line.find("stigmergy_sweep_journal"), std::string::npos) << line;
  std::set<std::pair<int, int>> seen;
  while (std::getline(lines, line)) {
    const nlohmann::json j = nlohmann::json::parse(line);
    EXPECT_TRUE(seen.insert({j.at("point").get<int>(), j.at("replicate").get<int>()}).second) << "duplicate: " << line;
  }
  return static_cast<int>(seen.size());
}

TEST_F(ReproduceResume, SeveralKillsAtRandomMomentsLoseNothing) {
  // The reference, and its wall time: the kills land at random moments within it.
  const auto start = std::chrono::steady_clock::now();
  ASSERT_EQ(run(quick("whole")), 0) << read_text(scratch_ / "stderr.txt");
  const double whole_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const int total_runs = journalled_runs(scratch_ / "whole" / ".journal.jsonl");

  // Each attempt resumes what the last one left and is killed after a random delay in [0, whole_s / 8]: on
  // average a sixteenth of the sweep each time, so the kills land in the middle of something (a run, a journal
  // append, the header, the final files), and the first three always land, even should later attempts run
  // twice as fast as the reference.
  const fs::path dir = scratch_ / "cut", journal = dir / ".journal.jsonl";
  std::mt19937 moments(20261213);
  std::uniform_real_distribution<double> delay_s(0.0, whole_s / 8);
  int kills = 0;
  for (int attempt = 0; attempt < 8; ++attempt) {
    const pid_t pid = spawn(quick("cut"), scratch_ / "kill-out.txt", scratch_ / "kill-err.txt");
    std::this_thread::sleep_for(std::chrono::duration<double>(delay_s(moments)));
    ::kill(pid, SIGKILL);
    const int status = wait_for(pid);
    if (status == 0) break;  // it finished before the kill
    ASSERT_EQ(status, 128 + SIGKILL) << read_text(scratch_ / "kill-err.txt");
    ++kills;
    // A killed sweep leaves whole journal lines, but for at most a torn last one (discarded on resume).
    if (fs::exists(journal)) {
      std::istringstream lines(read_text(journal));
      std::vector<std::string> whole;
      for (std::string line; std::getline(lines, line);) whole.push_back(line);
      if (!whole.empty() && !read_text(journal).ends_with('\n')) whole.pop_back();
      for (const std::string& line : whole)
        EXPECT_TRUE(nlohmann::json::accept(line)) << "kill " << kills << ": a broken line before the end: " << line;
    }
  }
  EXPECT_GE(kills, 3) << "too few kills landed before the sweep ended";
  RecordProperty("kills", kills);

  // The last resume runs to the end: the same six files, byte for byte; every run journalled once; and no
  // temporary file left behind.
  ASSERT_EQ(run(quick("cut")), 0) << read_text(scratch_ / "stderr.txt");
  for (const std::string& name : kResultFiles)
    EXPECT_EQ(read_text(dir / name), read_text(scratch_ / "whole" / name)) << name << " differs after " << kills
                                                                           << " kills";
  EXPECT_EQ(journalled_runs(journal), total_runs);
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
    EXPECT_NE(e.path().extension(), ".tmp") << "left behind: " << e.path();
    EXPECT_NE(e.path().filename().string().rfind(".stigmergy-staging-", 0), 0u) << "left behind: " << e.path();
  }
}

}  // namespace
