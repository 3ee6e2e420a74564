// Reproducing the paper's comparison (Tsankova et al. 2005, section 4; SPEC 7): every controller with one and
// two robots, many seeded runs each, spread over worker threads, journalled so that an interrupted sweep
// resumes, then summarised by survival statistics (runs at the cap are right-censored) and tested against the
// paper's four claims.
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

namespace stigmergy {

// The design, fixed by the paper: three controllers x {1, 2} robots. A controller not registered (yet) is
// skipped, and the claims that need it are reported as not run.
inline constexpr std::array<std::string_view, 3> kReproduceControllers{"random", "rules", "immune"};
inline constexpr std::array<int, 2> kReproduceRobots{1, 2};
// Runs per setting by default: `stigmergy reproduce` in about two minutes on two idle cores. Measured with
// every run at the 1,440-minute cap (the model as of this writing): one run of each of the six settings costs
// 7.3 s of CPU, so 30 runs take 30 x 7.3 / 2 = 110 s. Runs that reach one cluster early cost less.
inline constexpr int kReproduceDefaultRuns = 50;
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

struct ReproduceProgress {
  int total_runs = 0;    // in the settings that run
  int done_runs = 0;     // journalled, including those resumed
  int resumed_runs = 0;  // found in the journal at the start
  double elapsed_s = 0.0;
};

struct ReproduceOptions {
  Scenario base;  // validated; its seed is the base seed and measure.max_minutes the cap
  int runs = kReproduceDefaultRuns;
  int jobs = 1;
  std::string out_dir = "results";
  bool resume = false;
  bool check_invariants = kInvariantsByDefault;  // after every step of every run (RunOptions)
  // Set (e.g. by a signal handler) to stop: workers take no new run and abandon the current one at its next
  // minute record; journalled runs are kept.
  const std::atomic<bool>* stop = nullptr;
  double progress_period_s = 0.25;
  std::function<void(const ReproduceProgress&)> on_progress;  // called from the calling thread
  std::function<void(const std::string&)> on_note;             // skipped controllers, resumed runs
  // Called once every run is done, with the directory where the result files are staged (the journal linked
  // in): what it writes there (the figures, report.html) is moved into out_dir with them.
  std::function<void(const std::string& dir)> on_files;
};

struct ReproduceOutcome {
  bool complete = false;  // every run done and the result files written
  int total_runs = 0;
  int resumed_runs = 0;
  int computed_runs = 0;  // finished in this call
  std::vector<std::string> missing_controllers;
  double wall_s = 0.0;        // of the sweep in this call
  double simulation_s = 0.0;      // wall time inside run_experiment, summed over workers (abandoned included)
  double simulation_cpu_s = 0.0;  // the same in thread CPU time: lower when other processes share the cores
  int jobs = 1;
};

// Runs the sweep into options.out_dir: the journal while it runs, then runs.csv, curves.csv, summary.csv,
// comparisons.csv, summary.json and claims.md, each written atomically. Bad options, or a journal that does
// not match them on --resume, are InputError.
ReproduceOutcome reproduce(const ReproduceOptions& options);

}  // namespace stigmergy
