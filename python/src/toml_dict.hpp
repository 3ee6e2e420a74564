// A dict with an experiment file's keys (stigmergy.sweep's) or a calibration file's (stigmergy.calibrate's) as the
// TOML table the file would hold, so that one reader checks both with the same messages. It nests no deeper than a
// file may (kMaxTomlDepth, src/io/toml_reader.hpp) and holds no cycle: a dict that holds itself, or one nested
// 100,000 deep, is a stigmergy.InputError (a ValueError) naming the key, not a segfault.
#pragma once

#include <string>

#include <toml++/toml.h>

#include "bindings.hpp"

namespace stigmergy::python {

// `who` names the dict in messages ("sweep"). Keys must be str; values bool, int, float (numpy's scalars
// too), str or os.PathLike, dicts, and lists or tuples of these; anything else is a TypeError naming the key.
toml::table toml_table_of_dict(py::handle dict, const std::string& who);

}  // namespace stigmergy::python
