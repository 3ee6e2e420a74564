// The random walk of Beckers, Holland and Deneubourg (1994), the paper's baseline (SPEC 3): Rules 1, 2, 5
// and "go forward"; no concentration sensing.
#include "control/controllers.hpp"
#include "control/obstacle_avoidance.hpp"
#include "stigmergy/archive.hpp"

namespace stigmergy {

namespace {

class RandomWalk final : public Controller {
 public:
  explicit RandomWalk(const Scenario& s) : behaviour_(s.behaviour), avoidance_(s.behaviour) {}

  bool uses_concentration() const override { return false; }

  void decide(const Readings& in, Rng& rng, Command& command) override {
    if (avoidance_.update(in, rng, command)) {  // Rule 5 first
      forward_ = turning_ = false;
      return;
    }
    if (in.backup_ended) {  // after Rule 2's back-up: turn by a random angle
      command = random_turn(behaviour_, rng);
      forward_ = false;
      turning_ = true;
      return;
    }
    if (turning_ && command.turn_left_rad > 0.0) return;  // finish the random turn
    turning_ = false;
    if (!forward_) {  // go forward: a straight reference from where the robot now stands
      command = track_from(in.pose, in.pose.theta_rad, in.time_s);
      forward_ = true;
    }
    command.drop_allowed = true;
  }

  ControllerState state() const override {
    ControllerState st;
    if (avoidance_.active()) st.behaviour = avoidance_.phase_name();
    else if (turning_) st.behaviour = "turn-after-backup";
    else if (forward_) st.behaviour = "forward";
    return st;
  }

  std::unique_ptr<Controller> clone() const override { return std::make_unique<RandomWalk>(*this); }

  void save(ArchiveWriter& out) const override {
    avoidance_.save(out);
    out.put(forward_);
    out.put(turning_);
  }

  void restore(ArchiveReader& in) override {
    avoidance_.restore(in);
    in.get(forward_);
    in.get(turning_);
  }

 private:
  BehaviourParams behaviour_;
  ObstacleAvoidance avoidance_;
  bool forward_ = false;
  bool turning_ = false;  // the random turn after a back-up is under way
};

}  // namespace

std::unique_ptr<Controller> make_random_walk(const Scenario& s) { return std::make_unique<RandomWalk>(s); }

}  // namespace stigmergy
