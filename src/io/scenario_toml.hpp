// A scenario, or a network, written as the file that reads back into it (calibrate's calibrated.toml): every
// key that run.json echoes (to_json), laid out as a scenario file lays it out, so that a key added to the
// scenario is written as soon as run.json has it.
#pragma once

#include <map>
#include <string>

#include "stigmergy/scenario.hpp"

namespace stigmergy {

// `network_file`: the value of the top-level `network` key (a path relative to where the file will be), or empty
// for none, the built-in network. `comments`: a comment after a key's line, by its dotted name. Numbers are
// written as the shortest decimals that read back as the same doubles.
std::string scenario_toml(const Scenario& s, const std::string& network_file,
                          const std::map<std::string, std::string>& comments = {});

std::string network_toml(const Network& n);

}  // namespace stigmergy
