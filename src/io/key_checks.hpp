// What the files that set scenario keys share (experiment files' factors, calibration files' parameters and
// settings): a value read as a key's value, checked by the very code a scenario file's key goes through, and the
// base scenario they name, so that their problems read exactly like a scenario file's, with their own line.
#pragma once

#include <optional>
#include <string>

#include <toml++/toml.h>

#include "stigmergy/error.hpp"
#include "stigmergy/scenario.hpp"

namespace stigmergy {

// " (line N)" for a node of a parsed file; "" for one made in memory (a Python dict's).
std::string line_of(const toml::node& n);

// A TOML value as a scenario key's value; nothing for a table, an array or a date.
std::optional<KeyValue> to_key_value(const toml::node& n);

// Checks `key = value` by setting it over `base` (override_scenario): each problem is added to `problems` with
// its line (`line`, of `source`), a problem with another key (pucks that no longer fit a narrower arena) saying
// which value caused it. False when there was a problem.
bool check_key_value(const Scenario& base, const std::string& source, const std::string& key, const KeyValue& value,
                     int line, ProblemList& problems);

// The scenario a file's `scenario = "..."` names, relative to `base_dir`; a missing or unreadable one is an
// InputError naming `source`'s key and its line note (`where`), a bad one the scenario file's own problems.
Scenario load_named_scenario(const std::string& scenario_file, const std::string& base_dir, const std::string& source,
                             const std::string& where);

}  // namespace stigmergy
