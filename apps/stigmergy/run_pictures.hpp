// The pictures of `stigmergy run --out`: snapshots at chosen minutes, the replay record (robots.csv,
// trajectory.csv, puck_events.csv, for the run record's files), the curves and report.html. Kept apart from run_command.cpp, which only
// wires it in.
#pragma once

#include <map>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "stigmergy/experiment.hpp"
#include "stigmergy/render.hpp"
#include "stigmergy/run_record.hpp"

namespace stigmergy::cli {

struct PictureOptions {
  std::vector<int> snapshot_minutes;
  bool snapshot_sensors = false;
  std::string snapshot_formats = "png,svg";
  int snapshot_width_px = 0;  // 0: automatic (SnapshotStyle)
  double trajectory_period_s = kTrajectoryPeriodS;
  int robots_every = 1;  // robots.csv at every N-th record, and at the first and the last
  bool no_figures = false;

  void add_to(CLI::App& app);
};

// A file of --out that belongs to one run only and must go when a later run into the same directory does not
// write it again: the report would take an earlier run's snapshot or replay for this one's.
bool is_run_picture(const std::string& name);

class RunPictures {
 public:
  // Checks the options against the scenario and --out (throws InputError), before anything is written.
  RunPictures(const PictureOptions& options, const Scenario& s, const std::string& out_dir);
  // Chains its recorders onto the run's hooks, keeping those already set.
  void attach(RunOptions& run);
  // After the run: the record files it kept (robots.csv, and the replay's trajectory.csv and puck_events.csv).
  void add_record_files(RunFiles& files) const;
  // After the run, with the record files written into `dir` (the staging directory of --out): the snapshots,
  // the curves and report.html. Notes (snapshots not drawn) go to stderr.
  void write(const RunResult& result, const std::string& dir);

 private:
  const PictureOptions& options_;
  const Scenario& s_;
  std::string out_dir_;
  std::vector<ImageFormat> formats_;
  int observe_every_steps_ = 0;
  std::string robots_csv_ = kRobotsCsvHeader;
  std::string last_robots_;  // the latest record when it is not one of every N-th
  ReplayRecorder replay_;
  std::map<std::string, std::string> snapshots_;  // file name -> bytes
};

}  // namespace stigmergy::cli
