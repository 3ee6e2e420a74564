// The immune navigator (paper section 3, Figs. 5-8; SPEC 3-4): Rules 1 and 2 unchanged (the gripper
// stage of step.cpp), and Rule 3a: at every decision the immune network of eq. 2 picks an action, the
// arbitration between goal following and obstacle avoidance.
#include <cmath>
#include <memory>
#include <numbers>

#include "control/controllers.hpp"
#include "control/goal_sector.hpp"
#include "control/immune_network.hpp"
#include "control/obstacle_avoidance.hpp"
#include "stigmergy/archive.hpp"
#include "stigmergy/network_trace.hpp"

namespace stigmergy {

namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

// The compiled network is constant (affinity tables of about 9 KB), so every robot of a world, and every
// world of a thread, shares one copy instead of compiling its own: 10,000 robots then keep one table hot in
// the cache rather than 90 MB of copies (issue 11). One per thread, so that parallel runs need no lock.
std::shared_ptr<const ImmuneNetwork> compiled(const Network& network) {
  thread_local Network last;
  thread_local std::shared_ptr<const ImmuneNetwork> net;
  if (!net || !(last == network)) {
    net = std::make_shared<const ImmuneNetwork>(network);
    last = network;
  }
  return net;
}

class ImmuneNavigator final : public Controller, public ObservableNetwork {
 public:
  explicit ImmuneNavigator(const Scenario& s)
      : behaviour_(s.behaviour),
        network_(compiled(s.network)),
        state_(network_->rest()),
        turn_back_rad_(s.behaviour.turn_back_deg * kDegToRad),
        reached_heading_rad_(s.behaviour.reached_heading_rad) {}

  void observe(NetworkObserver observer) override { observer_ = std::move(observer); }

  void decide(const Readings& in, Rng& rng, Command& command) override {
    // After Rule 2's back-up, a random turn as Beckers et al.'s robots make (docs/model.md: from the
    // back-up pose the network's choice is to go forward, into the pile just left, and take from it again).
    // The network resumes, with its memory, once the turn is done or an obstacle is ahead.
    if (in.backup_ended && behaviour_.random_turn_after_backup) {
      command = random_turn(behaviour_, rng);
      turning_ = true;
      return;
    }
    if (turning_) {
      if (!obstacle_ahead(in) && command.turn_left_rad > 0.0) return;
      turning_ = false;
    }
    // The antigens (paper section 3): the IR bits, and the one-hot goal sector.
    goal_ = goal_sector(in.concentration, in.holding, goal_, rng);
    unsigned obstacle = 0;
    for (int k = 0; k < kSectors; ++k) obstacle = (obstacle << 1) | (in.obstacle[k] ? 1u : 0u);
    obstacle_ = obstacle;
    updated_ = true;
    network_->update(obstacle, goal_epitope(goal_), state_);
    const int selected = network_->winner(state_);
    const int winner = selected >= 0 ? selected : winner_;  // below threshold: keep the previous action

    if (winner >= 0) {
      const Action action = network_->antibody(winner).action;
      // Re-anchor when the winner changes, when a turn has reached its heading (so that a persistent
      // obstacle gives a continued turn), and after Rule 2's back-up, which replaced the reference
      // (SPEC 3).
      bool anchor = winner != winner_ || in.backup_ended || command.motion != Motion::kTrack;
      if (!anchor && action != Action::kFront) {
        const double error = std::remainder(target_rad_ - in.pose.theta_rad, 2.0 * std::numbers::pi);
        anchor = std::abs(error) < reached_heading_rad_;
      }
      if (winner != winner_ && action == Action::kTurnBack) turn_back_sign_ = rng.coin() ? 1.0 : -1.0;
      if (anchor) {
        target_rad_ = in.pose.theta_rad + offset(action);
        command = track_from(in.pose, target_rad_, in.time_s);
      }
    }
    winner_ = winner;
    // Rule 5 outranks Rule 2: the microswitch may drop only on decisions free of obstacles (SPEC 3).
    command.drop_allowed = obstacle == 0;

    if (observer_) {
      observer_(NetworkUpdate{in.time_s, in.pose, in.holding, in.obstacle, goal_ == kNoGoal ? 0 : goal_ + 1,
                              winner + 1, std::span<const double>(state_.concentration.data(), network_->size())});
    }
  }

