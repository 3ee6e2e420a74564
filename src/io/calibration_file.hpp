// A calibration from a TOML table already in memory: what a calibration file holds, built by another front end
// (the Python module's stigmergy.calibrate({...}) builds the table from a dict). The same checks and messages as
// a file's; a table built in memory has no lines, so the messages name none.
#pragma once

#include <string>

#include <toml++/toml.h>

#include "stigmergy/calibration.hpp"

namespace stigmergy {

// `source` names the calibration in messages (a file's path, or "calibrate"), and its stem is the default
// name; a relative `scenario` path is taken from `base_dir` (a file's directory; empty: the working directory).
Calibration parse_calibration_table(const toml::table& root, const std::string& source, const std::string& base_dir);

}  // namespace stigmergy
