// Rules 1-5 with concentration sensing (paper section 2, Fig. 9; SPEC 3). Priorities: Rule 5 > Rule 2 >
// Rule 1 > Rules 3/4. Rules 1 and 2 run in the gripper stage at every physics step (step.cpp); this
// controller arbitrates Rule 5 and the goal following of Rules 3/4.
#include <cmath>
#include <numbers>

#include "control/controllers.hpp"
#include "control/goal_sector.hpp"
#include "control/obstacle_avoidance.hpp"
#include "stigmergy/archive.hpp"

namespace stigmergy {

namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

class Rules final : public Controller {
 public:
  explicit Rules(const Scenario& s)
      : behaviour_(s.behaviour),
        avoidance_(s.behaviour),
        turn_rate_radps_(s.behaviour.turn_rate_radps),
        heading_tolerance_rad_(s.behaviour.heading_tolerance_deg * kDegToRad) {
    for (int k = 0; k < kSectors; ++k) sector_centre_rad_[k] = s.sensors.sector_centres_deg[k] * kDegToRad;
  }

  void decide(const Readings& in, Rng& rng, Command& command) override {
    // Rule 2's back-up replaced the reference; goal following resumes from the pose it left (SPEC 3).
    if (avoidance_.update(in, rng, command)) {  // Rule 5 first; it disallows drops while active
      mode_ = Mode::kNone;
      return;
    }
    if (in.backup_ended) {
      mode_ = Mode::kNone;
      // After the back-up, turn by a random angle as Beckers et al.'s robots do (docs/model.md: without it
      // the robot drives straight back into the pile it just left, and takes and drops there for ever).
      if (behaviour_.random_turn_after_backup) {
        command = random_turn(behaviour_, rng);
        mode_ = Mode::kTurning;
        return;
      }
    }
    if (mode_ == Mode::kTurning && command.turn_left_rad > 0.0) return;  // finish the random turn
    if (mode_ == Mode::kTurning) mode_ = Mode::kNone;
    const int goal = goal_sector(in.concentration, in.holding, goal_, rng);
    if (goal == kNoGoal) {
      // All pucks behind: turn on the spot until a concentration detector sees one (paper section 2).
      if (mode_ != Mode::kSearching) command = turn_on_spot(turn_rate_radps_, 0.0);
      mode_ = Mode::kSearching;
    } else {
      // Rules 3/4: the goal sector's centre, fixed when chosen; kept while the goal sector is unchanged
      // and the robot is still turning towards it (SPEC 3).
      const double error = std::remainder(target_rad_ - in.pose.theta_rad, 2.0 * std::numbers::pi);
      const bool keep = mode_ == Mode::kFollowing && goal == goal_ && std::abs(error) > heading_tolerance_rad_;
      if (!keep) {
        target_rad_ = in.pose.theta_rad + sector_centre_rad_[goal];
        command = track_from(in.pose, target_rad_, in.time_s);
      }
      mode_ = Mode::kFollowing;
    }
    goal_ = goal;
    command.drop_allowed = true;
  }

  ControllerState state() const override {
    ControllerState st;
    st.goal_sector = goal_ == kNoGoal ? 0 : goal_ + 1;
    if (avoidance_.active()) {
      st.behaviour = avoidance_.phase_name();
      return st;
    }
    switch (mode_) {
      case Mode::kNone: break;
      case Mode::kFollowing: st.behaviour = "goal-following"; break;
      case Mode::kSearching: st.behaviour = "goal-search"; break;
      case Mode::kTurning: st.behaviour = "turn-after-backup"; break;
    }
    return st;
  }

  std::unique_ptr<Controller> clone() const override { return std::make_unique<Rules>(*this); }

  void save(ArchiveWriter& out) const override {
    avoidance_.save(out);
    out.put(static_cast<std::int32_t>(mode_));
    out.put(static_cast<std::int32_t>(goal_));
    out.put(target_rad_);
  }

  void restore(ArchiveReader& in) override {
    avoidance_.restore(in);
    in.get_enum(mode_, 4, "rules.mode");
    goal_ = in.get_int(kNoGoal, kSectors - 1, "rules.goal");
    in.get(target_rad_);
    in.require(std::isfinite(target_rad_), "rules.target_rad");
  }

 private:
  enum class Mode { kNone, kFollowing, kSearching, kTurning };
  BehaviourParams behaviour_;
  ObstacleAvoidance avoidance_;
  double turn_rate_radps_;
  double heading_tolerance_rad_;
  std::array<double, kSectors> sector_centre_rad_{};
  Mode mode_ = Mode::kNone;  // what `command` currently holds, when it is this controller's own
  int goal_ = kNoGoal;       // the goal sector of the last goal decision (the tie rule keeps it)
  double target_rad_ = 0.0;
};

}  // namespace

std::unique_ptr<Controller> make_rules(const Scenario& s) { return std::make_unique<Rules>(s); }

}  // namespace stigmergy
