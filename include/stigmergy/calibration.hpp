// Calibration (issue 25): which settings of what the paper leaves open reproduce its whole pattern? A
// calibration file (data/calibrations/*.toml) names a base scenario, the unknowns as parameters with a prior
// range, and the paper's pattern as targets: statistics of the runs at a setting (a controller and a robot
// count, say) with the value the paper reports and a scale. ABC-SMC (Beaumont et al. 2009, with the adaptive
// tolerance of Del Moral et al. 2012) samples the parameters whose runs come within a tolerance of every
// target, on the sweep's engine: the same runner, journal, seeds and statistics.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "stigmergy/scenario.hpp"
#include "stigmergy/sweep.hpp"

namespace stigmergy {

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

}  // namespace stigmergy
