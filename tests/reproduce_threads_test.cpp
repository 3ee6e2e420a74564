// The parallel reproduce runner in process, where ThreadSanitizer sees every thread (`make tsan` runs the
// Reproduce* tests in a -fsanitize=thread build): workers share the work index, the journal and the
// progress; a stop from another thread mid-sweep keeps whole journal lines; the files never depend on --jobs.
#include <atomic>
#include <chrono>
#include <filesystem>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "cli.hpp"
#include "stigmergy/reproduce.hpp"
#include "stigmergy/scenario.hpp"

namespace stigmergy {
namespace {

namespace fs = std::filesystem;
using testing::read_file;

const char* const kFiles[] = {"runs.csv", "curves.csv", "summary.csv", "comparisons.csv", "summary.json", "claims.md"};

class ReproduceThreads : public testing::CliTest {
 protected:
  ReproduceOptions options(const std::string& out, int jobs) const {
    ReproduceOptions o;
    o.base = paper_scenario();
    o.base.seed = 3;
    o.base.measure.max_minutes = 20;
    o.runs = 3;
    o.jobs = jobs;
    o.out_dir = (scratch_ / out).string();
    o.progress_period_s = 0.001;  // the calling thread reads the counters while the workers write them
    return o;
  }
};

TEST_F(ReproduceThreads, ManyWorkersWriteTheSameFilesAsOne) {
  ReproduceOptions one = options("one", 1), four = options("four", 4);
  int progress_calls = 0;
  four.on_progress = [&](const ReproduceProgress& p) {
    ++progress_calls;
    EXPECT_LE(p.done_runs, p.total_runs);
  };
  ASSERT_TRUE(reproduce(one).complete);
  const ReproduceOutcome outcome = reproduce(four);
  ASSERT_TRUE(outcome.complete);
  EXPECT_EQ(outcome.computed_runs, outcome.total_runs);
  EXPECT_GT(progress_calls, 0);
  for (const char* name : kFiles)
    EXPECT_EQ(read_file(scratch_ / "four" / name), read_file(scratch_ / "one" / name)) << name;
}

TEST_F(ReproduceThreads, AStopFromAnotherThreadKeepsWholeLinesAndResumes) {
  std::atomic<bool> stop{false};
  ReproduceOptions o = options("cut", 4);
  o.stop = &stop;
  std::atomic<int> done{0};
  o.on_progress = [&](const ReproduceProgress& p) { done.store(p.done_runs); };
  std::thread stopper([&] {
    // Stop once a few runs are journalled (or after 20 s, should the sweep be slow).
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (done.load() < 3 && std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    stop.store(true);
  });
  const ReproduceOutcome cut = reproduce(o);
  stopper.join();
  const std::string journal = read_file(scratch_ / "cut" / kReproduceJournal);
  ASSERT_FALSE(journal.empty());
  EXPECT_EQ(journal.back(), '\n');
  if (!cut.complete) {
    for (const char* name : kFiles) EXPECT_FALSE(fs::exists(scratch_ / "cut" / name)) << name;
  }

  ReproduceOptions again = options("cut", 4);
  again.resume = true;
  const ReproduceOutcome resumed = reproduce(again);
  ASSERT_TRUE(resumed.complete);
  EXPECT_EQ(resumed.resumed_runs, cut.computed_runs);
  EXPECT_EQ(resumed.resumed_runs + resumed.computed_runs, resumed.total_runs);
  ASSERT_TRUE(reproduce(options("whole", 2)).complete);
  for (const char* name : kFiles)
    EXPECT_EQ(read_file(scratch_ / "cut" / name), read_file(scratch_ / "whole" / name)) << name;
}

}  // namespace
}  // namespace stigmergy