  ControllerState state() const override {
    ControllerState st;
    st.behaviour = turning_ ? "turn-after-backup" : updated_ ? "immune-network" : "idle";
    st.goal_sector = goal_ == kNoGoal ? 0 : goal_ + 1;
    const auto n = static_cast<std::size_t>(network_->size());
    st.antibody_level = std::span<const double>(state_.level.data(), n);
    st.antibody_concentration = std::span<const double>(state_.concentration.data(), n);
    st.winner = winner_ + 1;
    st.obstacle_epitope = obstacle_;
    st.goal_epitope = goal_epitope(goal_);
    return st;
  }

  std::unique_ptr<Controller> clone() const override { return std::make_unique<ImmuneNavigator>(*this); }

  void save(ArchiveWriter& out) const override {
    out.put(turning_);
    out.put(static_cast<std::int32_t>(network_->size()));
    for (int i = 0; i < network_->size(); ++i) {
      out.put(state_.level[i]);
      out.put(state_.concentration[i]);
    }
    out.put(static_cast<std::int32_t>(goal_));
    out.put(static_cast<std::int32_t>(winner_));
    out.put(obstacle_);
    out.put(updated_);
    out.put(target_rad_);
    out.put(turn_back_sign_);
  }

  void restore(ArchiveReader& in) override {
    in.get(turning_);
    in.require(in.get<std::int32_t>() == network_->size(), "immune.antibodies (the scenario's network differs)");
    for (int i = 0; i < network_->size(); ++i) {
      in.get(state_.level[i]);
      in.get(state_.concentration[i]);
      in.require(std::isfinite(state_.level[i]) && std::isfinite(state_.concentration[i]), "immune.levels");
    }
    goal_ = in.get_int(kNoGoal, kSectors - 1, "immune.goal");
    winner_ = in.get_int(-1, network_->size() - 1, "immune.winner");
    in.get(obstacle_);
    in.require(obstacle_ < 32u, "immune.obstacle_epitope");
    in.get(updated_);
    in.get(target_rad_);
    in.require(std::isfinite(target_rad_), "immune.target_rad");
    in.get(turn_back_sign_);
    in.require(turn_back_sign_ == 1.0 || turn_back_sign_ == -1.0, "immune.turn_back_sign");
  }

 private:
  // The actions' heading offsets (SPEC 3): LS/LM to the left (counter-clockwise), RS/RM to the right;
  // TurnBack short of 180 degrees, the tracker's unstable point, on a side drawn when it is chosen.
  double offset(Action action) const {
    switch (action) {
      case Action::kFront: return 0.0;
      case Action::kLeftSmall: return std::numbers::pi / 4.0;
      case Action::kLeftMedium: return std::numbers::pi / 2.0;
      case Action::kRightSmall: return -std::numbers::pi / 4.0;
      case Action::kRightMedium: return -std::numbers::pi / 2.0;
      case Action::kTurnBack: return turn_back_sign_ * turn_back_rad_;
    }
    return 0.0;
  }

  BehaviourParams behaviour_;
  bool turning_ = false;  // the random turn after a back-up is under way
  std::shared_ptr<const ImmuneNetwork> network_;
  ImmuneState state_;  // A persists between decisions: the network's "system-level" memory (SPEC 4)
  double turn_back_rad_;
  double reached_heading_rad_;
  int goal_ = kNoGoal;
  int winner_ = -1;  // the acting antibody, -1 until one has been selected
  unsigned obstacle_ = 0;  // the obstacle epitope of the last update
  bool updated_ = false;   // the network has run at least once
  double target_rad_ = 0.0;
  double turn_back_sign_ = 1.0;
  NetworkObserver observer_;
};

}  // namespace

std::unique_ptr<Controller> make_immune_navigator(const Scenario& s) {
  return std::make_unique<ImmuneNavigator>(s);
}

}  // namespace stigmergy
