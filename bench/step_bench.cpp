// Google Benchmark suite: the cost of one step() and of its sensing and measuring parts, and how the cost
// per robot grows with the swarm (it should not: every neighbour query goes through a cell grid).
// Run: build/stigmergy_bench --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <benchmark/benchmark.h>

#include "control/goal_sector.hpp"
#include "control/immune_network.hpp"
#include "control/portable_exp.hpp"
#include "cpu_features.hpp"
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

// One robot's detectors (`detect`: obstacle_detectors or concentration_detectors), the two robots in turn.
template <class Detect>
void detectors(benchmark::State& state, Detect detect) {
  const Scenario s = paper_with("random");
  const World w = warm_world(s);
  int i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(detect(s, w, i));
    i ^= 1;
  }
}
BENCHMARK_CAPTURE(detectors, Obstacle, obstacle_detectors)->Name("BM_ObstacleDetectors");
BENCHMARK_CAPTURE(detectors, Concentration, concentration_detectors)->Name("BM_ConcentrationDetectors");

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

// One decision of the immune network (eq. 2, 20 sub-iterations with the antigen held) of the paper's table,
// over a fixed sequence of antigens like a run's: free space four times in five, the goal sector or none
// held for a few decisions.
void BM_ImmuneNetworkUpdate(benchmark::State& state) {
  const ImmuneNetwork net(paper_scenario().network);
  std::mt19937_64 gen(5);
  std::vector<std::pair<unsigned, unsigned>> antigens;
  while (antigens.size() < 4096) {
    const unsigned obstacle = gen() % 5 == 0 ? static_cast<unsigned>(gen() % 32) : 0u;
    const int goal = static_cast<int>(gen() % (kSectors + 1)) - 1;
    for (int k = 1 + static_cast<int>(gen() % 8); k > 0 && antigens.size() < 4096; --k)
      antigens.emplace_back(obstacle, goal_epitope(goal < 0 ? kNoGoal : goal));
  }
  ImmuneState s = net.rest();
  std::size_t i = 0;
  for (auto _ : state) {
    net.update(antigens[i].first, antigens[i].second, s);
    benchmark::DoNotOptimize(s.concentration[0]);
    i = (i + 1) % antigens.size();
  }
}
BENCHMARK(BM_ImmuneNetworkUpdate);

// exp over the squashing's arguments (offset - A for A in [-1, 1.5]): ours as the FMA build of the immune
// network compiles it (fused multiply-adds as instructions), ours on the default instructions (std::fma the C
// library's), and the C library's exp.
double sum_exp_libm(const std::vector<double>& x) {
  double sum = 0.0;
  for (double v : x) sum += std::exp(v);
  return sum;
}
double sum_exp_portable(const std::vector<double>& x) {
  double sum = 0.0;
  for (double v : x) sum += portable_exp(v);
  return sum;
}
STIGMERGY_TARGET("fma") double sum_exp_portable_fma(const std::vector<double>& x) {
  double sum = 0.0;
  for (double v : x) sum += portable_exp(v);
  return sum;
}
void exp_throughput(benchmark::State& state, double (*sum_exp)(const std::vector<double>&)) {
  std::vector<double> x(1024);
  for (std::size_t k = 0; k < x.size(); ++k) x[k] = -1.0 + 2.5 * static_cast<double>(k) / static_cast<double>(x.size());
  for (auto _ : state) benchmark::DoNotOptimize(sum_exp(x));
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(x.size()));
}
BENCHMARK_CAPTURE(exp_throughput, Portable, sum_exp_portable_fma)->Name("BM_ExpPortable");
BENCHMARK_CAPTURE(exp_throughput, PortableGeneric, sum_exp_portable)->Name("BM_ExpPortableGeneric");
BENCHMARK_CAPTURE(exp_throughput, Libm, sum_exp_libm)->Name("BM_ExpLibm");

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
