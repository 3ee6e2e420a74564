// Rule 5, obstacle avoidance after Beckers et al. (1994): on an obstacle ahead, turn on the spot away from
// it until the front sectors are clear, then on by a random extra angle, then hand back (SPEC 3).
#pragma once

#include <string_view>

#include "stigmergy/controller.hpp"

namespace stigmergy {

// "Ahead" is the three front sectors S2, S3, S4: a robot touching a wall sees it over more than the blind
// back arc, so "until every O_i = 0" would never end (SPEC 3). In a corner even the front three can stay
// lit at every heading but a window of a degree or two, which the extra angle always turns out of again
// (docs/model.md): with behaviour.corner_escape, after a full turn without getting free, a clear S3 is
// enough and the extra angle is skipped, until the robot has left the corner.
inline bool obstacle_ahead(const Readings& in) { return in.obstacle[1] || in.obstacle[2] || in.obstacle[3]; }

class ObstacleAvoidance {
 public:
  explicit ObstacleAvoidance(const BehaviourParams& p);
  // True while Rule 5 commands the robot (it then owns `command`, drops disallowed).
  bool update(const Readings& in, Rng& rng, Command& command);
  bool active() const { return phase_ != Phase::kIdle; }
  // The phase in ControllerState's words ("rule5-until-clear", "rule5-extra-turn"), or "" when idle.
  std::string_view phase_name() const;
  // The episode's state, for a saved world (stigmergy/archive.hpp).
  void save(ArchiveWriter& out) const;
  void restore(ArchiveReader& in);

 private:
  enum class Phase { kIdle, kUntilClear, kExtraTurn };
  double turn_rate_radps_;
  double extra_turn_max_rad_;
  bool corner_escape_;
  Phase phase_ = Phase::kIdle;
  double direction_ = 1.0;  // +1 counter-clockwise (left), -1 clockwise (right)
  double turned_rad_ = 0.0;  // turned in this avoidance episode (chained avoidances count as one)
  double last_heading_rad_ = 0.0;
  bool escaping_ = false;    // a corner: after a full turn, S3 alone decides, until the front is clear
};

// A random turn on the spot: a random side, an angle drawn from U(0, max) (Rule 5's extra angle).
Command random_turn(const BehaviourParams& p, Rng& rng);

}  // namespace stigmergy
