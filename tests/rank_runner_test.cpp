// The MPI job's protocol (rank_runner.cpp) without MPI: ranks as threads of this process, talking through
// in-process queues behind the same RankLink interface, so that it also runs under ThreadSanitizer. Rank 0
// and two worker ranks compute every run exactly once, each run the same as on one thread, with every rank
// taking a share; a worker rank that is lost with a run in hand makes rank 0 throw RankLost naming the rank and
// the run, and a worker whose rank 0 is lost stops likewise; a rank that made another plan is refused.
#include <algorithm>
#include <condition_variable>
#include <deque>
#include <filesystem>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>

#include "cluster/rank_runner.hpp"
#include "experiment/sweep_plan.hpp"
#include "stigmergy/error.hpp"
#include "stigmergy/sweep.hpp"

namespace stigmergy {
namespace {

// 6 points x 2 replicates of short runs.
constexpr const char* kGrid =
    "name = \"grid\"\nreplicates = 2\nmax_minutes = 8\n"
    "[[factor]]\nkey = \"controller\"\nvalues = [\"rules\", \"immune\"]\n"
    "[[factor]]\nkey = \"robots.speed_mps\"\nrange = { from = 0.04, to = 0.08, levels = 3 }\n";

// Every rank's mailbox, and which ranks are dead.
struct Hub {
  explicit Hub(int ranks) : inbox(ranks), dead(ranks, false), woken(ranks, false) {}
  std::mutex mutex;
  std::condition_variable changed;
  std::vector<std::deque<RankMessage>> inbox;
  std::vector<bool> dead;
  std::vector<bool> woken;
  void kill(int rank) {
    const std::lock_guard<std::mutex> lock(mutex);
    dead[rank] = true;
    changed.notify_all();
  }
};

class QueueLink final : public RankLink {
 public:
  QueueLink(Hub& hub, int rank) : hub_(hub), rank_(rank), reported_(hub.dead.size(), false) {}
  int rank() const override { return rank_; }
  int size() const override { return static_cast<int>(hub_.inbox.size()); }
  std::string describe(int r) const override { return "rank " + std::to_string(r); }
  [[noreturn]] void abort(int) override { std::abort(); }
  void send(int to, int tag, const std::string& body) override {
    const std::lock_guard<std::mutex> lock(hub_.mutex);
    if (hub_.dead[rank_] || hub_.dead[to]) return;  // a dead rank says nothing; nothing reaches one
    hub_.inbox[to].push_back({rank_, tag, body});
    hub_.changed.notify_all();
  }
  std::optional<RankMessage> receive() override {
    const std::lock_guard<std::mutex> lock(hub_.mutex);
    if (hub_.inbox[rank_].empty()) return std::nullopt;
    RankMessage m = std::move(hub_.inbox[rank_].front());
    hub_.inbox[rank_].pop_front();
    return m;
  }
  std::vector<int> wait(double timeout_s) override {
    std::unique_lock<std::mutex> lock(hub_.mutex);
    auto lost = [&] {
      std::vector<int> ranks;
      for (int r = 0; r < size(); ++r)
        if (r != rank_ && hub_.dead[r] && !reported_[r]) ranks.push_back(r);
      return ranks;
    };
    hub_.changed.wait_for(lock, std::chrono::duration<double>(timeout_s), [&] {
      return !hub_.inbox[rank_].empty() || hub_.woken[rank_] || !lost().empty();
    });
    hub_.woken[rank_] = false;
    std::vector<int> ranks = lost();
    for (int r : ranks) reported_[r] = true;
    return ranks;
  }
  void wake() override {
    const std::lock_guard<std::mutex> lock(hub_.mutex);
    hub_.woken[rank_] = true;
    hub_.changed.notify_all();
  }

