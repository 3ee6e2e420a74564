#include "cluster/rank_runner.hpp"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <sstream>
#include <thread>
#include <utility>

#include <fmt/format.h>

#include "stigmergy/error.hpp"

namespace stigmergy {

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

constexpr double kWorkerWaitS = 0.25;  // how often a waiting rank looks at its stop flag

void send(RankLink& link, int to, RankTag tag, const std::string& body) { link.send(to, static_cast<int>(tag), body); }

std::string run_name(const RunTask& t) { return fmt::format("point {} replicate {}", t.point, t.replicate); }

std::string exception_text(const std::exception_ptr& e) {
  try {
    std::rethrow_exception(e);
  } catch (const std::exception& x) {
    return x.what();
  } catch (...) {
    return "an unknown exception";
  }
}

// A rank's hello with another fingerprint than rank 0's.
InputError another_experiment(const RankLink& link, int r, const std::string& theirs, const std::string& ours) {
  return InputError(Problem{link.describe(r), "", "",
                            fmt::format("made another experiment (fingerprint {}; rank 0's is {}): every rank must be "
                                        "started with the same command line and see the same files",
                                        theirs, ours)});
}

// Rank 0's view of each other rank.
struct Remote {
  bool hello = false;  // its fingerprint came back and matched
  int jobs = 0;
  int owed = 0;        // runs asked for and not yet handed out
  std::vector<RunTask> running;
  bool bye = false;    // stopped; nothing more comes from it
  int runs = 0;        // returned in this call
};

class RankRunner final : public SweepRunner {
 public:
  RankRunner(RankLink& link, int jobs, std::optional<Greeting> greeting)
      : link_(link), jobs_(jobs), greeting_(std::move(greeting)) {}

