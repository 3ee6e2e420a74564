// Experiments of one's own (after NetLogo's BehaviorSpace, OpenMOLE and SALib): an experiment file names a
// base scenario, factors (any scenario key, the controller, the network or its constants) with their values
// or ranges, a design (full factorial, one factor at a time, or Morris's elementary-effects screening), and
// seeded replicates. One engine runs it, in the order the data flows: design (the points and seeds) ->
// runner (worker threads; MPI ranks and shards behind the same interface) -> journal -> statistics ->
// report. `stigmergy reproduce` is one such file (data/experiments/paper.toml) with the paper's claims on top.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "stigmergy/invariants.hpp"
#include "stigmergy/scenario.hpp"

namespace stigmergy {

enum class DesignKind { kGrid, kOneAtATime, kMorris };
enum class FactorScale { kLinear, kLog };
// How a run's seed is derived (every rule depends on the run alone, never on a worker, rank or order):
// kCommon: common random numbers, replicate i has the same seed at every design point, so that a factor the
//   model never reads changes no bit of any run;
// kReproduce: from (seed, controller, robots, replicate), as `stigmergy reproduce` has always done.
enum class SeedRule { kCommon, kReproduce };
// Which files the sweep writes: the sweep's tables (design, runs, points, effects) or reproduce's
// (runs, curves, summary, comparisons, claims).
enum class ReportKind { kSweep, kReproduce };

struct Factor {
  std::string key;  // a scenario key in its dotted file form, `controller`, `network` or `network.<constant>`
  // The values, in order: those listed, or a range's levels (rounded for an integer key).
  std::vector<KeyValue> values;
  bool is_range = false;
  double from = 0.0, to = 0.0;  // a range's ends
  int levels = 0;               // a range's levels; 0 when the range gives none (a Morris design sets them)
  FactorScale scale = FactorScale::kLinear;
  bool integer = false;  // the key takes whole numbers
  bool cross = false;    // Morris: repeat the screening at each value instead of screening this factor
  int line = 0;          // of its [[factor]] table, for messages
  std::vector<int> value_lines;  // of each listed value
};

struct Experiment {
  std::string name;
  std::string source;  // the experiment file, for messages
  Scenario scenario;   // the base: the scenario file, the experiment's seed and cap
  DesignKind design = DesignKind::kGrid;
  int replicates = 10;
  SeedRule seed_rule = SeedRule::kCommon;
  ReportKind report = ReportKind::kSweep;
  // Write claims.csv: every combination of the other factors judged against the paper's claims, exactly as
  // reproduce judges them (needs the factors controller {random, rules, immune} and robots.count {1, 2}).
  bool claims = false;
  std::vector<Factor> factors;
  int morris_trajectories = 0;
  int morris_levels = 0;
};

// Reads an experiment file; every problem (file, line, key, value, what is allowed) is an InputError.
Experiment load_experiment(const std::string& path);
Experiment parse_experiment(const std::string& text, const std::string& path);

// The design that `stigmergy reproduce` runs: data/experiments/paper.toml, compiled into the binary.
Experiment paper_experiment();
const std::string& paper_experiment_text();

struct DesignPoint {
  int index = 0;
  std::vector<KeyValue> values;  // one per factor, in the file's order
  // one-at-a-time: the factor varied at this point, -1 for the base point (every factor at the scenario's
  // value). Morris: the factor changed from the previous point of its trajectory, -1 at a trajectory's start.
  int varied = -1;
  int trajectory = -1;  // Morris: trajectory 0.. (within its stratum); -1 otherwise
  int stratum = 0;      // Morris: the combination of the crossed factors; 0 otherwise
  // Morris: each screened factor's position on the unit grid [0, 1] (the other factors' entries are 0).
  std::vector<double> unit;
};

struct Design {
  std::vector<DesignPoint> points;
  double morris_delta = 0.0;  // Morris's step on the unit grid, p / (2 (p - 1))
};

// The points in a fixed order: grid, the last factor fastest; one-at-a-time, the base point and then each
// factor's values in turn; Morris, stratum by stratum, trajectory by trajectory, from a generator seeded by
// the experiment's seed (the same seed, the same design).
Design make_design(const Experiment& e);

// The scenario a point runs: the base with every factor's value set (override_scenario), validated.
Scenario point_scenario(const Experiment& e, const DesignPoint& point);

// The seed of replicate `replicate` of a point whose effective scenario is `s`.
std::uint64_t run_seed(const Experiment& e, const Scenario& s, int replicate);

// Common random numbers (seed_rule = "common", and calibrate's runs): replicate i's seed from the base seed
// alone, the same at every design point, setting and particle.
std::uint64_t common_seed(std::uint64_t seed, int replicate);

// The scenario's own value of a factor's key, as the file would write it (one-at-a-time's base point).
KeyValue scenario_value(const Scenario& s, const std::string& key);

// A share of a sweep's runs, for a job array without MPI (sweep --shard K/N): the run k of the sweep's order
// (replicate-major, k = replicate x points + point) belongs to shard (k mod N) + 1, so that every shard has
// some runs of every point. {0, 0}: the whole sweep.
struct Shard {
  int index = 0;  // K, 1..N
  int count = 0;  // N
  bool operator==(const Shard&) const = default;
};

// "K/N" as --shard gives it, 1 <= K <= N <= 100000; InputError naming --shard otherwise.
Shard parse_shard(const std::string& text);

class MpiJob;  // stigmergy/mpi_job.hpp: this process as one rank of an MPI job

struct SweepProgress {
  int total_runs = 0;
  int done_runs = 0;     // journalled, including those resumed
  int resumed_runs = 0;  // found in the journal at the start
  double elapsed_s = 0.0;
};

struct SweepOptions {
  Experiment experiment;
  int jobs = 1;
  // Threads each run's steps are spread over (RunOptions::threads): jobs x threads threads in all. The results
  // are the same bits for any split; many small runs go fastest as jobs, a few large ones as threads.
  int threads = 1;
  std::string out_dir;
  bool resume = false;
  // One experiment per directory: out_dir holding another experiment's results (another journal, or result
  // files without a journal of this one) is refused, unless `force` removes them first (every file a sweep,
  // reproduce or run writes; other files are left).
  bool force = false;
  bool check_invariants = kInvariantsByDefault;
  // Set (by a signal handler) to stop: workers take no new run and abandon the current one at its next
  // minute record; journalled runs are kept.
  const std::atomic<bool>* stop = nullptr;
  double progress_period_s = 0.25;
  std::function<void(const SweepProgress&)> on_progress;  // called from the calling thread
  std::function<void(const std::string&)> on_note;        // resumed runs
  // Called once every run is done, with the directory where the result files are staged (the journal
  // linked in): what it writes there (figures, report.html) is moved into out_dir with them.
  std::function<void(const std::string& dir)> on_files;
  // Run only this shard's runs, into a journal of its own (its header says K/N): a shard always resumes its
  // journal (a job array's task that is rerun continues and never repeats a run) and writes no result files;
  // `stigmergy merge` (merge_shards) does, once every shard is done.
  Shard shard;
  // A shard's: how to rebuild the experiment (JSON text of the command line's making), kept in the journal
  // so that merge needs only the shards' directories.
  std::string recipe;
  // One rank of an MPI job, or null for this process alone. Every rank calls sweep() with the same
  // experiment; rank 0 hands the runs out one at a time as ranks ask, journals them and writes the files,
  // the others run what they are given and write nothing. Call it from the thread that joined the job.
  MpiJob* mpi = nullptr;
};

struct SweepOutcome {
  bool complete = false;  // every run done and the result files written
  int points = 0;
  int total_runs = 0;
  int resumed_runs = 0;
  int computed_runs = 0;          // finished in this call
  double wall_s = 0.0;            // of the runs in this call
  double simulation_s = 0.0;      // wall time inside run_experiment, summed over workers
  double simulation_cpu_s = 0.0;  // the same in thread CPU time
  int jobs = 1;
  Shard shard;           // the shard that ran ({0, 0}: the whole sweep); total_runs counts its runs alone
  int ranks = 1;         // the MPI job's processes (1 without MPI)
  int rank = 0;          // this process's; a rank other than 0 ran runs for rank 0 and wrote nothing
  // Rank 0: the runs each rank computed in this call (its threads' and, for rank 0, its own), the balance.
  std::vector<int> runs_by_rank;
  std::string stopped_by;  // rank 0: "rank 2 (pid ... on ...) was sent a stop signal", when that stopped the job
};

inline constexpr const char* kSweepJournal = ".journal.jsonl";

// 16 hex digits that tie a journal to its experiment: every point's values and scenario (without file names),
// the seed rule and seed, the replicates and the cap.
std::string experiment_fingerprint(const Experiment& e);

// Runs the experiment into options.out_dir: the journal while it runs, then the result files, staged and
// moved into place together. Bad options, or a journal of another experiment on --resume, are InputError.
SweepOutcome sweep(const SweepOptions& options);

struct MergeOptions {
  Experiment experiment;  // the shards' (the command line rebuilds it from shard_recipe)
  std::vector<std::string> shard_dirs;
  std::string out_dir;
  std::function<void(const std::string& dir)> on_files;  // as SweepOptions::on_files
  std::string made_from;  // what the experiment was made again from, for messages ("the experiment file g.toml")
};

// The recipe kept in the journal of the shard in `dir`; InputError when `dir` holds no shard's journal.
std::string shard_recipe(const std::string& dir);

// Checks that the shards in shard_dirs are of this experiment, share their N and together cover every run
// once (each shard given once, none missing, each complete), then writes into out_dir the result files of the
// whole sweep, byte-identical to the same sweep on one machine, and a journal of every run (so that plot and
// --resume treat out_dir as any sweep's). Every problem found is named in one InputError; nothing is written.
SweepOutcome merge_shards(const MergeOptions& options);

}  // namespace stigmergy