 private:
  Hub& hub_;
  int rank_;
  std::vector<bool> reported_;
};

class RankRunner : public ::testing::Test {
 protected:
  void SetUp() override {
    plan_ = make_plan(parse_experiment(kGrid, "grid.toml"));
    const std::vector<std::vector<bool>> none(plan_.points, std::vector<bool>(plan_.replicates, false));
    tasks_ = shard_tasks(plan_, Shard{}, none);
  }
  RunnerContext context(std::function<void(SweepRun&&)> on_done) const {
    RunnerContext ctx;
    ctx.scenarios = &plan_.scenarios;
    ctx.seeds = &plan_.seeds;
    ctx.fingerprint = plan_.fingerprint;
    ctx.tick_period_s = 0.01;
    ctx.on_done = std::move(on_done);
    return ctx;
  }
  SweepPlan plan_;
  std::vector<RunTask> tasks_;
};

TEST_F(RankRunner, ThreeRanksComputeEveryRunOnceAsOneThreadDoes) {
  // One thread alone: the reference.
  std::map<std::pair<int, int>, SweepRun> alone;
  std::mutex mutex;
  thread_runner(1)->run(tasks_, context([&](SweepRun&& r) {
    const std::lock_guard<std::mutex> lock(mutex);
    alone[{r.point, r.replicate}] = std::move(r);
  }));
  ASSERT_EQ(alone.size(), 12u);

  Hub hub(3);
  QueueLink link0(hub, 0), link1(hub, 1), link2(hub, 2);
  std::vector<SweepRun> runs;
  std::vector<ServeOutcome> served(3);
  std::thread worker1([&] { served[1] = serve_runs(link1, 1, context(nullptr)); });
  std::thread worker2([&] { served[2] = serve_runs(link2, 2, context(nullptr)); });
  const RunnerStats stats = rank_runner(link0, 1)->run(tasks_, context([&](SweepRun&& r) {
    const std::lock_guard<std::mutex> lock(mutex);
    runs.push_back(std::move(r));
  }));
  worker1.join();
  worker2.join();
  EXPECT_TRUE(served[1].complete);
  EXPECT_TRUE(served[2].complete);
  ASSERT_EQ(runs.size(), 12u);
  std::map<std::pair<int, int>, int> seen;
  for (const SweepRun& r : runs) {
    ++seen[{r.point, r.replicate}];
    const SweepRun& a = alone.at({r.point, r.replicate});
    EXPECT_EQ(r.seed, a.seed);
    EXPECT_EQ(r.clusters, a.clusters);
    EXPECT_EQ(r.largest, a.largest);
    EXPECT_EQ(r.minutes_to_single_cluster, a.minutes_to_single_cluster);
    EXPECT_EQ(r.steps, a.steps);
  }
  EXPECT_EQ(seen.size(), 12u);
  for (const auto& [run, count] : seen) EXPECT_EQ(count, 1);
  ASSERT_EQ(stats.runs_by_rank.size(), 3u);
  EXPECT_EQ(stats.runs_by_rank[0] + stats.runs_by_rank[1] + stats.runs_by_rank[2], 12);
  EXPECT_EQ(stats.workers, 1 + 1 + 2);  // each rank's threads
  EXPECT_EQ(served[1].stats.runs_by_rank.at(0), stats.runs_by_rank[1]);
  EXPECT_EQ(served[2].stats.runs_by_rank.at(0), stats.runs_by_rank[2]);
}

TEST_F(RankRunner, ALostWorkerRankIsNamedWithItsRunAndItsRankZeroLostStopsTheOthers) {
  Hub hub(3);
  QueueLink link0(hub, 0), link1(hub, 1), link2(hub, 2);
  // Rank 2 says hello, asks for one run, takes it, and dies with it in hand.
  RunTask taken;
  std::thread dying([&] {
    for (bool hello = false; !hello;) {
      link2.wait(0.01);
      while (std::optional<RankMessage> m = link2.receive()) hello = hello || m->tag == static_cast<int>(RankTag::kHello);
    }
    link2.send(0, static_cast<int>(RankTag::kHello), plan_.fingerprint + " 1");
    link2.send(0, static_cast<int>(RankTag::kAsk), "1");
    for (bool got = false; !got;) {
      link2.wait(0.01);
      while (std::optional<RankMessage> m = link2.receive())
        if (m->tag == static_cast<int>(RankTag::kRun)) {
          std::istringstream(m->body) >> taken.point >> taken.replicate;
          got = true;
        }
    }
    hub.kill(2);
  });
  std::string lost_worker;
  std::thread worker1([&] {
    try {
      serve_runs(link1, 1, context(nullptr));
    } catch (const RankLost& e) {
      lost_worker = e.what();
    }
  });
  std::string lost;
  try {
    rank_runner(link0, 1)->run(tasks_, context([](SweepRun&&) {}));
  } catch (const RankLost& e) {
    lost = e.what();
  }
  dying.join();
  EXPECT_NE(lost.find("rank 2 was lost part way through the sweep"), std::string::npos) << lost;
  EXPECT_NE(lost.find("while it ran point " + std::to_string(taken.point) + " replicate " +
                      std::to_string(taken.replicate)),
            std::string::npos)
      << lost;
  // Under mpirun, rank 0 now ends the job (MPI_Abort); here it dies, and rank 1 stops, saying so.
  hub.kill(0);
  worker1.join();
  EXPECT_NE(lost_worker.find("rank 0, which hands out the runs and keeps the journal, was lost"), std::string::npos)
      << lost_worker;
}

TEST_F(RankRunner, ARankThatMadeAnotherPlanIsRefused) {
  Hub hub(2);
  QueueLink link0(hub, 0), link1(hub, 1);
  RunnerContext other = context(nullptr);
  other.fingerprint = "0123456789abcdef";
  std::thread worker([&] {
    try {
      serve_runs(link1, 1, other);
    } catch (const RankLost&) {
    }
  });
  try {
    rank_runner(link0, 1)->run(tasks_, context([](SweepRun&&) {}));
    ADD_FAILURE() << "a rank with another plan was not refused";
  } catch (const InputError& e) {
    ASSERT_FALSE(e.problems().empty());
    EXPECT_NE(e.problems()[0].line().find("made another experiment (fingerprint 0123456789abcdef"),
              std::string::npos)
        << e.problems()[0].line();
  }
  hub.kill(0);
  worker.join();
}

}  // namespace
}  // namespace stigmergy