  RunnerStats run(const std::vector<RunTask>& tasks, const RunnerContext& ctx) override {
    const int size = link_.size();
    std::vector<Remote> remotes(size);
    TaskPool pool(tasks);
    std::atomic<bool> halt{false};  // a failure here: rank 0's threads abandon their runs too
    std::exception_ptr failure;
    bool stopping = false;
    RunnerStats stats;
    stats.workers = jobs_;
    stats.runs_by_rank.assign(size, 0);

    // The greeting stands for the first call's hello alone: an experiment of rounds (calibrate) greets again.
    const std::optional<Greeting> greeting = std::exchange(greeting_, std::nullopt);
    if (greeting) {
      for (int r = 1; r < size; ++r) {
        remotes[r].hello = true;
        remotes[r].jobs = greeting->jobs.at(r);
        stats.workers += remotes[r].jobs;
      }
    } else {
      for (int r = 1; r < size; ++r) send(link_, r, RankTag::kHello, ctx.fingerprint);
    }

    // Rank 0's own threads, on a thread of their own: this one speaks MPI (MPI_THREAD_FUNNELED).
    RunnerContext local = ctx;
    local.abort = &halt;
    local.tick = nullptr;
    local.on_done = [&](SweepRun&& r) {
      ctx.on_done(std::move(r));
      link_.wake();
    };
    RunnerStats local_stats;
    std::exception_ptr local_error;
    std::atomic<bool> local_done{false};
    std::thread threads([&] {
      try {
        local_stats = run_threads(jobs_, pool, local);
      } catch (...) {
        local_error = std::current_exception();
      }
      local_done.store(true);
      link_.wake();
    });

    auto fail = [&](std::exception_ptr e) {
      if (!failure) failure = std::move(e);
      halt.store(true);
    };
    auto stop_all = [&](const char* why) {
      stopping = true;
      for (int r = 1; r < size; ++r)
        if (!remotes[r].bye) send(link_, r, RankTag::kStop, why);
    };
    auto hand_out = [&](int r) {
      Remote& m = remotes[r];
      while (m.owed > 0 && !stopping && !halt.load()) {
        const std::optional<RunTask> t = pool.take();
        if (!t) break;
        m.running.push_back(*t);
        --m.owed;
        // A task that carries its scenario goes with the line that remakes it there.
        send(link_, r, RankTag::kRun,
             t->scenario && ctx.describe ? fmt::format("{} {}\n{}", t->point, t->replicate, ctx.describe(*t))
                                         : fmt::format("{} {}", t->point, t->replicate));
      }
    };
    auto handle = [&](RankMessage& msg) {
      const int r = msg.from;
      if (r <= 0 || r >= size) return;
      Remote& m = remotes[r];
      switch (static_cast<RankTag>(msg.tag)) {
        case RankTag::kHello: {
          std::istringstream in(msg.body);
          std::string fingerprint;
          in >> fingerprint >> m.jobs;
          if (fingerprint != ctx.fingerprint) {
            fail(std::make_exception_ptr(another_experiment(link_, r, fingerprint, ctx.fingerprint)));
            return;
          }
          m.hello = true;
          stats.workers += m.jobs;
          break;
        }
        case RankTag::kAsk:
          m.owed += std::max(0, std::atoi(msg.body.c_str()));
          hand_out(r);
          break;
        case RankTag::kDone: {
          SweepRun run;
          try {
            run = parse_journal_run_line(msg.body);
          } catch (const std::exception& e) {
            fail(std::make_exception_ptr(
                std::runtime_error(fmt::format("{} returned a run that cannot be read: {}", link_.describe(r), e.what()))));
            return;
          }
          const auto it = std::find_if(m.running.begin(), m.running.end(), [&](const RunTask& t) {
            return t.point == run.point && t.replicate == run.replicate;
          });
          if (it == m.running.end() ||
              run.seed != (it->scenario ? it->seed : (*ctx.seeds)[run.point][run.replicate])) {
            fail(std::make_exception_ptr(std::runtime_error(
                fmt::format("{} returned point {} replicate {} (seed {}), which it was not given", link_.describe(r),
                            run.point, run.replicate, run.seed))));
            return;
          }
          m.running.erase(it);
          stats.simulation_s += run.wall_s;
          stats.simulation_cpu_s += run.cpu_s;
          ++m.runs;
          ctx.on_done(std::move(run));  // may throw (the journal): stops the sweep
          ++m.owed;
          hand_out(r);
          break;
        }
        case RankTag::kFailed:
          fail(std::make_exception_ptr(std::runtime_error(fmt::format("{}: {}", link_.describe(r), msg.body))));
          break;
        case RankTag::kSignal:
          if (stats.stopped_by.empty()) stats.stopped_by = fmt::format("{} was sent {}", link_.describe(r), msg.body);
          break;
        case RankTag::kEnd:
          // Bad input on that rank (a file it cannot read, say): the job ends quietly (MpiJob::end), its lines
          // printed by rank 0.
          m.bye = true;
          fail(std::make_exception_ptr(JobEnded(std::atoi(msg.body.c_str()))));
          break;
        case RankTag::kBye:
          m.bye = true;
          break;
        default:
          break;
      }
    };

    Clock::time_point last_tick = Clock::now();
    if (ctx.tick) ctx.tick();
    try {
      if (greeting)
        for (RankMessage msg : greeting->early) handle(msg);
      for (;;) {
        while (std::optional<RankMessage> msg = link_.receive()) handle(*msg);
        if (failure) break;
        const bool asked_to_stop =
            (ctx.stop && ctx.stop->load()) || (ctx.abort && ctx.abort->load()) || !stats.stopped_by.empty();
        if (!stopping && asked_to_stop) {
          halt.store(true);
          stop_all("stopped");
        }
        bool remote_idle = true;
        for (int r = 1; r < size; ++r) remote_idle = remote_idle && remotes[r].running.empty();
        if (!stopping && pool.left() == 0 && remote_idle && local_done.load()) stop_all("complete");
        bool all_bye = true;
        for (int r = 1; r < size; ++r) all_bye = all_bye && remotes[r].bye;
        if (stopping && all_bye && local_done.load()) break;
        if (ctx.tick && seconds_since(last_tick) >= ctx.tick_period_s) {
          ctx.tick();
          last_tick = Clock::now();
        }
        for (int r : link_.wait(ctx.tick_period_s)) {
          if (remotes[r].bye) continue;  // it said goodbye and ended: no loss
          std::vector<std::string> runs;
          for (const RunTask& t : remotes[r].running) runs.push_back(run_name(t));
          fail(std::make_exception_ptr(RankLost(fmt::format(
              "{} was lost part way through the sweep (its lifeline to rank 0 closed: the process died or was "
              "killed, or its node failed) {}",
              link_.describe(r),
              runs.empty() ? std::string("while it had no run")
                           : fmt::format("while it ran {}", fmt::join(runs, " and "))))));
        }
        if (failure) break;
      }
    } catch (...) {
      fail(std::current_exception());
    }
    if (failure) halt.store(true);
    threads.join();
    if (failure) std::rethrow_exception(failure);
    if (local_error) std::rethrow_exception(local_error);
    stats.simulation_s += local_stats.simulation_s;
    stats.simulation_cpu_s += local_stats.simulation_cpu_s;
    stats.runs_by_rank[0] = local_stats.runs_by_rank.empty() ? 0 : local_stats.runs_by_rank[0];
    for (int r = 1; r < size; ++r) stats.runs_by_rank[r] = remotes[r].runs;
    return stats;
  }

