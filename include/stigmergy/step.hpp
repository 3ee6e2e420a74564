// One physics step of the world, its stages in the paper's order.
#pragma once

#include <memory>
#include <utility>

#include "stigmergy/world.hpp"

namespace stigmergy {

// The stages of step(), in order (written once, like Box2D's solver stages).
enum class Stage {
  kSense,     // at decisions: IR sectors and concentration detectors
  kDecide,    // at decisions: each controller sets its robot's command
  kTrack,     // Kanayama law: reference -> (v, omega), wheel saturation
  kMove,      // exact unicycle arcs over dt
  kContacts,  // remove robot-wall and robot-robot penetration
  kGripper,   // Rule 1 (scoop) and Rule 2 (microswitch: drop and back up)
};

// Threads that step() shares its per-robot stages with (STYLE "Parallel stepping"): the calling thread and
// size() - 1 others, started once and kept. Within a stage every robot reads the world as the stage found it
// and writes only its own slot; whatever is shared (the grids, the pucks, the counters, pushes between
// robots) is committed afterwards on the calling thread, in index order. So step() gives the same bits for
// any number of threads, and a stage with few robots runs on the calling thread alone.
class StepThreads {
 public:
  using Job = void (*)(void* context, int chunk, int begin, int end);

  explicit StepThreads(int threads = 1);  // clamped to [1, kMaxThreads]; 1 starts no thread
  ~StepThreads();
  StepThreads(const StepThreads&) = delete;
  StepThreads& operator=(const StepThreads&) = delete;

  int size() const { return size_; }
  // Calls job(context, chunk, begin, end) over [0, count) cut into contiguous chunks, at most one per thread
  // and none smaller than min_per_chunk (chunk 0 on the calling thread), and returns when all are done.
  void run(int count, int min_per_chunk, Job job, void* context);
  // The robots [begin, end) of chunk `index` of `chunks` over `count`.
  static std::pair<int, int> chunk_range(int count, int chunks, int index);

 private:
  struct Team;
  int size_ = 1;
  std::unique_ptr<Team> team_;
};

// Advances the world by one physics step dt. No allocation, no exceptions, no I/O.
void step(const Scenario& s, World& w);
// The same step with its per-robot stages spread over `threads`: the same bits for any number of threads.
void step(const Scenario& s, World& w, StepThreads& threads);

}  // namespace stigmergy
