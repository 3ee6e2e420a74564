// Behaviour in the world (issue: controllers): Rules 1-5 and the immune navigator over 20 seeds with one
// and with two robots, to the default cap (1440 minutes). It reports the fraction of runs that reach one
// cluster and the median minutes, and the pick-ups over time (SPEC 9 warns of a stall), and asserts the
// issue's bar: at least 90% of runs reach one cluster within the cap. Under spec-original.toml (SPEC as first
// written) this fails: docs/model.md. Slow in Debug: the sanitizer run filters it out with -E Behaviour.
#include <algorithm>
#include <iostream>
#include <limits>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "stigmergy/experiment.hpp"

namespace stigmergy {
namespace {

struct Setting {
  const char* controller;
  int robots;
};

void PrintTo(const Setting& s, std::ostream* os) { *os << s.controller << " with " << s.robots << " robot(s)"; }

class ControllersBehaviour : public ::testing::TestWithParam<Setting> {};

TEST_P(ControllersBehaviour, TwentySeedsToTheDefaultCap) {
  constexpr int kSeeds = 20;
  const Setting setting = GetParam();
  std::vector<double> minutes;  // censored runs count as +infinity, so the median is honest
  int reached = 0;
  std::int64_t early = 0, middle = 0, late = 0;  // pick-ups in minutes 0-10, 10-60, 60-end
  for (int seed = 1; seed <= kSeeds; ++seed) {
    Scenario s = paper_scenario();
    s.controller = setting.controller;
    s.robots.count = setting.robots;
    s.seed = static_cast<std::uint64_t>(seed);
    std::vector<std::int64_t> pickups;
    RunOptions options;
    options.on_record = [&](const World& w, const MinuteRecord&) { pickups.push_back(w.counters.pickups); };
    const RunResult r = run_experiment(s, options);
    ASSERT_FALSE(r.minutes.empty());
    // Every drop follows a pick-up; at most one puck per robot is held at the end.
    EXPECT_GE(r.counters.pickups, r.counters.drops);
    EXPECT_LE(r.counters.pickups - r.counters.drops, setting.robots);
    const auto at = [&](std::size_t m) { return pickups[std::min(m, pickups.size() - 1)]; };
    early += at(10);
    middle += at(60) - at(10);
    late += pickups.back() - at(60);
    if (r.minutes_to_single_cluster) {
      ++reached;
      minutes.push_back(*r.minutes_to_single_cluster);
    } else {
      EXPECT_EQ(r.minutes.back().minute, s.measure.max_minutes);
      minutes.push_back(std::numeric_limits<double>::infinity());
    }
  }
  std::sort(minutes.begin(), minutes.end());
  const double median = 0.5 * (minutes[kSeeds / 2 - 1] + minutes[kSeeds / 2]);
  const std::string median_text = std::isfinite(median) ? fmt::format("{:g}", median) : "> 1440 (censored)";
  std::cout << fmt::format(
      "BEHAVIOUR controller={} robots={}: {}/{} reached one cluster within 1440 min ({:.0f}%); median minutes {}; "
      "pick-ups per run: {:.1f} in minutes 0-10, {:.1f} in 10-60, {:.1f} in 60-1440\n",
      setting.controller, setting.robots, reached, kSeeds, 100.0 * reached / kSeeds, median_text,
      static_cast<double>(early) / kSeeds, static_cast<double>(middle) / kSeeds, static_cast<double>(late) / kSeeds);
  RecordProperty("reached_one_cluster", reached);
  EXPECT_GE(reached * 10, kSeeds * 9) << "fewer than 90% of runs reached one cluster";
  RecordProperty("median_minutes", median_text);
}

INSTANTIATE_TEST_SUITE_P(Settings, ControllersBehaviour,
                         ::testing::Values(Setting{"rules", 1}, Setting{"rules", 2}, Setting{"immune", 1},
                                           Setting{"immune", 2}),
                         [](const ::testing::TestParamInfo<Setting>& row) {
                           return fmt::format("{}_{}robot{}", row.param.controller, row.param.robots,
                                              row.param.robots > 1 ? "s" : "");
                         });

}  // namespace
}  // namespace stigmergy