 private:
  RankLink& link_;
  int jobs_;
  std::optional<Greeting> greeting_;
};

// A worker rank's runs to do, as rank 0 hands them out; its threads block on it.
class Inbox final : public TaskSource {
 public:
  void push(RunTask t) {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      tasks_.push_back(t);
    }
    ready_.notify_one();
  }
  void close() {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      closed_ = true;
    }
    ready_.notify_all();
  }
  std::optional<RunTask> take() override {
    std::unique_lock<std::mutex> lock(mutex_);
    ready_.wait(lock, [&] { return closed_ || !tasks_.empty(); });
    if (tasks_.empty()) return std::nullopt;
    const RunTask t = tasks_.front();
    tasks_.pop_front();
    return t;
  }

 private:
  std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<RunTask> tasks_;
  bool closed_ = false;
};

}  // namespace

Greeting greet_ranks(RankLink& link, const std::string& fingerprint) {
  const int size = link.size();
  Greeting g;
  g.jobs.assign(size, 0);
  std::vector<bool> heard(size, false);
  for (int r = 1; r < size; ++r) send(link, r, RankTag::kHello, fingerprint);
  auto all_heard = [&] { return std::all_of(heard.begin() + 1, heard.end(), [](bool h) { return h; }); };
  while (!all_heard()) {
    while (std::optional<RankMessage> msg = link.receive()) {
      const int r = msg->from;
      if (r <= 0 || r >= size) continue;
      if (msg->tag == static_cast<int>(RankTag::kHello)) {
        std::istringstream in(msg->body);
        std::string theirs;
        in >> theirs >> g.jobs[r];
        if (theirs != fingerprint) throw another_experiment(link, r, theirs, fingerprint);
        heard[r] = true;
      } else if (msg->tag == static_cast<int>(RankTag::kEnd)) {
        throw JobEnded(std::atoi(msg->body.c_str()));
      } else {
        g.early.push_back(std::move(*msg));
      }
    }
    if (all_heard()) break;
    for (int r : link.wait(kWorkerWaitS))
      throw RankLost(fmt::format("{} was lost before the sweep began (its lifeline to rank 0 closed)", link.describe(r)));
  }
  return g;
}

std::unique_ptr<SweepRunner> rank_runner(RankLink& link, int jobs, std::optional<Greeting> greeting) {
  return std::make_unique<RankRunner>(link, jobs, std::move(greeting));
}

void finish_ranks(RankLink& link, bool complete) {
  for (int r = 1; r < link.size(); ++r) send(link, r, RankTag::kStop, complete ? "finished" : "stopped");
}

