#include "control/obstacle_avoidance.hpp"

#include <cmath>
#include <numbers>

#include "stigmergy/archive.hpp"

namespace stigmergy {

ObstacleAvoidance::ObstacleAvoidance(const BehaviourParams& p)
    : turn_rate_radps_(p.turn_rate_radps),
      extra_turn_max_rad_(p.extra_turn_max_deg * std::numbers::pi / 180.0),
      corner_escape_(p.corner_escape) {}

bool ObstacleAvoidance::update(const Readings& in, Rng& rng, Command& command) {
  const bool front = obstacle_ahead(in);
  if (phase_ != Phase::kIdle)
    turned_rad_ += std::abs(std::remainder(in.pose.theta_rad - last_heading_rad_, 2.0 * std::numbers::pi));
  last_heading_rad_ = in.pose.theta_rad;
  if (!front) escaping_ = false;  // out of the corner
  if (corner_escape_ && turned_rad_ >= 2.0 * std::numbers::pi) escaping_ = true;
  // Escaping a corner, only S3 counts, and there is no extra angle (it would turn back into the walls).
  const bool blocked = escaping_ ? in.obstacle[2] : front;
  switch (phase_) {
    case Phase::kIdle: {
      if (!blocked) {
        turned_rad_ = 0.0;
        return false;
      }
      // Away from the obstacle: right when it is more to the left, left when more to the right.
      const int left = in.obstacle[0] + in.obstacle[1], right = in.obstacle[3] + in.obstacle[4];
      direction_ = left > right ? -1.0 : left < right ? 1.0 : (rng.coin() ? 1.0 : -1.0);
      command = turn_on_spot(direction_ * turn_rate_radps_, 0.0);
      phase_ = Phase::kUntilClear;
      break;
    }
    case Phase::kUntilClear:
      if (!blocked) {
        if (escaping_) {
          phase_ = Phase::kIdle;
          return false;
        }
        const double extra = rng.uniform(0.0, extra_turn_max_rad_);
        command = turn_on_spot(direction_ * turn_rate_radps_, extra);
        phase_ = Phase::kExtraTurn;
      }
      break;
    case Phase::kExtraTurn:
      if (command.turn_left_rad <= 0.0) {
        phase_ = Phase::kIdle;
        return update(in, rng, command);  // a new obstacle ahead starts a new avoidance at once
      }
      break;
  }
  command.drop_allowed = false;  // Rule 5 outranks Rule 2
  return true;
}

std::string_view ObstacleAvoidance::phase_name() const {
  switch (phase_) {
    case Phase::kIdle: return "";
    case Phase::kUntilClear: return "rule5-until-clear";
    case Phase::kExtraTurn: return "rule5-extra-turn";
  }
  return "";
}

void ObstacleAvoidance::save(ArchiveWriter& out) const {
  out.put(static_cast<std::int32_t>(phase_));
  out.put(direction_);
  out.put(turned_rad_);
  out.put(last_heading_rad_);
  out.put(escaping_);
}

void ObstacleAvoidance::restore(ArchiveReader& in) {
  in.get_enum(phase_, 3, "rule5.phase");
  in.get(direction_);
  in.require(direction_ == 1.0 || direction_ == -1.0, "rule5.direction");
  in.get(turned_rad_);
  in.get(last_heading_rad_);
  in.require(std::isfinite(turned_rad_) && std::isfinite(last_heading_rad_), "rule5.angles");
  in.get(escaping_);
}

Command random_turn(const BehaviourParams& p, Rng& rng) {
  const double side = rng.coin() ? 1.0 : -1.0;
  const double angle = rng.uniform(0.0, p.extra_turn_max_deg * std::numbers::pi / 180.0);
  return turn_on_spot(side * p.turn_rate_radps, angle);
}

}  // namespace stigmergy
