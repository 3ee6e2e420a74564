// Robustness as a tested property (issue 22): the default model gathers when the discretisation is refined
// or coarsened, and when the unknowns that used to sit on cliffs under paper-v1 (the speed, the sector width)
// move 20% either way. Rules 1-5 and the immune navigator with 2 robots, 10 seeds each, capped at 240 minutes
// (data/experiments/robustness.toml runs the whole table; docs/sensitivity.md reads it): at least 9 of 10
// runs reach one cluster at every setting. Under paper-v1 (the point window) deciding twice as often stops
// all gathering: that is pinned too, as the mechanism the capture model removes (docs/model.md).
// Slow in Debug: the sanitizer run filters it out with -E Behaviour.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include "stigmergy/experiment.hpp"

namespace stigmergy {
namespace {

struct Change {
  const char* key;
  double value;
};

void PrintTo(const Change& c, std::ostream* os) { *os << c.key << " = " << c.value; }

int runs_that_gather(const Scenario& base, const char* controller, const Change& change) {
  int gathered = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    Scenario s = override_scenario(base, {{change.key, change.value}}, "robustness test");
    s.controller = controller;
    s.robots.count = 2;
    s.seed = seed;
    s.measure.max_minutes = 240;
    gathered += run_experiment(s).minutes_to_single_cluster.has_value();
  }
  return gathered;
}

class RobustnessBehaviour : public ::testing::TestWithParam<Change> {};

TEST_P(RobustnessBehaviour, RulesAndImmuneGatherInNineOfTenRuns) {
  for (const char* controller : {"rules", "immune"}) {
    const int gathered = runs_that_gather(paper_scenario(), controller, GetParam());
    std::cout << fmt::format("{} with {} = {}: {} of 10 runs reach one cluster within 240 minutes\n", controller,
                             GetParam().key, GetParam().value, gathered);
    EXPECT_GE(gathered, 9) << controller;
  }
}

INSTANTIATE_TEST_SUITE_P(Changes, RobustnessBehaviour,
                         ::testing::Values(Change{"motion.decision_period_s", 0.1},  // the defaults
                                           Change{"motion.decision_period_s", 0.05}, Change{"motion.decision_period_s", 0.2},
                                           Change{"motion.dt_s", 0.005}, Change{"robots.speed_mps", 0.04},
                                           Change{"robots.speed_mps", 0.06}, Change{"sensors.sector_width_deg", 36},
                                           Change{"sensors.sector_width_deg", 54}));

TEST(RobustnessBehaviourOfPaperV1, DecidingTwiceAsOftenStopsAllGathering) {
  Scenario v1 = paper_scenario();
  v1.gripper.capture = Capture::kWindow;
  EXPECT_EQ(runs_that_gather(v1, "rules", {"motion.decision_period_s", 0.05}), 0);
}

}  // namespace
}  // namespace stigmergy