ServeOutcome serve_runs(RankLink& link, int jobs, const RunnerContext& ctx) {
  ServeOutcome outcome;
  auto lost_rank0 = [&] {
    return RankLost(fmt::format("{}, which hands out the runs and keeps the journal, was lost (its lifeline closed): "
                                "{} stops; its unfinished runs were never journalled",
                                link.describe(0), link.describe(link.rank())));
  };
  // Rank 0's hello: its fingerprint, answered with ours and our threads. An experiment that runs its runs in
  // rounds (calibrate) says hello for each round, and stop ("finished") instead once there are no more.
  bool hello = false, signalled = false;
  while (!hello) {
    while (std::optional<RankMessage> msg = link.receive()) {
      if (msg->from != 0) continue;
      if (msg->tag == static_cast<int>(RankTag::kHello)) hello = true;
      if (msg->tag == static_cast<int>(RankTag::kQuit)) throw JobEnded(std::atoi(msg->body.c_str()));
      if (msg->tag == static_cast<int>(RankTag::kStop) && !hello) {
        outcome.finished = true;
        outcome.complete = msg->body == "finished";
        return outcome;
      }
    }
    if (hello) break;
    if (!signalled && ctx.stop && ctx.stop->load()) {  // between rounds: rank 0 stops the next one at once
      send(link, 0, RankTag::kSignal, "a stop signal (SIGINT or SIGTERM)");
      signalled = true;
    }
    if (!link.wait(kWorkerWaitS).empty()) throw lost_rank0();
  }
  send(link, 0, RankTag::kHello, fmt::format("{} {}", ctx.fingerprint, jobs));

  Inbox inbox;
  std::atomic<bool> halt{false};
  std::mutex mutex;  // guards finished
  std::vector<std::string> finished;  // journal lines to send
  RunnerContext local = ctx;
  local.abort = &halt;
  local.tick = nullptr;
  local.on_done = [&](SweepRun&& r) {
    std::string line = journal_run_line(r);
    {
      const std::lock_guard<std::mutex> lock(mutex);
      finished.push_back(std::move(line));
    }
    link.wake();
  };
  std::exception_ptr local_error;
  std::atomic<bool> local_done{false};
  std::thread threads([&] {
    try {
      outcome.stats = run_threads(jobs, inbox, local);
    } catch (...) {
      local_error = std::current_exception();
    }
    local_done.store(true);
    link.wake();
  });

  send(link, 0, RankTag::kAsk, std::to_string(jobs));
  bool stopped = false, reported = false;
  std::exception_ptr failure;
  try {
    for (;;) {
      std::vector<std::string> lines;
      {
        const std::lock_guard<std::mutex> lock(mutex);
        lines.swap(finished);
      }
      for (const std::string& line : lines) send(link, 0, RankTag::kDone, line);
      if (local_done.load() && local_error && !reported) {
        send(link, 0, RankTag::kFailed, exception_text(local_error));
        reported = true;
      }
      if (ctx.stop && ctx.stop->load()) {
        if (!signalled) send(link, 0, RankTag::kSignal, "a stop signal (SIGINT or SIGTERM)");
        signalled = true;
        halt.store(true);
      }
      while (std::optional<RankMessage> msg = link.receive()) {
        if (msg->from != 0) continue;
        if (msg->tag == static_cast<int>(RankTag::kRun)) {
          const std::size_t newline = msg->body.find('\n');
          std::istringstream in(msg->body.substr(0, newline));
          RunTask t;
          in >> t.point >> t.replicate;
          if (newline != std::string::npos && ctx.remake) {
            const int point = t.point, replicate = t.replicate;
            t = ctx.remake(msg->body.substr(newline + 1));  // its scenario and seed
            t.point = point;
            t.replicate = replicate;
            if (in) inbox.push(t);
          } else if (in && ctx.seeds && t.point >= 0 && t.point < static_cast<int>(ctx.seeds->size()) &&
                     t.replicate >= 0 && t.replicate < static_cast<int>((*ctx.seeds)[t.point].size())) {
            inbox.push(t);
          }
        } else if (msg->tag == static_cast<int>(RankTag::kStop)) {
          stopped = true;
          outcome.complete = msg->body == "complete";
          if (!outcome.complete) halt.store(true);
          inbox.close();
        } else if (msg->tag == static_cast<int>(RankTag::kQuit)) {
          throw JobEnded(std::atoi(msg->body.c_str()));
        }
      }
      if (stopped && local_done.load()) {
        const std::lock_guard<std::mutex> lock(mutex);
        if (finished.empty()) break;  // else: send them first, rank 0 takes them until our goodbye
        continue;
      }
      if (!link.wait(kWorkerWaitS).empty()) throw lost_rank0();
    }
    send(link, 0, RankTag::kBye, "");
  } catch (...) {
    failure = std::current_exception();
  }
  halt.store(true);
  inbox.close();
  threads.join();
  if (failure) std::rethrow_exception(failure);
  return outcome;
}

}  // namespace stigmergy
