// What `stigmergy view --out DIR` writes on exit: the files of `stigmergy run --out` for the run on screen
// (minutes.csv, pucks.csv, robots.csv, trajectory.csv, puck_events.csv, run.json), staged and moved into place
// together. An edited run says so: run.json has "edited": true and the list of edits, and minutes.csv gains
// an `edited` column (1 from the first record after the first edit). An unedited run's files are those of
// `stigmergy run` with the same scenario and seed, up to the minute the viewer reached.
#pragma once

#include <string>

#include "stigmergy/staged_output.hpp"
#include "view/model/live_run.hpp"

namespace stigmergy::view {

std::string view_minutes_csv(const LiveRun& run);
// Writes into the staging directory of `out` (made when the viewer started, so that an unwritable --out is
// refused before the window opens) and commits.
void write_view_output(const LiveRun& run, StagedOutput& out);

}  // namespace stigmergy::view
