// The journal of a calibration: after a header that ties it to the calibration (its fingerprint), one JSON line
// per finished run, written and fsync'd (through the sweep's JournalWriter and group commit) before the run
// counts as done. ABC-SMC is deterministic given its runs, so `--resume` replays the calibration from the start,
// taking every run the journal holds instead of simulating it again: the same proposals, the same results.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "experiment/calibration_runs.hpp"
#include "stigmergy/calibration.hpp"

namespace stigmergy {

// A run's place: generation, proposal (within its generation), setting, replicate.
using CalibrationRunKey = std::tuple<int, std::int64_t, int, int>;

struct JournalledRun {
  std::vector<double> theta;  // the proposal's parameters: checked against the replayed proposal's
  CalibrationRun run;
  int line = 0;
};

// 16 hex digits of everything that decides a calibration's runs: the base scenario (without file names), the
// seed, replicates and cap, the parameters and their priors, the settings, the targets, the population, the
// quantile and min_acceptance. Not the number of generations: a finished calibration resumed with more goes on.
std::string calibration_fingerprint(const Calibration& c);

std::string calibration_journal_header(const Calibration& c);
std::string calibration_journal_line(const CalibrationRunKey& key, std::uint64_t seed, const std::vector<double>& theta,
                                     const CalibrationRun& run);

struct CalibrationJournal {
  bool has_header = false;
  std::map<CalibrationRunKey, JournalledRun> runs;
  std::uint64_t valid_bytes = 0;
  bool torn_tail = false;
  int ignored = 0;  // duplicates
};

// Reads the journal at `path` of calibration `c`: InputError (naming `option`, the file and what differs) when it
// is another calibration's, or a line is damaged or implausible (a setting, replicate, seed, count of values or
// minute that this calibration cannot have made).
CalibrationJournal read_calibration_journal(const std::string& path, const Calibration& c, const std::string& option);

}  // namespace stigmergy
