// The runner of a sweep: it takes the runs still to do and hands each finished one to the engine, in whatever
// order they finish. Worker threads are one runner; MPI ranks and shards sit behind the same interface. A run's
// result depends on its scenario and seed alone, never on which worker ran it or when.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <memory>
#include <optional>
#include <vector>

#include "experiment/sweep_journal.hpp"
#include "stigmergy/scenario.hpp"

namespace stigmergy {

struct RunTask {
  int point = 0;
  int replicate = 0;
  // A run made as the experiment goes (calibrate's particles): its own scenario and seed, instead of the plan's
  // scenarios[point] and seeds[point][replicate].
  std::shared_ptr<const Scenario> scenario;
  std::uint64_t seed = 0;
};

struct RunnerContext {
  const std::vector<Scenario>* scenarios = nullptr;           // by point
  const std::vector<std::vector<std::uint64_t>>* seeds = nullptr;  // [point][replicate]
  bool check_invariants = false;
  int threads = 1;  // per run
  const std::atomic<bool>* stop = nullptr;   // asked to stop: abandon the current runs, take no new one
  const std::atomic<bool>* abort = nullptr;  // the journal failed: stop likewise
  // A finished run; called from any worker thread, never twice for one task. It hands the run to the journal
  // (and may throw, which stops the sweep).
  std::function<void(SweepRun&&)> on_done;
  // Called now and then from the thread that called run(), for the progress line.
  std::function<void()> tick;
  // Rank 0 of an MPI job: what the other ranks must have computed too (the experiment's fingerprint).
  std::string fingerprint;
  // Tasks that carry their scenario (RunTask::scenario) cross MPI ranks as text: rank 0 describes each (one
  // line), and the rank that runs it remakes the task from that line (a bad line throws InputError).
  std::function<std::string(const RunTask&)> describe;
  std::function<RunTask(const std::string&)> remake;
  double tick_period_s = 0.25;
};

struct RunnerStats {
  double simulation_s = 0.0;      // wall time inside run_experiment, summed over workers
  double simulation_cpu_s = 0.0;  // the same in CPU time
  int workers = 1;
  std::vector<int> runs_by_rank;  // the runs finished by each rank (one entry without MPI)
  std::string stopped_by;         // MPI: the rank whose stop signal stopped the job, if one did
};

class SweepRunner {
 public:
  virtual ~SweepRunner() = default;
  // Runs `tasks` (until done, stopped, or a failure, which it rethrows in the calling thread).
  virtual RunnerStats run(const std::vector<RunTask>& tasks, const RunnerContext& context) = 0;
};

// Where worker threads take their next run from.
class TaskSource {
 public:
  virtual ~TaskSource() = default;
  // The next run, or nothing when there is none left for this thread (it then ends). May block.
  virtual std::optional<RunTask> take() = 0;
};

// A fixed list taken in order, thread-safe.
class TaskPool final : public TaskSource {
 public:
  explicit TaskPool(std::vector<RunTask> tasks) : tasks_(std::move(tasks)) {}
  std::optional<RunTask> take() override {
    const std::size_t k = next_.fetch_add(1);
    if (k >= tasks_.size()) return std::nullopt;
    return tasks_[k];
  }
  std::size_t size() const { return tasks_.size(); }
  std::size_t left() const { return tasks_.size() - std::min(tasks_.size(), next_.load()); }

 private:
  std::vector<RunTask> tasks_;
  std::atomic<std::size_t> next_{0};
};

// `threads` worker threads, each taking the next run from `source` as it finishes the last, until the source
// has none or a stop; ticks on the calling thread. Rethrows a worker's failure. RunnerStats::runs_by_rank
// holds one count, of the runs these threads finished.
RunnerStats run_threads(int threads, TaskSource& source, const RunnerContext& context);

// `jobs` worker threads taking the next task as they finish the last.
std::unique_ptr<SweepRunner> thread_runner(int jobs);

// One run of a sweep: exactly `stigmergy run` with this scenario and seed (run 0 of the seed's streams).
// Returns false, leaving `out` unset, when `stopping` turned true at a minute record and the run was abandoned.
bool execute_run(const Scenario& scenario, std::uint64_t seed, int point, int replicate, bool check_invariants,
                 const std::function<bool()>& stopping, SweepRun& out, int threads = 1);

}  // namespace stigmergy
