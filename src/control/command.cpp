#include <cmath>
#include <limits>

#include "stigmergy/controller.hpp"

namespace stigmergy {

Command track_from(const Pose& pose, double heading_rad, double time_s) {
  Command c;
  c.motion = Motion::kTrack;
  c.x0_m = pose.x_m;
  c.y0_m = pose.y_m;
  c.t0_s = time_s;
  c.heading_rad = heading_rad;
  c.cos_heading = std::cos(heading_rad);
  c.sin_heading = std::sin(heading_rad);
  return c;
}

Command turn_on_spot(double rate_radps, double angle_rad) {
  Command c;
  c.motion = Motion::kTurn;
  c.turn_rate_radps = rate_radps;
  c.turn_left_rad = angle_rad > 0.0 ? angle_rad : std::numeric_limits<double>::infinity();
  return c;
}

}  // namespace stigmergy
