// Calibration (issue 25): which settings of what the paper leaves open reproduce its whole pattern? A
// calibration file (data/calibrations/*.toml) names a base scenario, the unknowns as parameters with a prior
// range, and the paper's pattern as targets: statistics of the runs at a setting (a controller and a robot
// count, say) with the value the paper reports and a scale. ABC-SMC (Beaumont et al. 2009, with the adaptive
// tolerance of Del Moral et al. 2012) samples the parameters whose runs come within a tolerance of every
// target, on the sweep's engine: the same runner, journal, seeds and statistics.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "stigmergy/invariants.hpp"

#include "stigmergy/scenario.hpp"
#include "stigmergy/sweep.hpp"

namespace stigmergy {

class MpiJob;  // stigmergy/mpi_job.hpp

// What a target measures of a setting's runs (each a Kaplan-Meier median or a median across replicates, as
// reproduce's claims read them).
enum class Statistic {
  kMedianMinutes,   // the Kaplan-Meier median of the minutes to one cluster; one beyond the cap counts as the cap
  kRatio,           // of two settings' medians, each as kMedianMinutes
  kClustersAt,      // the median curve's clusters at a minute (claims.md's reading of Fig. 5)
  kLargestAt,       // the median curve's largest cluster at a minute
  kShareCompleted,  // the share of the replicates that reach one cluster by the cap
};

const char* to_string(Statistic s);

// An unknown of the model: a scenario key (any numeric key a sweep's factor may take) with its prior, uniform
// over [from, to], or log-uniform (scale = "log").
struct CalibrationParameter {
  std::string key;
  double from = 0.0, to = 0.0;
  FactorScale scale = FactorScale::kLinear;
  bool integer = false;  // the key takes whole numbers: the runs use the value rounded to the nearest
  int line = 0;          // of its [[parameter]] table, for messages
};

// The runs a target is measured on: the base scenario with these keys set (a controller, a robot count), and
// each particle's parameters on top. Two targets with the same keys and values share their runs.
struct CalibrationSetting {
  std::vector<KeyOverride> values;  // in key order, `robots` written as robots.count
  std::string label;                // "controller = immune, robots.count = 2"
  // Its runs' cap: the calibration's, or the setting's own measure.max_minutes (the immune navigator's runs need
  // not go as long as the random walk's); a median beyond it counts as it.
  int max_minutes = 0;
};

struct CalibrationTarget {
  std::string name;  // a column of particles.csv
  Statistic statistic = Statistic::kMedianMinutes;
  int setting = -1;      // into Calibration::settings; ratio: the numerator's
  int denominator = -1;  // ratio only
  int minute = 0;        // clusters_at, largest_at
  double observed = 0.0;
  double scale = 1.0;  // the distance adds ((simulated - observed) / scale)^2
  int line = 0;
};

struct Calibration {
  std::string name;
  std::string source;  // the calibration file, for messages
  Scenario scenario;   // the base: the scenario file with the calibration's seed and cap
  std::string scenario_file;       // as the file names it (empty: the built-in paper scenario)
  std::uint64_t scenario_seed = 1;  // the scenario file's own seed and cap, which calibrated.toml keeps
  int scenario_max_minutes = 1440;
  int replicates = 10;  // runs per setting for each particle
  int population = 200;
  int generations = 8;        // at most
  double quantile = 0.5;      // epsilon_t: this quantile of generation t-1's accepted distances
  double min_acceptance = 0.02;  // stop when a generation accepts fewer of its proposals than this
  std::vector<CalibrationParameter> parameters;
  // In the order the targets first name them: the order a particle's runs are simulated in, setting by
  // setting, so that early rejection stops after the first settings whose targets already miss.
  std::vector<CalibrationSetting> settings;
  std::vector<CalibrationTarget> targets;
};

// Reads a calibration file; every problem (file, line, key, value, what is allowed) is an InputError.
Calibration load_calibration(const std::string& path);
Calibration parse_calibration(const std::string& text, const std::string& path);

// The scenario of one setting at one particle's parameter values (in the order of Calibration::parameters;
// an integer key rounded): the base, the setting's keys, then the parameters, validated. InputError when the
// combination is not a valid scenario (each value alone was checked when the file was read).
Scenario calibration_scenario(const Calibration& c, int setting, const std::vector<double>& theta);

// A parameter's value as a run uses it: rounded to the nearest whole number for an integer key.
KeyValue parameter_value(const CalibrationParameter& p, double theta);

struct CalibrateProgress {
  int generation = 0;     // under way
  int generations = 0;    // at most
  double epsilon = 0.0;   // its tolerance (infinite in generation 0)
  int accepted = 0;       // of the population, so far
  int population = 0;
  std::int64_t evaluated = 0;  // proposals, so far
  std::int64_t runs = 0;       // journalled in all, resumed ones included
  std::int64_t resumed_runs = 0;
  double elapsed_s = 0.0;             // of this call
  double generation_elapsed_s = 0.0;  // since the generation began
  // This generation's runs so far (resumed ones included), those of them this call simulated, and all of them when
  // they are known in advance, else 0: generation 0's, where every proposal is accepted and runs every setting.
  std::int64_t generation_runs = 0, generation_computed_runs = 0, generation_runs_planned = 0;
};

struct CalibrateOptions {
  Calibration calibration;
  int jobs = 1;  // runs at once in this process (each rank's, under MPI)
  std::string out_dir;
  bool resume = false;
  bool check_invariants = kInvariantsByDefault;
  // Set (by a signal handler) to stop: no new run starts, the runs under way are abandoned at their next minute
  // record; the journalled runs are kept for --resume.
  const std::atomic<bool>* stop = nullptr;
  double progress_period_s = 0.25;
  std::function<void(const CalibrateProgress&)> on_progress;  // from the calling thread
  std::function<void(const std::string&)> on_note;            // resumed runs
  // Called once the result files are staged (the journal linked in): what it writes there (figures,
  // report.html) is moved into out_dir with them.
  std::function<void(const std::string& dir)> on_files;
  // One rank of an MPI job, or null. Every rank calls calibrate() with the same calibration; rank 0 proposes the
  // particles, hands their runs out as ranks ask, journals them and writes the files; the others run what they
  // are given. Call it from the thread that joined the job.
  MpiJob* mpi = nullptr;
};

struct CalibrateOutcome {
  bool complete = false;   // ran to a stopping rule and wrote the files
  int generations = 0;     // complete generations
  int posterior = -1;      // the generation the posterior is (the last complete one)
  std::string stop_reason; // "generations", "min_acceptance" or "stopped"
  std::int64_t runs = 0;          // of the calibration, the resumed ones included
  std::int64_t resumed_runs = 0;  // taken from the journal
  std::int64_t computed_runs = 0; // simulated in this call
  std::int64_t runs_saved = 0;    // that early rejection did not need to simulate
  double wall_s = 0.0;            // of this call, from the first proposal to the last result
  double simulation_s = 0.0;      // wall time inside the runs, summed over workers (every rank's)
  double simulation_cpu_s = 0.0;  // the same in thread CPU time
  int jobs = 1;                   // workers (every rank's, under MPI)
  int ranks = 1;
  int rank = 0;
  std::vector<int> runs_by_rank;  // rank 0: the runs each rank computed in this call
  std::string stopped_by;         // rank 0: the rank whose stop signal stopped the job, if one did
};

// Runs the calibration into options.out_dir: the journal while it runs, then particles.csv, generations.csv,
// posterior.csv, posterior_summary.csv and calibrated.toml (and through on_files the figures and report.html),
// staged and moved into place together. Bad options, or a journal of another calibration on --resume, are
// InputError.
CalibrateOutcome calibrate(const CalibrateOptions& options);

}  // namespace stigmergy
