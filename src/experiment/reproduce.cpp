// stigmergy reproduce: the experiment data/experiments/paper.toml (compiled into the binary) over the scenario,
// seed, cap and runs that reproduce's options give, run by the sweep engine.
#include "stigmergy/reproduce.hpp"

#include <fmt/format.h>

#include "report/reproduce_report.hpp"
#include "stigmergy/error.hpp"
#include "stigmergy/rng.hpp"

namespace stigmergy {

namespace {

constexpr int kMaxRuns = 100000;

void check_options(const ReproduceOptions& o) {
  std::vector<Problem> problems;
  if (o.runs < 1 || o.runs > kMaxRuns)
    problems.push_back({"--runs", "", fmt::format("{}", o.runs), fmt::format("must be in [1, {}]", kMaxRuns)});
  if (o.base.measure.max_minutes < 1)
    problems.push_back({"--max-minutes", "", fmt::format("{}", o.base.measure.max_minutes),
                        "must be at least 1 for a comparison of times"});
  if (!problems.empty()) throw InputError(problems);
}

}  // namespace

std::vector<ReproduceSetting> reproduce_design() {
  std::vector<ReproduceSetting> design;
  for (std::string_view c : kReproduceControllers)
    for (int r : kReproduceRobots) design.push_back({std::string(c), r});
  return design;
}

std::uint64_t reproduce_seed(std::uint64_t base_seed, std::string_view controller, int robots, int run) {
  // By the controller's name, not its place in the list, so that a run's seed never moves.
  return mix_seed(mix_seed(base_seed, fnv1a(controller), static_cast<std::uint64_t>(robots)),
                  static_cast<std::uint64_t>(run));
}

Experiment reproduce_experiment(const ReproduceOptions& o) {
  check_options(o);
  Experiment e = paper_experiment();
  e.scenario = o.base;  // its seed is the base seed, measure.max_minutes the cap
  e.replicates = o.runs;
  return e;
}

ReproduceOutcome reproduce(const ReproduceOptions& o) {
  SweepOptions s;
  s.experiment = reproduce_experiment(o);
  s.jobs = o.jobs;
  s.threads = o.threads;
  s.out_dir = o.out_dir;
  s.resume = o.resume;
  s.check_invariants = o.check_invariants;
  s.stop = o.stop;
  s.progress_period_s = o.progress_period_s;
  s.on_progress = o.on_progress;
  s.on_note = o.on_note;
  s.on_files = o.on_files;
  return sweep(s);
}

}  // namespace stigmergy
