// Copies and saved state (what Python's Simulation.copy() and pickle stand on): a copied or a saved and
// restored world continues bit for bit as the original, for every controller and at awkward moments (in a
// back-up, mid-turn, holding a puck); corrupt bytes are refused as bad input, never a crash.
#include <cstring>
#include <string>

#include <gtest/gtest.h>

#include "png_pixels.hpp"
#include "stigmergy/archive.hpp"
#include "stigmergy/error.hpp"
#include "stigmergy/experiment.hpp"
#include "stigmergy/render.hpp"
#include "stigmergy/step.hpp"

namespace stigmergy {
namespace {

Scenario busy(const std::string& controller, int robots = 4) {
  Scenario s = paper_scenario();
  s.controller = controller;
  s.robots.count = robots;
  s.seed = 11;
  return s;
}

void advance(const Scenario& s, World& w, int steps) {
  for (int k = 0; k < steps; ++k) step(s, w);
}

// save_world writes every field, so equal bytes mean equal worlds.
void expect_same(const World& a, const World& b) { EXPECT_TRUE(save_world(a) == save_world(b)); }

class EveryController : public ::testing::TestWithParam<std::string> {};
INSTANTIATE_TEST_SUITE_P(Archive, EveryController, ::testing::Values("random", "rules", "immune"));

TEST_P(EveryController, ACopiedWorldContinuesIdentically) {
  const Scenario s = busy(GetParam());
  World w = make_world(s, 0);
  advance(s, w, 3001);  // between decisions
  World copy = w;
  EXPECT_NE(copy.controls[0].controller.get(), w.controls[0].controller.get());
  advance(s, w, 6000);
  advance(s, copy, 6000);
  expect_same(w, copy);
  EXPECT_GT(w.counters.pickups, 0);
}

TEST_P(EveryController, ARestoredWorldContinuesIdentically) {
  const Scenario s = busy(GetParam());
  World w = make_world(s, 0);
  bool saw_backup = false, saw_holding = false;
  // Save and restore at many moments, so that back-ups, turns and held pucks are among them.
  for (int round = 0; round < 40; ++round) {
    advance(s, w, 97);
    for (const Robot& r : w.robots) {
      saw_backup |= r.backup_steps_left > 0;
      saw_holding |= r.held_puck >= 0;
    }
    const std::string bytes = save_world(w);
    World back = restore_world(s, bytes);
    EXPECT_EQ(save_world(back), bytes);
    advance(s, back, 53);
    World again = w;
    advance(s, again, 53);
    expect_same(back, again);
  }
  EXPECT_TRUE(saw_holding);
  EXPECT_TRUE(saw_backup);
}

TEST(Archive, AWorldAtTimeZeroRestoresToTheSameRun) {
  const Scenario s = busy("immune", 2);
  const World w = make_world(s, 0);
  World back = restore_world(s, save_world(w));
  RunOptions o;
  o.max_minutes = 5;
  World fresh = make_world(s, 0);
  const RunResult a = run_world(s, fresh, o);
  const RunResult b = run_world(s, back, o);
  ASSERT_EQ(a.minutes.size(), b.minutes.size());
  for (std::size_t k = 0; k < a.minutes.size(); ++k) EXPECT_EQ(a.minutes[k].clusters, b.minutes[k].clusters);
  expect_same(fresh, back);
}

TEST(Archive, CorruptOrForeignBytesAreBadInputNeverACrash) {
  const Scenario s = busy("rules", 2);
  World w = make_world(s, 0);
  advance(s, w, 4321);
  const std::string bytes = save_world(w);
  for (std::size_t n = 0; n < bytes.size(); n += 97) {
    SCOPED_TRACE(n);
    EXPECT_THROW(restore_world(s, std::string_view(bytes).substr(0, n)), InputError);
  }
  EXPECT_THROW(restore_world(s, bytes + "x"), InputError);
  // Changed bytes: refused, or a different but valid world that steps on; never a crash, a hang or undefined
  // behaviour (the sanitizer build runs this with ASan and UBSan).
  Rng rng(3);
  int refused = 0, stepped = 0;
  for (int k = 0; k < 1500; ++k) {
    std::string bad = bytes;
    const std::size_t i = k < 500 ? static_cast<std::size_t>(k) * bytes.size() / 500 : rng.below(bytes.size());
    bad[i] = static_cast<char>(k % 2 ? bad[i] ^ (1 << (k % 8)) : static_cast<int>(rng.below(256)));
    try {
      World x = restore_world(s, bad);
      advance(s, x, 20);
      ++stepped;
    } catch (const InputError&) {
      ++refused;
    }
  }
  EXPECT_GT(refused, 0);
  EXPECT_GT(stepped, 0);
  Scenario other = s;
  other.robots.count = 3;
  EXPECT_THROW(restore_world(other, bytes), InputError);
  other = s;
  other.pucks.count = 20;
  EXPECT_THROW(restore_world(other, bytes), InputError);
  EXPECT_THROW(restore_world(s, save_scenario(s)), InputError);  // a scenario is not a world
  try {
    restore_world(s, "nonsense");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("saved world"), std::string::npos) << e.what();
  }
}

TEST(Archive, AScenarioRestoresEveryParameter) {
  Scenario s = busy("immune", 3);
  s.robots.initial_poses = {{0.2, 0.2, 0.5}, {0.5, 0.5, -1.0}, {0.7, 0.3, 3.0}};
  s.network.alpha = 1.75;
  s.network.antibodies.pop_back();
  s.behaviour.corner_escape = false;
  s.pucks.layout = PuckLayout::kRandom;
  s.source = "somewhere.toml";
  const std::string bytes = save_scenario(s);
  const Scenario back = restore_scenario(bytes);
  EXPECT_EQ(save_scenario(back), bytes);
  EXPECT_EQ(back.network.antibodies.size(), s.network.antibodies.size());
  EXPECT_EQ(back.robots.initial_poses[2].theta_rad, 3.0);
  EXPECT_EQ(back.source, "somewhere.toml");
  for (std::size_t n = 0; n < bytes.size(); n += 7) EXPECT_THROW(restore_scenario(bytes.substr(0, n)), InputError);
  std::string bad = bytes;
  std::memset(bad.data() + 12, 0xff, 8);  // the name's length
  EXPECT_THROW(restore_scenario(bad), InputError);
}

TEST(Archive, RngStateRoundTrips) {
  Rng a(42);
  for (int k = 0; k < 1000; ++k) a.uniform();
  Rng b(7);
  ASSERT_TRUE(b.set_state(a.state()));
  EXPECT_TRUE(a == b);
  for (int k = 0; k < 100; ++k) EXPECT_EQ(a.uniform(), b.uniform());
  const Rng before = b;
  EXPECT_FALSE(b.set_state("1 2 3"));
  EXPECT_FALSE(b.set_state(a.state() + " 5"));
  EXPECT_TRUE(b == before);
}

// run_world continues a stepped world: its records are those a whole run makes from the next minute on.
TEST(RunWorld, ContinuesAStartedRunWithTheSameRecords) {
  Scenario s = busy("immune", 2);
  s.measure.max_minutes = 12;
  const RunResult whole = run_experiment(s);
  World w = make_world(s, 0);
  advance(s, w, 6000 * 4 + 123);
  const RunResult rest = run_world(s, w);
  ASSERT_EQ(rest.minutes.front().minute, 5);
  ASSERT_EQ(rest.minutes.size() + 5, whole.minutes.size());
  for (std::size_t k = 0; k < rest.minutes.size(); ++k) {
    EXPECT_EQ(rest.minutes[k].minute, whole.minutes[k + 5].minute);
    EXPECT_EQ(rest.minutes[k].clusters, whole.minutes[k + 5].clusters);
    EXPECT_EQ(rest.minutes[k].largest_cluster, whole.minutes[k + 5].largest_cluster);
  }
  EXPECT_EQ(rest.steps, whole.steps);
  EXPECT_EQ(rest.counters.pickups, whole.counters.pickups);
  // A cap of its own, below the world's minute: one record, where it stands.
  RunOptions o;
  o.max_minutes = 3;
  const RunResult capped = run_world(s, w, o);
  ASSERT_EQ(capped.minutes.size(), 1u);
  EXPECT_EQ(capped.minutes[0].minute, 12);
}

TEST(RunMany, GivesEachRunAsAloneWhateverTheThreads) {
  std::vector<Scenario> scenarios;
  for (std::uint64_t seed : {1, 2, 3, 4, 5}) {
    Scenario s = busy(seed % 2 ? "rules" : "random", 2);
    s.seed = seed;
    s.measure.max_minutes = 3;
    scenarios.push_back(s);
  }
  for (int threads : {1, 3}) {
    ManyOptions o;
    o.threads = threads;
    const ManyResult many = run_many(scenarios, o);
    ASSERT_FALSE(many.stopped);
    ASSERT_EQ(many.runs.size(), scenarios.size());
    for (std::size_t k = 0; k < scenarios.size(); ++k) {
      const RunResult alone = run_experiment(scenarios[k]);
      EXPECT_EQ(many.runs[k].steps, alone.steps);
      EXPECT_EQ(many.runs[k].counters.pickups, alone.counters.pickups);
      EXPECT_EQ(many.runs[k].minutes.back().clusters, alone.minutes.back().clusters);
    }
  }
}

TEST(RunMany, StopsWhenThePollSaysSo) {
  std::vector<Scenario> scenarios(4, busy("random", 2));  // a day each: far longer than the poll
  ManyOptions o;
  o.threads = 2;
  o.poll_period_s = 0.01;
  int polls = 0;
  o.poll = [&] { return ++polls < 3; };
  const ManyResult many = run_many(scenarios, o);
  EXPECT_TRUE(many.stopped);
  EXPECT_TRUE(many.runs.empty());
  EXPECT_EQ(polls, 3);
}

// The pixels are the PNG's: the same drawing, decoded.
TEST(SnapshotPixels, AreThePixelsOfThePng) {
  const Scenario s = busy("immune", 2);
  World w = make_world(s, 0);
  advance(s, w, 2000);
  SnapshotStyle style;
  style.width_px = 300;
  const SnapshotPixels px = render_snapshot_pixels(s, w, 0, style);
  const std::string png = render_snapshot(s, w, 0, ImageFormat::kPng, style);
  const testing::Png decoded(png);
  ASSERT_TRUE(decoded.ok());
  ASSERT_EQ(decoded.width(), px.width);
  ASSERT_EQ(decoded.height(), px.height);
  ASSERT_EQ(px.rgba.size(), static_cast<std::size_t>(px.width * px.height * 4));
  int different = 0;
  for (int y = 0; y < px.height; ++y)
    for (int x = 0; x < px.width; ++x) {
      const Rgb c = decoded.at(x, y);
      const std::uint8_t* p = &px.rgba[(static_cast<std::size_t>(y) * px.width + x) * 4];
      different += p[0] != c.r || p[1] != c.g || p[2] != c.b || p[3] != 255;
    }
  EXPECT_EQ(different, 0);
}

}  // namespace
}  // namespace stigmergy
