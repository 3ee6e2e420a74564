// A dict with an experiment file's keys (stigmergy.sweep's) or a calibration file's (stigmergy.calibrate's) as the
// TOML table the file would hold, so that one reader checks both with the same messages.
#pragma once

#include <string>

#include <toml++/toml.h>

#include "bindings.hpp"

namespace stigmergy::python {

// `who` names the dict in messages ("sweep"). Keys must be str; values bool, int, float (numpy's scalars
// too), str or os.PathLike, dicts, and lists or tuples of these; anything else is a TypeError naming the key.
toml::table toml_table_of_dict(py::handle dict, const std::string& who);

}  // namespace stigmergy::python
