// The readers behind scenario and network files, shared with the overrides of sweeps and bindings
// (scenario_override.cpp): a key set by an override is read by the same code, with the same messages, as
// the same key in a file.
#pragma once

#include <string>

#include <toml++/toml.h>

#include "io/toml_reader.hpp"
#include "stigmergy/scenario.hpp"

namespace stigmergy {

// Reads every scenario key present in `root` over `s` (keys absent keep their value), reporting type
// errors and unknown keys into `problems`; a top-level `network` file name goes to `network_file`.
void read_scenario_keys(const toml::table& root, Scenario& s, ProblemList& problems, std::string& network_file);

// Reads the network's constants (alpha, beta, euler_step, ...) present in `top`'s table over `n`.
void read_network_constants(TomlReader& top, Network& n);

}  // namespace stigmergy
