// The run that `stigmergy view` shows: the world stepped by the same step() and recorded every minute exactly
// as run_experiment does (src/experiment/run.cpp), so that an unedited viewed run is `stigmergy run`; plus
// what only a viewer needs: stepping by one decision or minute, edits while paused, the trails, the selected
// robot's network history. No GL here: the tests link it without a display.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "stigmergy/experiment.hpp"
#include "stigmergy/network_trace.hpp"
#include "stigmergy/render.hpp"

namespace stigmergy::view {

// One edit made while paused: a robot or a puck put at (x, y) at simulated time t.
struct Edit {
  double time_s = 0.0;
  std::int64_t step = 0;
  bool robot = true;  // false: a puck
  int index = 0;
  double x_m = 0.0, y_m = 0.0;
};

// The recent positions of every robot, sampled every `period_steps` physics steps into a ring of `slots`
// rows (one row per sample, every robot in it: the renderer draws the ring as it is).
struct Trails {
  int period_steps = 50;
  int slots = 61;
  int robots = 0;
  int head = -1;   // the newest row, -1 before the first sample
  int filled = 0;  // rows sampled so far, at most `slots`
  std::vector<float> xy;  // slots x robots x 2, row-major by slot

  void reset(int robot_count, int period, int slot_count);
  void sample(const World& w);
  // A robot moved by hand: its whole trail starts again where it now stands.
  void restart(int robot, double x_m, double y_m);
};

// The selected robot's immune network over the last minute, one entry per network update (a `--trace` row).
struct NetworkHistory {
  int robot = -1;
  int antibodies = 0;
  std::vector<double> time_s;         // ascending
  std::vector<double> concentration;  // time_s.size() x antibodies
  std::string last_row;               // the newest update as a --trace CSV row (without its newline)
  void clear(int robot_index, int antibody_count);
  void add(const NetworkUpdate& u, double keep_s);
};

class LiveRun {
 public:
  // A fresh world of `s` (validated), minute 0 recorded. `record_out`: also keep what `run --out` writes
  // (pucks.csv, robots.csv, the replay record every `trajectory_steps`; 0: none).
  LiveRun(const Scenario& s, bool record_out, int trajectory_steps);

  const Scenario& scenario() const { return s_; }
  const World& world() const { return w_; }
  const std::vector<MinuteRecord>& minutes() const { return minutes_; }
  // Stepping stops where run_experiment stops: one cluster of all pucks, or the cap.
  bool finished() const { return finished_; }
  std::optional<int> minutes_to_single_cluster() const { return single_cluster_minute_; }
  // The run so far as run_experiment would have returned it (run.json's record is built from it).
  RunResult result() const { return {minutes_, single_cluster_minute_, w_.counters, w_.step, w_.time_s}; }
  bool edited() const { return !edits_.empty(); }
  const std::vector<Edit>& edits() const { return edits_; }
  // The first minute recorded after the first edit (every later record is of an edited run), or -1.
  int first_edited_minute() const { return first_edited_minute_; }

  // One physics step (nothing when finished), recording the minute when it ends one.
  void step_once();
  // Physics steps until `count` more have been taken or the run finished; returns the steps taken.
  std::int64_t advance_steps(std::int64_t count);
  // To the count-th next decision time (a multiple of the decision period): from a decision time, exactly
  // count x steps_per_decision steps.
  std::int64_t advance_decisions(int count);
  // To the count-th next record (minute) time.
  std::int64_t advance_minutes(int count);

  // Edits (only while the caller pauses). Throw InputError naming the reason when the place is not allowed:
  // a robot must lie inside the arena and apart from every other robot, a puck on the floor inside it.
  void move_robot(int robot, double x_m, double y_m);
  void move_puck(int puck, double x_m, double y_m);
  // Would move_robot accept (x, y)? Empty when yes, else the reason.
  std::string robot_place_problem(int robot, double x_m, double y_m) const;
  std::string puck_place_problem(int puck, double x_m, double y_m) const;

  Trails& trails() { return trails_; }
  const Trails& trails() const { return trails_; }

  // Follows robot `index`'s network (the immune navigator; others record nothing); -1 follows none.
  void follow_network(int index);
  const NetworkHistory& network_history() const { return history_; }

  // What `run --out` would have written so far (empty unless record_out).
  const std::string& pucks_csv() const { return pucks_csv_; }
  const std::string& robots_csv() const { return robots_csv_; }
  const ReplayRecorder& replay() const { return replay_; }
  int trajectory_steps() const { return trajectory_steps_; }

 private:
  void record_minute();
  void after_edit(bool robot, int index, double x_m, double y_m);

  Scenario s_;
  World w_;
  std::vector<MinuteRecord> minutes_;
  bool finished_ = false;
  std::optional<int> single_cluster_minute_;
  std::vector<Edit> edits_;
  int first_edited_minute_ = -1;
  Trails trails_;
  NetworkHistory history_;
  bool record_out_ = false;
  int trajectory_steps_ = 0;
  std::string pucks_csv_, robots_csv_;
  ReplayRecorder replay_;
};

// The scenario of a new run with another controller, robot count or seed; throws InputError (validate) when
// it cannot be. A changed robot count drops the file's fixed initial poses (they are for the old count).
Scenario with_changes(const Scenario& base, const std::string& controller, int robots, std::uint64_t seed);

}  // namespace stigmergy::view
