// Google Benchmark suite: the cost of one step() and of its sensing and measuring parts, and how the cost
// per robot grows with the swarm (it should not: every neighbour query goes through a cell grid).
// Run: build/stigmergy_bench --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
#include <cstdint>
#include <string>

#include <benchmark/benchmark.h>

#include "sense/concentration_detectors.hpp"
#include "stigmergy/clusters.hpp"
#include "stigmergy/controller.hpp"
#include "stigmergy/experiment.hpp"
#include "stigmergy/sensors.hpp"
#include "stigmergy/step.hpp"

namespace stigmergy {
namespace {

// Ten simulated seconds first, so that robots are spread out, some hold pucks and some pucks are piled.
constexpr int kWarmUpSteps = 1000;

World warm_world(const Scenario& s) {
  World w = make_world(s, 0);
  for (int k = 0; k < kWarmUpSteps; ++k) step(s, w);
  return w;
}

Scenario paper_with(const std::string& controller) {
  Scenario s = paper_scenario();
  s.controller = controller;
  return s;
}

// Time per robot-step and simulated robot-seconds per wall-clock second (SPEC 8), from the iterations.
void report_per_robot(benchmark::State& state, const Scenario& s) {
  const double robot_steps = static_cast<double>(state.iterations()) * s.robots.count;
  state.counters["robot_step"] = benchmark::Counter(robot_steps, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["robot_s_per_s"] = benchmark::Counter(robot_steps * s.motion.dt_s, benchmark::Counter::kIsRate);
}

// One step() of the paper's scenario (2 robots, 49 pucks).
void step_paper(benchmark::State& state, const std::string& controller) {
  const Scenario s = paper_with(controller);
  World w = warm_world(s);
  for (auto _ : state) step(s, w);
  benchmark::DoNotOptimize(w.robots[0].x_m);
  report_per_robot(state, s);
}

// One step() with the paper's densities at `state.range(0)` robots (scale_to_robots: arena area and pucks
// grow with the robots): the robot_step counter should stay flat from 2 to 200.
void step_scaled(benchmark::State& state, const std::string& controller) {
  const Scenario s = scale_to_robots(paper_with(controller), static_cast<int>(state.range(0)));
  World w = warm_world(s);
  for (auto _ : state) step(s, w);
  benchmark::DoNotOptimize(w.robots[0].x_m);
  report_per_robot(state, s);
}

void BM_ObstacleDetectors(benchmark::State& state) {
  const Scenario s = paper_with("random");
  const World w = warm_world(s);
  int i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(obstacle_detectors(s, w, i));
    i ^= 1;
  }
}
BENCHMARK(BM_ObstacleDetectors);

void BM_ConcentrationDetectors(benchmark::State& state) {
  const Scenario s = paper_with("random");
  const World w = warm_world(s);
  int i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(concentration_detectors(s, w, i));
    i ^= 1;
  }
}
BENCHMARK(BM_ConcentrationDetectors);

// Eq. 1 for every robot of a scaled world (the paper's densities at state.range(0) robots), through the puck
// rows and by the reference loop over every puck: per decision, the first grows with the square root of the
// pucks, the second with the pucks (issue 11).
void concentration_scaled(benchmark::State& state, bool indexed, Vectors v = Vectors::kBest) {
  // Warmed up by the random walk, which senses no concentration: only the loop below counts.
  const Scenario s = scale_to_robots(paper_with("random"), static_cast<int>(state.range(0)));
  const World w = warm_world(s);
  const int m = s.robots.count;
  int i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(indexed ? concentration_counts_indexed(w, i, v)
                                     : concentration_counts_brute_force(w, i, v));
    i = i + 1 == m ? 0 : i + 1;
  }
  state.counters["pucks"] = s.pucks.count;
}
void BM_ConcentrationIndexed(benchmark::State& state) { concentration_scaled(state, true); }
void BM_ConcentrationBruteForce(benchmark::State& state) { concentration_scaled(state, false); }
BENCHMARK(BM_ConcentrationIndexed)->Arg(2)->Arg(20)->Arg(200)->Arg(2000)->Arg(4082);
BENCHMARK(BM_ConcentrationBruteForce)->Arg(2)->Arg(20)->Arg(200)->Arg(2000);
// The same on the build's default instructions, without AVX2 (the same counts).
void BM_ConcentrationIndexedGeneric(benchmark::State& state) { concentration_scaled(state, true, Vectors::kGeneric); }
void BM_ConcentrationBruteForceGeneric(benchmark::State& state) {
  concentration_scaled(state, false, Vectors::kGeneric);
}
BENCHMARK(BM_ConcentrationIndexedGeneric)->Arg(200)->Arg(4082);
BENCHMARK(BM_ConcentrationBruteForceGeneric)->Arg(2);

// What the gripper stage asks every physics step of each robot: the scoop, and the microswitch.
void BM_ScoopAndMicroswitch(benchmark::State& state) {
  const Scenario s = paper_with("random");
  const World w = warm_world(s);
  int i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(puck_in_scoop(s, w, i));
    benchmark::DoNotOptimize(microswitch(s, w, i));
    i ^= 1;
  }
}
BENCHMARK(BM_ScoopAndMicroswitch);

void BM_CountClusters(benchmark::State& state) {
  const Scenario s = paper_with("random");
  const World w = warm_world(s);
  for (auto _ : state) benchmark::DoNotOptimize(count_clusters(s, w));
}
BENCHMARK(BM_CountClusters);

// Registered per controller, so that a new controller is measured as soon as it is registered.
const bool kRegistered = [] {
  for (const std::string& name : controller_names()) {
    benchmark::RegisterBenchmark(("BM_StepPaper/" + name).c_str(), step_paper, name);
    benchmark::RegisterBenchmark(("BM_StepScaled/" + name).c_str(), step_scaled, name)->Arg(2)->Arg(20)->Arg(200);
  }
  return true;
}();

}  // namespace
}  // namespace stigmergy

BENCHMARK_MAIN();
