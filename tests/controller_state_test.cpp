// Controller::state(), the introspection that viewers and bindings read: each controller names the
// behaviour in charge (Rule 5's phases, the turn after a back-up, goal following) and the immune navigator
// exposes its antibodies, winner and epitopes exactly as its trace reports them.
#include <cmath>

#include <gtest/gtest.h>

#include "control/controllers.hpp"
#include "stigmergy/network_trace.hpp"

namespace stigmergy {
namespace {

Readings readings(std::array<int, kSectors> pucks, std::array<bool, kSectors> obstacle = {}, bool holding = false,
                  bool backup_ended = false) {
  Readings in;
  in.time_s = 10.0;
  in.pose = {0.45, 0.45, 0.3};
  in.obstacle = obstacle;
  in.holding = holding;
  in.backup_ended = backup_ended;
  for (int k = 0; k < kSectors; ++k) in.concentration[k] = pucks[k] / 49.0;
  return in;
}

constexpr std::array<bool, kSectors> kAhead{false, false, true, false, false};
constexpr std::array<bool, kSectors> kLeft{true, false, false, false, false};

TEST(ControllerState, RandomWalkGoesForwardThenAvoidsThenTurnsAfterABackup) {
  Scenario s = paper_scenario();
  auto c = make_random_walk(s);
  Rng rng{1};
  Command cmd;
  EXPECT_EQ(c->state().behaviour, "idle");
  c->decide(readings({}), rng, cmd);
  EXPECT_EQ(c->state().behaviour, "forward");
  c->decide(readings({}, kAhead), rng, cmd);
  EXPECT_EQ(c->state().behaviour, "rule5-until-clear");
  c->decide(readings({}), rng, cmd);  // clear: on by the extra angle
  EXPECT_EQ(c->state().behaviour, "rule5-extra-turn");
  EXPECT_TRUE(c->state().antibody_level.empty());
  Command fresh;
  c->decide(readings({}, {}, false, true), rng, fresh);
  EXPECT_EQ(c->state().behaviour, "turn-after-backup");
}

TEST(ControllerState, RulesReportTheGoalSectorAndTheirMode) {
  Scenario s = paper_scenario();
  s.controller = "rules";
  auto c = make_rules(s);
  Rng rng{2};
  Command cmd;
  c->decide(readings({4, 0, 9, 2, 7}), rng, cmd);  // not holding: the minimum non-zero, S4
  EXPECT_EQ(c->state().behaviour, "goal-following");
  EXPECT_EQ(c->state().goal_sector, 4);
  c->decide(readings({0, 0, 0, 0, 0}), rng, cmd);  // every puck behind: turn until one is seen
  EXPECT_EQ(c->state().behaviour, "goal-search");
  EXPECT_EQ(c->state().goal_sector, 0);
  c->decide(readings({4, 0, 9, 2, 7}, kAhead), rng, cmd);
  EXPECT_EQ(c->state().behaviour, "rule5-until-clear");
}

TEST(ControllerState, ImmuneNavigatorExposesWhatItsTraceRecords) {
  Scenario s = paper_scenario();
  s.controller = "immune";
  auto c = make_immune_navigator(s);
  NetworkUpdate last;
  std::vector<double> traced;
  ASSERT_TRUE(observe_network(*c, [&](const NetworkUpdate& u) {
    last = u;
    traced.assign(u.concentration.begin(), u.concentration.end());
  }));
  Rng rng{3};
  Command cmd;
  const ControllerState rest = c->state();
  EXPECT_EQ(rest.behaviour, "idle");
  ASSERT_EQ(rest.antibody_level.size(), 12u);
  EXPECT_EQ(rest.antibody_level[0], 0.0);  // A_i = 0 at the start of a run (SPEC 4)
  EXPECT_EQ(rest.winner, 0);

  c->decide(readings({9, 9, 9, 9, 1}, kLeft), rng, cmd);  // goal (minimum) in S5, a wall in S1
  const ControllerState st = c->state();
  EXPECT_EQ(st.behaviour, "immune-network");
  EXPECT_EQ(st.goal_sector, 5);
  EXPECT_EQ(st.goal_epitope, 0b00001u);
  EXPECT_EQ(st.obstacle_epitope, 0b10000u);
  EXPECT_EQ(st.winner, last.winner);
  ASSERT_EQ(st.antibody_concentration.size(), traced.size());
  for (std::size_t i = 0; i < traced.size(); ++i) EXPECT_EQ(st.antibody_concentration[i], traced[i]) << i;
  // a_i = sigma(A_i) = 1 / (1 + exp(0.5 - A_i)) (Ishiguro's squashing, SPEC 4).
  for (std::size_t i = 0; i < traced.size(); ++i)
    EXPECT_NEAR(st.antibody_concentration[i], 1.0 / (1.0 + std::exp(0.5 - st.antibody_level[i])), 1e-15) << i;

  Command fresh;
  c->decide(readings({9, 9, 9, 9, 1}, {}, false, true), rng, fresh);
  EXPECT_EQ(c->state().behaviour, "turn-after-backup");
}

}  // namespace
}  // namespace stigmergy
