// Rule 5, obstacle avoidance after Beckers et al. (1994): on an obstacle ahead, turn on the spot away from
// it until the front sectors are clear, then on by a random extra angle, then hand back (SPEC 3).
#pragma once

#include "stigmergy/controller.hpp"

namespace stigmergy {

// "Ahead" is the three front sectors S2, S3, S4: a robot touching a wall sees it over more than the blind
// back arc, so "until every O_i = 0" would never end (SPEC 3).
inline bool obstacle_ahead(const Readings& in) { return in.obstacle[1] || in.obstacle[2] || in.obstacle[3]; }

class ObstacleAvoidance {
 public:
  explicit ObstacleAvoidance(const BehaviourParams& p);
  // True while Rule 5 commands the robot (it then owns `command`, drops disallowed).
  bool update(const Readings& in, Rng& rng, Command& command);
  bool active() const { return phase_ != Phase::kIdle; }

 private:
  enum class Phase { kIdle, kUntilClear, kExtraTurn };
  double turn_rate_radps_;
  double extra_turn_max_rad_;
  Phase phase_ = Phase::kIdle;
  double direction_ = 1.0;  // +1 counter-clockwise (left), -1 clockwise (right)
};

// A random turn on the spot: a random side, an angle drawn from U(0, max) (Rule 5's extra angle).
Command random_turn(const BehaviourParams& p, Rng& rng);

}  // namespace stigmergy
