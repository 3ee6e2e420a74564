// What `stigmergy sweep`, `reproduce` and `calibrate` share on the command line: the progress bar with its ETA,
// clean stops on SIGINT and SIGTERM, and the closing summary line.
#pragma once

#include <string>

#include "stigmergy/calibration.hpp"
#include "stigmergy/sweep.hpp"

namespace stigmergy::cli {

// Runs the sweep with a progress line on stderr and stops on SIGINT / SIGTERM (every finished run is kept in
// the journal). Returns the exit status: 0 when complete, 128 + the signal when stopped. `what` names the
// command in the progress lines ("sweep", "reproduce").
int run_sweep_with_progress(SweepOptions options, const std::string& what);

// The same for a calibration: the generation, its tolerance, the particles accepted so far and the runs, with
// the generation's ETA; the same stops and a closing summary.
int run_calibration_with_progress(CalibrateOptions options);

}  // namespace stigmergy::cli
