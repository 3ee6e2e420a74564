// Reproducing the paper's comparison (Tsankova et al. 2005, section 4; SPEC 7): every controller with one and
// two robots, many seeded runs each, then summarised by survival statistics (runs at the cap are
// right-censored) and tested against the paper's four claims. It is the experiment file
// data/experiments/paper.toml run by the sweep engine (stigmergy/sweep.hpp), with reproduce's options.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "stigmergy/invariants.hpp"
#include "stigmergy/scenario.hpp"
#include "stigmergy/sweep.hpp"

namespace stigmergy {

// The design, fixed by the paper: three controllers x {1, 2} robots (data/experiments/paper.toml).
inline constexpr std::array<std::string_view, 3> kReproduceControllers{"random", "rules", "immune"};
inline constexpr std::array<int, 2> kReproduceRobots{1, 2};
// Runs per setting by default, the replicates of data/experiments/paper.toml: `make run` in about a minute of
// simulation on two idle cores (README).
inline constexpr int kReproduceDefaultRuns = 100;
inline constexpr const char* kReproduceJournal = ".journal.jsonl";

struct ReproduceSetting {
  std::string controller;
  int robots = 0;
};

// Every setting of the design in its fixed order (controllers as listed, then robots).
std::vector<ReproduceSetting> reproduce_design();

// The scenario seed of one run, from (base seed, controller, robots, run) by splitmix64 (mix_seed): a run's
// stream never depends on which other settings or runs exist. `stigmergy run --controller C --robots R
// --seed <this>` repeats the run.
std::uint64_t reproduce_seed(std::uint64_t base_seed, std::string_view controller, int robots, int run);

using ReproduceProgress = SweepProgress;

struct ReproduceOptions {
  Scenario base;  // validated; its seed is the base seed and measure.max_minutes the cap
  int runs = kReproduceDefaultRuns;
  int jobs = 1;
  int threads = 1;  // per run (SweepOptions::threads)
  std::string out_dir = "results";
  bool resume = false;
  bool check_invariants = kInvariantsByDefault;  // after every step of every run (RunOptions)
  // Set (e.g. by a signal handler) to stop: workers take no new run and abandon the current one at its next
  // minute record; journalled runs are kept.
  const std::atomic<bool>* stop = nullptr;
  double progress_period_s = 0.25;
  std::function<void(const ReproduceProgress&)> on_progress;  // called from the calling thread
  std::function<void(const std::string&)> on_note;             // resumed runs
  // Called once every run is done, with the directory where the result files are staged (the journal linked
  // in): what it writes there (the figures, report.html) is moved into out_dir with them.
  std::function<void(const std::string& dir)> on_files;
};

using ReproduceOutcome = SweepOutcome;

// The experiment reproduce runs: data/experiments/paper.toml over options.base, with options.runs replicates.
Experiment reproduce_experiment(const ReproduceOptions& options);

// Runs the sweep into options.out_dir: the journal while it runs, then runs.csv, curves.csv, summary.csv,
// comparisons.csv, summary.json and claims.md, each written atomically. Bad options, or a journal that does
// not match them on --resume, are InputError.
ReproduceOutcome reproduce(const ReproduceOptions& options);

}  // namespace stigmergy
