// run_many: independent runs shared out to worker threads by an atomic counter. Each run owns its world and
// its generators, so the results do not depend on which thread ran what (determinism, habit 10).
#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>

#include "stigmergy/experiment.hpp"

namespace stigmergy {

namespace {
struct Stopped {};  // thrown from a run's record hook to abandon it
}  // namespace

ManyResult run_many(const std::vector<Scenario>& scenarios, const ManyOptions& options) {
  const int total = static_cast<int>(scenarios.size());
  std::vector<RunResult> runs(scenarios.size());
  std::atomic<int> next{0};
  std::atomic<bool> stop{false};
  std::mutex mutex;
  std::condition_variable finished;
  int workers_left = 0;
  std::exception_ptr failure;

  auto work = [&] {
    for (;;) {
      const int k = next.fetch_add(1);
      if (k >= total || stop.load()) break;
      RunOptions ro;
      ro.check_invariants = options.check_invariants;
      ro.on_record = [&](const World&, const MinuteRecord&) {
        if (stop.load()) throw Stopped{};
      };
      try {
        runs[k] = run_experiment(scenarios[k], ro);
      } catch (const Stopped&) {
        break;
      } catch (...) {
        const std::lock_guard lock(mutex);
        if (!failure) failure = std::current_exception();
        stop = true;
        break;
      }
    }
    const std::lock_guard lock(mutex);
    --workers_left;
    finished.notify_all();
  };

  const int threads = std::clamp(options.threads, 1, std::max(1, total));
  std::vector<std::jthread> pool;
  workers_left = threads;
  for (int t = 0; t < threads; ++t) pool.emplace_back(work);
  {
    std::unique_lock lock(mutex);
    const auto period = std::chrono::duration<double>(std::max(0.001, options.poll_period_s));
    while (workers_left > 0) {
      finished.wait_for(lock, period, [&] { return workers_left == 0; });
      if (workers_left > 0 && options.poll && !stop.load()) {  // once told to stop, no more asking
        lock.unlock();
        if (!options.poll()) stop = true;
        lock.lock();
      }
    }
  }
  pool.clear();  // joins
  if (failure) std::rethrow_exception(failure);
  ManyResult result;
  result.stopped = stop.load();
  if (!result.stopped) result.runs = std::move(runs);
  return result;
}

}  // namespace stigmergy
