// The immune navigator (paper section 3; SPEC 3-4) on hand-made readings: antigens, actions, re-anchoring,
// the drop check, the observer hook, and `stigmergy run --trace` through the real binary.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include <gtest/gtest.h>

#include "cli.hpp"
#include "control/controllers.hpp"
#include "stigmergy/network_trace.hpp"

namespace stigmergy {
namespace {

constexpr double kPi = std::numbers::pi;

Readings readings(double theta_rad, std::array<int, kSectors> pucks, std::array<bool, kSectors> obstacle = {},
                  bool holding = false, double time_s = 10.0) {
  Readings in;
  in.time_s = time_s;
  in.pose = {0.45, 0.45, theta_rad};
  in.obstacle = obstacle;
  in.holding = holding;
  for (int k = 0; k < kSectors; ++k) in.concentration[k] = pucks[k] / 49.0;
  return in;
}

constexpr std::array<bool, kSectors> kFree{};
constexpr std::array<bool, kSectors> kAhead{false, false, true, false, false};
constexpr std::array<bool, kSectors> kAll{true, true, true, true, true};
constexpr std::array<int, kSectors> kGoalAhead{9, 9, 1, 9, 9};  // not holding: the minimum, S3

struct Navigator : ::testing::Test {
  Scenario s = paper_scenario();
  std::unique_ptr<Controller> c = make_immune_navigator(s);
  Rng rng{5};
  Command cmd;
  std::vector<NetworkUpdate> updates;
  std::vector<std::vector<double>> concentrations;
  void SetUp() override {
    ASSERT_TRUE(observe_network(*c, [this](const NetworkUpdate& u) {
      updates.push_back(u);
      concentrations.emplace_back(u.concentration.begin(), u.concentration.end());
    }));
  }
};

TEST_F(Navigator, FreeSpaceFollowsTheGoalSectorsAntibody) {
  c->decide(readings(0.2, {1, 9, 9, 9, 9}), rng, cmd);  // goal S1: antibody 7, LM, +90 degrees
  EXPECT_EQ(updates.back().winner, 7);
  EXPECT_EQ(updates.back().goal, 1);
  EXPECT_EQ(cmd.motion, Motion::kTrack);
  EXPECT_DOUBLE_EQ(cmd.heading_rad, 0.2 + kPi / 2);
  EXPECT_TRUE(cmd.drop_allowed);
}

TEST_F(Navigator, HoldingTheGoalIsTheMaximum) {
  c->decide(readings(0.0, {1, 2, 3, 4, 20}, kFree, true), rng, cmd);  // S5: antibody 11, RM
  EXPECT_EQ(updates.back().goal, 5);
  EXPECT_EQ(updates.back().winner, 11);
  EXPECT_DOUBLE_EQ(cmd.heading_rad, -kPi / 2);
}

TEST_F(Navigator, GoalNoneTurnsBackOnARandomSide) {
  c->decide(readings(0.0, {0, 0, 0, 0, 0}), rng, cmd);  // antibody 12, TurnBack
  EXPECT_EQ(updates.back().goal, 0);
  EXPECT_EQ(updates.back().winner, 12);
  EXPECT_NEAR(std::abs(cmd.heading_rad), s.behaviour.turn_back_deg * kPi / 180, 1e-15);
  int left = 0;
  for (int seed = 0; seed < 200; ++seed) {
    auto fresh = make_immune_navigator(s);
    Rng r(static_cast<std::uint64_t>(seed));
    Command k;
    fresh->decide(readings(0.0, {0, 0, 0, 0, 0}), r, k);
    left += k.heading_rad > 0;
  }
  EXPECT_GT(left, 60);
  EXPECT_LT(left, 140);
}

TEST_F(Navigator, TheDropCheckRunsOnlyWithoutObstacles) {
  c->decide(readings(0.0, kGoalAhead), rng, cmd);
  EXPECT_TRUE(cmd.drop_allowed);
  c->decide(readings(0.0, kGoalAhead, {true, false, false, false, false}), rng, cmd);  // a side bit alone
  EXPECT_FALSE(cmd.drop_allowed);
  c->decide(readings(0.0, kGoalAhead, {false, false, false, false, true}), rng, cmd);
  EXPECT_FALSE(cmd.drop_allowed);
  c->decide(readings(0.0, kGoalAhead), rng, cmd);
  EXPECT_TRUE(cmd.drop_allowed);
}

TEST_F(Navigator, AnObstacleAheadAfterFreeDecisionsGivesFrontThenRS) {
  for (int k = 0; k < 3; ++k) c->decide(readings(0.0, kGoalAhead, kFree, false, 10.0 + 0.1 * k), rng, cmd);
  EXPECT_EQ(updates.back().winner, 9);
  const Command line = cmd;
  c->decide(readings(0.0, kGoalAhead, kAhead, false, 10.3), rng, cmd);
  EXPECT_EQ(updates.back().winner, 9);  // SPEC 4: Front at the first decision ...
  EXPECT_EQ(cmd.t0_s, line.t0_s);       // ... the same antibody: the same reference
  EXPECT_FALSE(cmd.drop_allowed);
  c->decide(readings(0.0, kGoalAhead, kAhead, false, 10.4), rng, cmd);
  EXPECT_EQ(updates.back().winner, 2);  // ... RS from the second: re-anchored at -45 degrees
  EXPECT_DOUBLE_EQ(cmd.heading_rad, -kPi / 4);
  EXPECT_EQ(cmd.t0_s, 10.4);
}

TEST_F(Navigator, ATurnIsReAnchoredWhenItsHeadingIsReachedSoAPersistentObstacleGivesAContinuedTurn) {
  c->decide(readings(0.0, kGoalAhead, kAhead, false, 10.0), rng, cmd);  // from rest: RS
  ASSERT_EQ(updates.back().winner, 2);
  EXPECT_DOUBLE_EQ(cmd.heading_rad, -kPi / 4);
  c->decide(readings(-0.3, kGoalAhead, kAhead, false, 10.1), rng, cmd);  // not reached: kept
  ASSERT_EQ(updates.back().winner, 2);
  EXPECT_EQ(cmd.t0_s, 10.0);
  EXPECT_DOUBLE_EQ(cmd.heading_rad, -kPi / 4);
  const double near = -kPi / 4 + 0.5 * s.behaviour.reached_heading_rad;
  c->decide(readings(near, kGoalAhead, kAhead, false, 10.2), rng, cmd);  // reached: on by -45 again
  ASSERT_EQ(updates.back().winner, 2);
  EXPECT_EQ(cmd.t0_s, 10.2);
  EXPECT_DOUBLE_EQ(cmd.heading_rad, near - kPi / 4);
}

TEST_F(Navigator, FrontIsNotReAnchoredWhileItsAntibodyWins) {
  c->decide(readings(0.0, kGoalAhead, kFree, false, 10.0), rng, cmd);
  ASSERT_EQ(updates.back().winner, 9);
  c->decide(readings(0.001, kGoalAhead, kFree, false, 10.1), rng, cmd);
  ASSERT_EQ(updates.back().winner, 9);
  EXPECT_EQ(cmd.t0_s, 10.0);
  EXPECT_EQ(cmd.heading_rad, 0.0);
}

TEST_F(Navigator, ACorneredRobotKeepsTurningBackOnTheSameSide) {
  c->decide(readings(0.0, kGoalAhead, kAll, false, 10.0), rng, cmd);
  ASSERT_EQ(updates.back().winner, 6);  // 11111: TurnBack
  const double first = cmd.heading_rad;
  EXPECT_NEAR(std::abs(first), s.behaviour.turn_back_deg * kPi / 180, 1e-15);
  c->decide(readings(first, kGoalAhead, kAll, false, 20.0), rng, cmd);  // reached, still cornered
  ASSERT_EQ(updates.back().winner, 6);
  EXPECT_EQ(cmd.t0_s, 20.0);
  EXPECT_DOUBLE_EQ(cmd.heading_rad, 2 * first);
}

TEST_F(Navigator, AfterTheBackUpARandomTurnThenTheNetworkResumes) {
  c->decide(readings(0.0, kGoalAhead, kFree, false, 10.0), rng, cmd);
  ASSERT_EQ(updates.back().winner, 9);
  const std::size_t before = updates.size();
  cmd.motion = Motion::kStop;
  Readings after = readings(0.0, kGoalAhead, kFree, false, 12.0);
  after.backup_ended = true;
  c->decide(after, rng, cmd);
  ASSERT_EQ(cmd.motion, Motion::kTurn);  // docs/model.md, change 2
  EXPECT_LE(cmd.turn_left_rad, kPi / 2);
  EXPECT_EQ(updates.size(), before);  // the network is not consulted during the turn
  cmd.turn_left_rad = 0.0;
  c->decide(readings(0.5, kGoalAhead, kFree, false, 12.5), rng, cmd);
  EXPECT_EQ(updates.size(), before + 1);
  EXPECT_EQ(cmd.motion, Motion::kTrack);
  EXPECT_EQ(cmd.t0_s, 12.5);
}

TEST_F(Navigator, AfterTheBackUpTheWinnersActionIsAnchoredAgainUnderSpecOriginal) {
  s.behaviour.random_turn_after_backup = false;
  c = make_immune_navigator(s);
  SetUp();
  c->decide(readings(0.0, kGoalAhead, kFree, false, 10.0), rng, cmd);
  ASSERT_EQ(updates.back().winner, 9);
  cmd.motion = Motion::kStop;  // what the end of Rule 2's back-up leaves
  Readings after = readings(0.0, kGoalAhead, kFree, false, 12.0);
  after.pose.x_m = 0.40;
  after.backup_ended = true;
  c->decide(after, rng, cmd);
  ASSERT_EQ(updates.back().winner, 9);
  EXPECT_EQ(cmd.motion, Motion::kTrack);
  EXPECT_EQ(cmd.t0_s, 12.0);
  EXPECT_EQ(cmd.x0_m, 0.40);
}

TEST_F(Navigator, TheObserverSeesEveryUpdateWithItsAntigensAndConcentrations) {
  c->decide(readings(0.7, {20, 2, 1, 3, 4}, {false, true, true, false, false}, true, 3.5), rng, cmd);
  ASSERT_EQ(updates.size(), 1u);
  const NetworkUpdate& u = updates[0];
  EXPECT_EQ(u.time_s, 3.5);
  EXPECT_EQ(u.pose.theta_rad, 0.7);
  EXPECT_TRUE(u.holding);
  EXPECT_EQ(u.obstacle, (std::array<bool, kSectors>{false, true, true, false, false}));
  EXPECT_EQ(u.goal, 1);  // holding: the maximum
  ASSERT_EQ(concentrations[0].size(), 12u);
  int best = 0;
  for (int i = 1; i < 12; ++i)
    if (concentrations[0][i] > concentrations[0][best]) best = i;
  EXPECT_EQ(u.winner, best + 1);
}

TEST(NavigatorObserver, OnlyControllersWithANetworkCanBeObserved) {
  Scenario s = paper_scenario();
  EXPECT_FALSE(observe_network(*make_rules(s), {}));
  EXPECT_FALSE(observe_network(*make_random_walk(s), {}));
  EXPECT_TRUE(observe_network(*make_immune_navigator(s), {}));
}

// --- through the real binary -----------------------------------------------------------------------------

using testing::CliTest;
using testing::read_file;
using testing::run_cli;

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream ss(line);
  for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
  return cells;
}

using NavigatorTrace = CliTest;

TEST_F(NavigatorTrace, WritesOneRowPerNetworkUpdateWithTheContractsColumns) {
  const auto trace = scratch_ / "trace.csv";
  const auto r = run_cli({"run", "--controller", "immune", "--robots", "2", "--max-minutes", "1", "--seed", "3",
                          "--trace", trace.string(), "--out", (scratch_ / "out").string()},
                         scratch_);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_FALSE(std::filesystem::exists(trace.string() + ".tmp"));
  std::ifstream f(trace);
  std::string header;
  std::getline(f, header);
  EXPECT_EQ(header,
            "time_s,robot,x_m,y_m,theta_rad,holding,obstacle,goal,winner,a1,a2,a3,a4,a5,a6,a7,a8,a9,a10,a11,a12");
  int rows = 0, per_robot[2] = {0, 0};
  for (std::string line; std::getline(f, line);) {
    const auto c = split(line);
    ASSERT_EQ(c.size(), 21u) << line;
    const int robot = std::stoi(c[1]);
    ASSERT_TRUE(robot == 0 || robot == 1);
    ++per_robot[robot];
    EXPECT_TRUE(c[5] == "0" || c[5] == "1");
    ASSERT_EQ(c[6].size(), 5u);
    EXPECT_EQ(c[6].find_first_not_of("01"), std::string::npos);
    const int goal = std::stoi(c[7]), winner = std::stoi(c[8]);
    EXPECT_GE(goal, 0);
    EXPECT_LE(goal, 5);
    EXPECT_GE(winner, 1);
    EXPECT_LE(winner, 12);
    for (int i = 9; i < 21; ++i) {
      const double a = std::stod(c[i]);
      EXPECT_GT(a, 0.0);
      EXPECT_LT(a, 1.0);
      std::size_t digits = 0;
      for (char ch : c[i]) digits += std::isdigit(static_cast<unsigned char>(ch)) != 0;
      EXPECT_GE(digits, 12u) << c[i];
    }
    ++rows;
  }
  // A minute is 600 decisions per robot (decision_period 0.1 s) at t = 0 .. 59.9 s, less those skipped
  // during Rule 2's back-ups (10 per drop).
  EXPECT_GT(per_robot[0], 400);
  EXPECT_LE(per_robot[0], 600);
  EXPECT_GT(per_robot[1], 400);
  EXPECT_LE(per_robot[1], 600);
  EXPECT_EQ(rows, per_robot[0] + per_robot[1]);
  // run.json echoes the network the immune navigator used.
  const std::string json = read_file(scratch_ / "out" / "run.json");
  EXPECT_NE(json.find("\"network\""), std::string::npos);
  EXPECT_NE(json.find("\"##1##\""), std::string::npos);
}

TEST_F(NavigatorTrace, WithAnotherControllerIsBadInput) {
  const auto trace = scratch_ / "trace.csv";
  for (const char* controller : {"rules", "random"}) {
    const auto r =
        run_cli({"run", "--controller", controller, "--max-minutes", "1", "--trace", trace.string()}, scratch_);
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find("--trace"), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty());
    EXPECT_FALSE(std::filesystem::exists(trace));
  }
}

TEST_F(NavigatorTrace, TheRunJsonOfOtherControllersHasNoNetwork) {
  const auto r = run_cli({"run", "--controller", "rules", "--max-minutes", "1", "--out", (scratch_ / "out").string()},
                         scratch_);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(read_file(scratch_ / "out" / "run.json").find("\"network\""), std::string::npos);
}

}  // namespace
}  // namespace stigmergy
