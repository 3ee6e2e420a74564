// No allocation inside step() (STYLE habit 9): global operator new is replaced by a counting one, and
// 10,000 steps of a world that has been stepped once must not call it, for every registered controller.
// The replacement is for the whole test binary; it only counts while a test asks it to, and otherwise
// behaves as the default (malloc and free).
#include <atomic>
#include <cstdlib>
#include <new>

#include <gtest/gtest.h>

#include "stigmergy/controller.hpp"
#include "stigmergy/experiment.hpp"
#include "stigmergy/step.hpp"

namespace {

std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};

void* counted_alloc(std::size_t size, std::size_t align) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (size == 0) size = 1;
  void* p = align <= alignof(std::max_align_t) ? std::malloc(size)
                                               : std::aligned_alloc(align, (size + align - 1) / align * align);
  return p;
}

}  // namespace

// Every replaceable form, so that no allocation slips past the count (C++17 [new.delete]).
// GCC 12 with -fsanitize=thread inlines these into gtest's `new TestClass` and then warns that free() meets
// a pointer from operator new: a false alarm, since this operator new is counted_alloc, i.e. malloc.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t size) {
  if (void* p = counted_alloc(size, 0)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept { return counted_alloc(size, 0); }
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept { return counted_alloc(size, 0); }
void* operator new(std::size_t size, std::align_val_t align) {
  if (void* p = counted_alloc(size, static_cast<std::size_t>(align))) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size, std::align_val_t align) { return operator new(size, align); }
void* operator new(std::size_t size, std::align_val_t align, const std::nothrow_t&) noexcept {
  return counted_alloc(size, static_cast<std::size_t>(align));
}
void* operator new[](std::size_t size, std::align_val_t align, const std::nothrow_t&) noexcept {
  return counted_alloc(size, static_cast<std::size_t>(align));
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
#pragma GCC diagnostic pop

namespace stigmergy {
namespace {

// Counts allocations between construction and count().
class AllocationCounter {
 public:
  AllocationCounter() {
    g_allocations = 0;
    g_counting = true;
  }
  ~AllocationCounter() { g_counting = false; }
  long count() {
    g_counting = false;
    return g_allocations;
  }
};

TEST(NoAllocation, CounterSeesAnAllocation) {
  // The counter itself must work, or the test below could never fail.
  AllocationCounter counter;
  int* volatile p = new int(3);  // volatile: the allocation cannot be elided
  const long n = counter.count();
  delete p;
  EXPECT_EQ(n, 1);
}

TEST(NoAllocation, StepAllocatesNothing) {
  for (const std::string& controller : controller_names()) {
    for (int robots : {1, 2, 20}) {
      SCOPED_TRACE(::testing::Message() << controller << " with " << robots << " robots");
      Scenario s = paper_scenario();
      s.controller = controller;
      s.robots.count = robots;
      World w = make_world(s, 0);
      step(s, w);  // a first step may size what a run needs once
      long allocations = 0;
      {
        AllocationCounter counter;
        for (int k = 0; k < 10000; ++k) step(s, w);
        allocations = counter.count();
      }
      EXPECT_EQ(allocations, 0);
      EXPECT_EQ(w.step, 10001);
    }
  }
}

TEST(NoAllocation, StepAllocatesNothingAt2000RobotsOnTwoThreads) {
  // The scaled world of 2,000 robots and 49,000 pucks (issue 11), its stages spread over two threads (the
  // team is started before counting; its workers' allocations would count too): six decisions, contacts
  // and pick-ups (drops and the puck rows' refiling: StepAllocatesNothing's 10,000 steps).
  for (const std::string& controller : controller_names()) {
    SCOPED_TRACE(controller);
    Scenario base = paper_scenario();
    base.controller = controller;
    const Scenario s = scale_to_robots(base, 2000);
    World w = make_world(s, 0);
    StepThreads threads(2);
    step(s, w, threads);
    long allocations = 0;
    {
      AllocationCounter counter;
      for (int k = 0; k < 60; ++k) step(s, w, threads);
      allocations = counter.count();
    }
    EXPECT_EQ(allocations, 0);
    EXPECT_EQ(w.step, 61);
    EXPECT_GT(w.counters.pickups, 0);
  }
}

}  // namespace
}  // namespace stigmergy
