// What `stigmergy sweep` and `stigmergy reproduce` share on the command line: the progress bar with its ETA,
// clean stops on SIGINT and SIGTERM, and the closing summary line.
#pragma once

#include <string>

#include "stigmergy/sweep.hpp"

namespace stigmergy::cli {

// Runs the sweep with a progress line on stderr and stops on SIGINT / SIGTERM (every finished run is kept in
// the journal). Returns the exit status: 0 when complete, 128 + the signal when stopped. `what` names the
// command in the progress lines ("sweep", "reproduce").
int run_sweep_with_progress(SweepOptions options, const std::string& what);

}  // namespace stigmergy::cli
