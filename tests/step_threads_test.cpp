// Parallel stepping (issue 11; STYLE "Parallel stepping"): the whole state of a world stepped on 1 thread
// equals, field by field and bit for bit, that of the same world stepped on 2, 3 and 8 threads, for every
// controller, in crowded worlds where robots push each other and grab the same pucks. Run in process, so that
// ThreadSanitizer (`make tsan`) sees every thread of the team.
#include <cstring>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "stigmergy/controller.hpp"
#include "stigmergy/experiment.hpp"
#include "stigmergy/invariants.hpp"
#include "stigmergy/step.hpp"

namespace stigmergy {
namespace {

// Bit-for-bit equality of doubles (so that -0.0 and 0.0, or two NaNs, are told apart or not as stored).
bool same(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Every field of the state that step() reads or writes (the controllers' own state shows in the commands
// they leave and in their generators). The clearances are caches that let a stage skip a query whose answer
// is known: the one-pass stages (one chunk) and the split ones (several) leave different values in them
// after a push, and the same answers; `caches` compares them too, for two worlds stepped the same way.
void expect_same_world(const World& a, const World& b, const std::string& what, bool caches) {
  SCOPED_TRACE(what);
  ASSERT_EQ(a.step, b.step);
  ASSERT_TRUE(same(a.time_s, b.time_s));
  ASSERT_EQ(a.robots.size(), b.robots.size());
  for (std::size_t i = 0; i < a.robots.size(); ++i) {
    const Robot &r = a.robots[i], &q = b.robots[i];
    SCOPED_TRACE(::testing::Message() << "robot " << i);
    ASSERT_TRUE(same(r.x_m, q.x_m) && same(r.y_m, q.y_m) && same(r.theta_rad, q.theta_rad));
    ASSERT_TRUE(same(r.cos_theta, q.cos_theta) && same(r.sin_theta, q.sin_theta));
    ASSERT_TRUE(same(r.v_mps, q.v_mps) && same(r.omega_radps, q.omega_radps));
    ASSERT_EQ(r.held_puck, q.held_puck);
    ASSERT_EQ(r.backup_steps_left, q.backup_steps_left);
    ASSERT_EQ(r.backup_ended, q.backup_ended);
    if (caches) {
      const GripperClearance &g = r.gripper_clearance, &h = q.gripper_clearance;
      ASSERT_TRUE(same(g.x_m, h.x_m) && same(g.y_m, h.y_m) && same(g.scoop_slack2, h.scoop_slack2) &&
                  same(g.microswitch_slack2, h.microswitch_slack2) && g.puck_insertions == h.puck_insertions);
      const ContactClearance &c = r.contact_clearance, &d = q.contact_clearance;
      ASSERT_TRUE(same(c.x_m, d.x_m) && same(c.y_m, d.y_m) && same(c.slack_m, d.slack_m));
    }
    const Command &u = r.command, &v = q.command;
    ASSERT_EQ(u.motion, v.motion);
    ASSERT_TRUE(same(u.x0_m, v.x0_m) && same(u.y0_m, v.y0_m) && same(u.t0_s, v.t0_s) &&
                same(u.heading_rad, v.heading_rad) && same(u.cos_heading, v.cos_heading) &&
                same(u.sin_heading, v.sin_heading) && same(u.turn_rate_radps, v.turn_rate_radps) &&
                same(u.turn_left_rad, v.turn_left_rad) && u.drop_allowed == v.drop_allowed);
    ASSERT_TRUE(a.controls[i].rng == b.controls[i].rng);
    const Readings &e = a.controls[i].readings, &f = b.controls[i].readings;
    ASSERT_TRUE(same(e.time_s, f.time_s) && e.obstacle == f.obstacle && e.holding == f.holding &&
                e.backup_ended == f.backup_ended);
    for (int k = 0; k < kSectors; ++k) ASSERT_TRUE(same(e.concentration[k], f.concentration[k]));
  }
  ASSERT_EQ(a.puck_x.size(), b.puck_x.size());
  for (std::size_t p = 0; p < a.puck_x.size(); ++p)
    ASSERT_TRUE(same(a.puck_x[p], b.puck_x[p]) && same(a.puck_y[p], b.puck_y[p])) << "puck " << p;
  EXPECT_EQ(a.puck_holder, b.puck_holder);
  // The grids' lists, in order: they decide the order of later pushes and ties.
  EXPECT_EQ(a.puck_grid.head, b.puck_grid.head);
  EXPECT_EQ(a.puck_grid.next, b.puck_grid.next);
  EXPECT_EQ(a.puck_grid.insertions, b.puck_grid.insertions);
  EXPECT_EQ(a.robot_grid.head, b.robot_grid.head);
  EXPECT_EQ(a.robot_grid.next, b.robot_grid.next);
  EXPECT_EQ(a.puck_rows.slot_of, b.puck_rows.slot_of);
  EXPECT_EQ(a.puck_rows.cell_start, b.puck_rows.cell_start);
  EXPECT_EQ(a.counters.pickups, b.counters.pickups);
  EXPECT_EQ(a.counters.drops, b.counters.drops);
  EXPECT_EQ(a.counters.wall_contacts, b.counters.wall_contacts);
  EXPECT_EQ(a.counters.robot_contacts, b.counters.robot_contacts);
}

// A crowded scaled world: robots at `crowding` times the paper's density, so that they push each other
// often, and the pucks of the paper's density.
Scenario crowded(const std::string& controller, int robots, double crowding) {
  Scenario base = paper_scenario();
  base.controller = controller;
  Scenario s = scale_to_robots(base, robots);
  s.arena.width_m /= std::sqrt(crowding);
  s.arena.height_m /= std::sqrt(crowding);
  s.pucks.count = static_cast<int>(s.pucks.count / crowding);
  validate(s);
  return s;
}

TEST(StepThreads, ChunksCoverEveryRobotOnce) {
  for (int count : {0, 1, 7, 256, 1000})
    for (int chunks : {1, 2, 3, 8}) {
      int next = 0;
      for (int k = 0; k < chunks; ++k) {
        const auto [begin, end] = StepThreads::chunk_range(count, chunks, k);
        EXPECT_EQ(begin, next);
        EXPECT_LE(begin, end);
        next = end;
      }
      EXPECT_EQ(next, count);
    }
}

TEST(StepThreads, RunCallsEveryChunkOnceOnItsOwnThread) {
  StepThreads threads(4);
  std::vector<int> hits(1000, 0);
  struct Context {
    std::vector<int>* hits;
  } context{&hits};
  threads.run(1000, 1, [](void* c, int, int begin, int end) {
    for (int i = begin; i < end; ++i) ++(*static_cast<Context*>(c)->hits)[i];
  }, &context);
  for (int h : hits) EXPECT_EQ(h, 1);
  // Below the minimum per chunk, one chunk: the calling thread alone.
  int chunks_seen = 0;
  threads.run(10, 100, [](void* c, int chunk, int, int) { *static_cast<int*>(c) += chunk + 1; }, &chunks_seen);
  EXPECT_EQ(chunks_seen, 1);
}

// The same world stepped on 1 and on each of `team_sizes` threads, compared after every `every` steps; returns
// the one-thread world's counters.
// The world stepped on one thread (the one-pass stages) against the same world on each team (the split
// stages from two chunks of robots on); the teams against each other with their caches too.
Counters expect_same_for_any_threads(const Scenario& s, int steps, int every, const std::vector<int>& team_sizes) {
  World one = make_world(s, 4);
  std::vector<World> many;
  std::vector<std::unique_ptr<StepThreads>> teams;
  for (int t : team_sizes) {
    many.push_back(make_world(s, 4));
    teams.push_back(std::make_unique<StepThreads>(t));
  }
  StepThreads single(1);
  for (int k = 1; k <= steps; ++k) {
    step(s, one, single);
    for (std::size_t m = 0; m < many.size(); ++m) step(s, many[m], *teams[m]);
    if (k % every == 0 || k == steps)
      for (std::size_t m = 0; m < many.size(); ++m) {
        const std::string at = " threads at step " + std::to_string(k);
        expect_same_world(one, many[m], s.controller + " with 1 and " + std::to_string(teams[m]->size()) + at, false);
        if (m > 0)
          expect_same_world(many[0], many[m], s.controller + " with " + std::to_string(teams[0]->size()) + " and " +
                                                  std::to_string(teams[m]->size()) + at, true);
        if (::testing::Test::HasFatalFailure()) return one.counters;
      }
  }
  EXPECT_EQ(check_invariants(s, one), "");
  EXPECT_GT(one.counters.pickups, 0);
  return one.counters;
}

TEST(StepThreads, WholeStateIsTheSameOnOneTwoAndEightThreadsInACrowd) {
  // 520 robots (two chunks: the split stages) at 24 times the paper's density: pushes in most steps,
  // several robots at one puck.
  for (const std::string& controller : controller_names()) {
    const Scenario s = crowded(controller, 520, 24.0);
    const Counters c = expect_same_for_any_threads(s, 240, 40, {2, 8});
    if (::testing::Test::HasFatalFailure()) return;
    EXPECT_GT(c.robot_contacts, 0) << controller << ": the test must make robots push each other";
  }
}

TEST(StepThreads, TwoThousandRobotsAreTheSameOnOneAndManyThreads) {
  for (const std::string& controller : {std::string("rules"), std::string("immune")}) {
    Scenario base = paper_scenario();
    base.controller = controller;
    expect_same_for_any_threads(scale_to_robots(base, 2000), 40, 20, {2, 8});
    if (::testing::Test::HasFatalFailure()) return;
  }
}

}  // namespace
}  // namespace stigmergy
