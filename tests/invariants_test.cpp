// Invariants over many seeded runs, for every registered controller (a new controller is covered as soon as
// it is registered): pucks are conserved, each has at most one holder and the records agree, robots stay
// inside the arena and apart, and every coordinate stays finite.
#include <cctype>
#include <cmath>
#include <string>
#include <tuple>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "stigmergy/controller.hpp"
#include "stigmergy/invariants.hpp"
#include "stigmergy/step.hpp"

namespace stigmergy {
namespace {

constexpr std::uint64_t kSeeds = 100;
constexpr int kSteps = 10000;  // 100 s each: many scoops, drops, back-ups and wall turns
constexpr double kSeparationSlack = 1e-9;

// The first violated invariant, or "" when all hold.
std::string violation(const Scenario& s, const World& w) {
  const int n = s.pucks.count;
  const int m = static_cast<int>(w.robots.size());
  const double R = s.robots.radius_m, W = s.arena.width_m, H = s.arena.height_m;
  if (static_cast<int>(w.puck_x.size()) != n || static_cast<int>(w.puck_y.size()) != n ||
      static_cast<int>(w.puck_holder.size()) != n)
    return "puck arrays changed size";
  int floor_in_grid = 0;
  for (int c = 0; c < static_cast<int>(w.puck_grid.head.size()); ++c)
    for (int p = w.puck_grid.head[c]; p >= 0; p = w.puck_grid.next[p]) {
      if (++floor_in_grid > n) return "puck grid has a cycle";
      if (w.puck_holder[p] != kFloor) return fmt::format("held puck {} is in the floor grid", p);
    }
  int on_floor = 0;
  for (int p = 0; p < n; ++p) {
    if (!std::isfinite(w.puck_x[p]) || !std::isfinite(w.puck_y[p])) return fmt::format("puck {} not finite", p);
    if (w.puck_x[p] < 0.0 || w.puck_x[p] > W || w.puck_y[p] < 0.0 || w.puck_y[p] > H)
      return fmt::format("puck {} outside the arena at ({}, {})", p, w.puck_x[p], w.puck_y[p]);
    const int h = w.puck_holder[p];
    if (h == kFloor) {
      ++on_floor;
      if (w.puck_grid.cell_of[p] < 0) return fmt::format("floor puck {} missing from the grid", p);
    } else if (h < 0 || h >= m || w.robots[h].held_puck != p) {
      return fmt::format("puck {} says holder {}, which does not hold it", p, h);
    }
  }
  if (on_floor != floor_in_grid) return fmt::format("{} floor pucks but {} in the grid", on_floor, floor_in_grid);
  int held = 0;
  for (int i = 0; i < m; ++i) {
    const Robot& a = w.robots[i];
    if (!std::isfinite(a.x_m) || !std::isfinite(a.y_m) || !std::isfinite(a.theta_rad) ||
        !std::isfinite(a.cos_theta) || !std::isfinite(a.sin_theta) || !std::isfinite(a.v_mps) ||
        !std::isfinite(a.omega_radps))
      return fmt::format("robot {} not finite", i);
    if (a.x_m < R || a.x_m > W - R || a.y_m < R || a.y_m > H - R)
      return fmt::format("robot {} outside [R, W - R] at ({}, {})", i, a.x_m, a.y_m);
    if (a.held_puck >= 0) {
      ++held;
      if (a.held_puck >= n || w.puck_holder[a.held_puck] != i)
        return fmt::format("robot {} says it holds puck {}, whose holder is another", i, a.held_puck);
    }
    for (int j = 0; j < i; ++j) {
      const double d = std::hypot(a.x_m - w.robots[j].x_m, a.y_m - w.robots[j].y_m);
      if (d < 2 * R - kSeparationSlack) return fmt::format("robots {} and {} are {} m apart, below 2 R", j, i, d);
    }
  }
  if (on_floor + held != n) return fmt::format("{} on the floor + {} held != {} pucks", on_floor, held, n);
  return "";
}

using Param = std::tuple<std::string, int>;  // controller, robots

class Invariants : public ::testing::TestWithParam<Param> {};

TEST_P(Invariants, HoldAtEveryStepOfManySeededRuns) {
  const auto& [controller, robots] = GetParam();
  std::int64_t pickups = 0;
  for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
    Scenario s = paper_scenario();
    s.controller = controller;
    s.robots.count = robots;
    s.seed = seed;
    // Every fourth seed starts from a random puck layout, for piles and starts the grid never makes.
    if (seed % 4 == 0) s.pucks.layout = PuckLayout::kRandom;
    World w = make_world(s, 0);
    ASSERT_EQ(violation(s, w), "") << "seed " << seed << " at the start";
    for (int k = 0; k < kSteps; ++k) {
      step(s, w);
      const std::string v = violation(s, w);
      ASSERT_EQ(v, "") << "seed " << seed << " after step " << k + 1;
    }
    // The library's own run-time check (--check-invariants) must agree: no false alarm on a sound world.
    EXPECT_EQ(check_invariants(s, w), "") << "seed " << seed;
    pickups += w.counters.pickups;
  }
  // The runs must have exercised the gripper, or conservation was never at stake.
  EXPECT_GT(pickups, static_cast<std::int64_t>(kSeeds));
}

std::vector<Param> params() {
  std::vector<Param> out;
  for (const std::string& name : controller_names())
    for (int robots : {1, 2}) out.emplace_back(name, robots);
  return out;
}

INSTANTIATE_TEST_SUITE_P(EveryController, Invariants, ::testing::ValuesIn(params()),
                         [](const ::testing::TestParamInfo<Param>& p) {
                           std::string name = std::get<0>(p.param);
                           for (char& c : name)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';  // test names allow no '-'
                           return name + "_" + std::to_string(std::get<1>(p.param)) + "robots";
                         });

}  // namespace
}  // namespace stigmergy
