// StepThreads: the calling thread and threads - 1 workers, started once, that step() hands its per-robot
// stages to. Plain std::thread and C++20 atomic wait/notify rather than a task library: a stage is a
// contiguous range of robots cut into one chunk per thread, the same chunks every time, so there is nothing
// to schedule, and nothing here allocates once the workers run (no allocation inside step(), habit 9).
#include <atomic>
#include <cstdint>
#include <thread>
#include <vector>

#include "stigmergy/step.hpp"

namespace stigmergy {

struct StepThreads::Team {
  std::vector<std::thread> workers;
  // A new job is announced by bumping `generation`; every worker then runs its chunk (if any) and counts
  // itself out of `remaining`. The job's fields are written before the bump and read after it.
  std::atomic<std::uint64_t> generation{0};
  std::atomic<int> remaining{0};
  Job job = nullptr;
  void* context = nullptr;
  int count = 0, chunks = 0;
  bool stop = false;

  void work(int index) {
    std::uint64_t seen = 0;
    for (;;) {
      generation.wait(seen, std::memory_order_acquire);
      seen = generation.load(std::memory_order_acquire);
      if (stop) return;
      if (index < chunks) {
        const auto [begin, end] = chunk_range(count, chunks, index);
        job(context, index, begin, end);
      }
      if (remaining.fetch_sub(1, std::memory_order_acq_rel) == 1) remaining.notify_one();
    }
  }
};

std::pair<int, int> StepThreads::chunk_range(int count, int chunks, int index) {
  const auto at = [&](int k) { return static_cast<int>(static_cast<std::int64_t>(count) * k / chunks); };
  return {at(index), at(index + 1)};
}

StepThreads::StepThreads(int threads) : size_(threads < 1 ? 1 : threads > kMaxThreads ? kMaxThreads : threads) {
  if (size_ == 1) return;  // the calling thread alone: nothing to start, nothing allocated
  team_ = std::make_unique<Team>();
  team_->workers.reserve(size_ - 1);
  for (int k = 1; k < size_; ++k) team_->workers.emplace_back([team = team_.get(), k] { team->work(k); });
}

StepThreads::~StepThreads() {
  if (!team_) return;
  team_->stop = true;
  team_->generation.fetch_add(1, std::memory_order_release);
  team_->generation.notify_all();
  for (std::thread& t : team_->workers) t.join();
}

void StepThreads::run(int count, int min_per_chunk, Job job, void* context) {
  int chunks = min_per_chunk > 0 ? count / min_per_chunk : count;
  chunks = chunks < 1 ? 1 : chunks > size_ ? size_ : chunks;
  if (chunks == 1) {
    job(context, 0, 0, count);
    return;
  }
  Team& t = *team_;
  t.job = job;
  t.context = context;
  t.count = count;
  t.chunks = chunks;
  t.remaining.store(size_ - 1, std::memory_order_relaxed);
  t.generation.fetch_add(1, std::memory_order_release);
  t.generation.notify_all();
  const auto [begin, end] = chunk_range(count, chunks, 0);
  job(context, 0, begin, end);
  for (int left = t.remaining.load(std::memory_order_acquire); left != 0;
       left = t.remaining.load(std::memory_order_acquire))
    t.remaining.wait(left, std::memory_order_acquire);
}

}  // namespace stigmergy
