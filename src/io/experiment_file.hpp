// An experiment from a TOML table already in memory: what an experiment file holds, built by another front
// end (the Python module's stigmergy.sweep({...}) builds the table from a dict). The same checks and messages
// as a file's; a table built in memory has no lines, so the messages name none.
#pragma once

#include <string>

#include <toml++/toml.h>

#include "stigmergy/sweep.hpp"

namespace stigmergy {

// The largest experiment a file may ask for, far beyond any study: a slip (a million replicates, a factor
// of 10^6 levels) is refused before anything runs.
inline constexpr int kMaxReplicates = 100000;
inline constexpr int kMaxFactors = 64;
inline constexpr int kMaxLevels = 10000;
inline constexpr int kMaxTrajectories = 10000;
inline constexpr long long kMaxRuns = 10000000;  // ten million runs: days of a cluster, far beyond one machine

// `source` names the experiment in messages (a file's path, or "sweep"), and its stem is the default name;
// a relative `scenario` or `network` path is taken from `base_dir` (a file's directory; empty: the working
// directory).
Experiment parse_experiment_table(const toml::table& root, const std::string& source, const std::string& base_dir);

}  // namespace stigmergy
