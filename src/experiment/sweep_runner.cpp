// The thread runner: `jobs` workers, each taking the next run as it finishes the last, so that fast and slow
// runs balance; finished runs go to the engine (which journals them) from the worker that ran them.
#include "experiment/sweep_runner.hpp"

#include <chrono>
#include <condition_variable>
#include <ctime>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "stigmergy/experiment.hpp"

namespace stigmergy {

namespace {

// Thrown from the per-minute callback to abandon a run when asked to stop; never leaves this file.
struct Abandoned {};

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// CPU time of the calling thread: the cost of a run even when other processes share the cores.
double thread_cpu_s() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

class ThreadRunner final : public SweepRunner {
 public:
  explicit ThreadRunner(int jobs) : jobs_(jobs) {}

  RunnerStats run(const std::vector<RunTask>& tasks, const RunnerContext& ctx) override {
    TaskPool pool(tasks);
    const int threads = static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(jobs_), tasks.size()));
    RunnerStats stats = run_threads(threads, pool, ctx);
    stats.workers = jobs_;
    return stats;
  }

 private:
  int jobs_;
};

}  // namespace

RunnerStats run_threads(int threads, TaskSource& source, const RunnerContext& ctx) {
  std::atomic<bool> failed{false};
  std::mutex mutex;  // guards error, stats, active and the condition variable
  std::condition_variable changed;
  std::exception_ptr error;
  RunnerStats stats;
  stats.workers = threads;
  stats.runs_by_rank = {0};
  int active = 0;
  auto stopping = [&] { return failed.load() || (ctx.stop && ctx.stop->load()) || (ctx.abort && ctx.abort->load()); };

  auto worker = [&] {
    double simulation_s = 0.0, simulation_cpu_s = 0.0;
    int finished = 0;
    try {
      for (;;) {
        if (stopping()) break;
        const std::optional<RunTask> t = source.take();
        if (!t) break;
        const Clock::time_point start = Clock::now();
        const double cpu_start = thread_cpu_s();
        SweepRun r;
        const Scenario& scenario = t->scenario ? *t->scenario : (*ctx.scenarios)[t->point];
        const std::uint64_t seed = t->scenario ? t->seed : (*ctx.seeds)[t->point][t->replicate];
        const bool done =
            execute_run(scenario, seed, t->point, t->replicate, ctx.check_invariants, stopping, r, ctx.threads);
        simulation_s += seconds_since(start);
        simulation_cpu_s += thread_cpu_s() - cpu_start;
        if (!done) break;
        ctx.on_done(std::move(r));
        ++finished;
        changed.notify_all();
      }
    } catch (...) {
      const std::lock_guard<std::mutex> lock(mutex);
      if (!error) error = std::current_exception();
      failed.store(true);
    }
    const std::lock_guard<std::mutex> lock(mutex);
    stats.simulation_s += simulation_s;
    stats.simulation_cpu_s += simulation_cpu_s;
    stats.runs_by_rank[0] += finished;
    --active;
    changed.notify_all();
  };

  std::vector<std::thread> pool;
  {
    const std::lock_guard<std::mutex> lock(mutex);
    active = threads;
  }
  for (int j = 0; j < threads; ++j) pool.emplace_back(worker);
  if (ctx.tick) ctx.tick();
  {
    std::unique_lock<std::mutex> lock(mutex);
    const auto period = std::chrono::duration<double>(ctx.tick_period_s);
    while (active > 0) {
      changed.wait_for(lock, period);
      lock.unlock();
      if (ctx.tick) ctx.tick();
      lock.lock();
    }
  }
  for (std::thread& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  return stats;
}

std::unique_ptr<SweepRunner> thread_runner(int jobs) { return std::make_unique<ThreadRunner>(jobs); }

bool execute_run(const Scenario& scenario, std::uint64_t seed, int point, int replicate, bool check_invariants,
                 const std::function<bool()>& stopping, SweepRun& out, int threads) {
  Scenario s = scenario;
  s.seed = seed;
  RunOptions ro;
  ro.run = 0;  // the whole stream is in the seed: `stigmergy run --seed` repeats it
  ro.check_invariants = check_invariants;
  ro.threads = threads;
  ro.on_record = [&](const World&, const MinuteRecord&) {
    if (stopping && stopping()) throw Abandoned{};
  };
  const Clock::time_point start = Clock::now();
  const double cpu_start = thread_cpu_s();
  RunResult result;
  try {
    result = run_experiment(s, ro);
  } catch (const Abandoned&) {
    return false;
  }
  out = SweepRun{};
  out.point = point;
  out.replicate = replicate;
  out.seed = seed;
  out.minutes_to_single_cluster = result.minutes_to_single_cluster;
  for (std::size_t k = 0; k < result.minutes.size(); ++k) {
    // The journal stores the records by position: minute k at index k (SPEC 6, one record a minute).
    if (result.minutes[k].minute != static_cast<int>(k)) throw std::logic_error("per-minute records are not consecutive");
    out.clusters.push_back(result.minutes[k].clusters);
    out.largest.push_back(result.minutes[k].largest_cluster);
  }
  out.counters = result.counters;
  out.steps = result.steps;
  out.wall_s = seconds_since(start);
  out.cpu_s = thread_cpu_s() - cpu_start;
  return true;
}

}  // namespace stigmergy
