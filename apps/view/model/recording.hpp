// A finished `stigmergy run --out` directory read back for `stigmergy view --replay`: the robots' poses at
// every frame of trajectory.csv, the pucks' states from puck_events.csv, the curves of minutes.csv. The world
// at a chosen time is rebuilt exactly as recorded (no interpolation): the frame at or before that time.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "stigmergy/experiment.hpp"

namespace stigmergy::view {

class Recording {
 public:
  // Reads and checks the directory; throws InputError naming the file, row and value of any damage.
  explicit Recording(const std::string& dir);

  const std::string& dir() const { return dir_; }
  const Scenario& scenario() const { return s_; }
  int robots() const { return robots_; }
  int frames() const { return static_cast<int>(time_cs_.size()); }
  double frame_time_s(int frame) const { return static_cast<double>(time_cs_[frame]) / 100.0; }
  double period_s() const { return period_s_; }
  double end_s() const { return frame_time_s(frames() - 1); }
  const std::vector<MinuteRecord>& minutes() const { return minutes_; }
  // The last frame at or before `time_s` (the first for earlier times).
  int frame_at(double time_s) const;

  // A robot's recorded pose at a frame.
  Pose robot_pose(int frame, int robot) const {
    const std::size_t at = 3 * (static_cast<std::size_t>(frame) * robots_ + robot);
    return {pose_[at], pose_[at + 1], pose_[at + 2]};
  }
  // The world at a frame: robot poses and held pucks, the pucks' positions and holders (a held puck at its
  // robot's scoop centre, as in a live world), the grids built for the cluster count and the sensors.
  void world_at(int frame, World& w) const;

 private:
  struct PuckState {
    double x = 0.0, y = 0.0;
    int holder = -1;
  };
  struct Event {
    std::int64_t time_cs = 0;
    int puck = 0;
    double x_m = 0.0, y_m = 0.0;
    int holder = -1;
  };

  std::string dir_;
  Scenario s_;
  int robots_ = 0;
  double period_s_ = 1.0;
  std::vector<std::int64_t> time_cs_;         // per frame, ascending, in centiseconds as the file has them
  std::vector<float> pose_;                   // frames x robots x (x, y, theta)
  std::vector<int> held_;                     // frames x robots
  std::vector<Event> events_;                 // ascending in time
  // The pucks' states after every kCheckpointEvery events, so that a jump back does not replay from the start.
  std::vector<std::vector<PuckState>> checkpoints_;
  std::size_t checkpoint_every_ = 1;
  std::vector<MinuteRecord> minutes_;
};

}  // namespace stigmergy::view
