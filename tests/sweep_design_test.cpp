// The designs of experiment files against hand-worked cases: a grid's size and order, one-at-a-time's points,
// Morris's trajectories (every step moves exactly one factor by the grid's delta; the same seed, the same
// design), the elementary-effects statistics on known functions, the seed rules, and paper.toml.
#include <cmath>
#include <filesystem>
#include <map>
#include <set>

#include <gtest/gtest.h>

#include "experiment/morris.hpp"
#include "stigmergy/error.hpp"
#include "stigmergy/reproduce.hpp"
#include "stigmergy/sweep.hpp"

namespace stigmergy {
namespace {

Experiment parse(const std::string& text) { return parse_experiment(text, "e.toml"); }

std::string show(const DesignPoint& p) {
  std::string out;
  for (const KeyValue& v : p.values) {
    if (!out.empty()) out += ' ';
    out += to_string(v);
  }
  return out;
}

// Every point of the design, shown, in order.
std::vector<std::string> shown(const Design& d) {
  std::vector<std::string> out;
  for (const DesignPoint& p : d.points) out.push_back(show(p));
  return out;
}

TEST(SweepDesign, GridIsTheFullFactorialWithTheLastFactorFastest) {
  const Experiment e = parse(
      "[[factor]]\nkey = \"controller\"\nvalues = [\"rules\", \"immune\"]\n"
      "[[factor]]\nkey = \"robots.count\"\nvalues = [1, 2, 4]\n");
  const Design d = make_design(e);
  ASSERT_EQ(d.points.size(), 6u);
  const char* expected[] = {"rules 1", "rules 2", "rules 4", "immune 1", "immune 2", "immune 4"};
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_EQ(show(d.points[i]), expected[i]);
    EXPECT_EQ(d.points[i].index, static_cast<int>(i));
  }
}

TEST(SweepDesign, ARangeGivesItsLevelsAsWritten) {
  const Experiment e = parse(
      "[[factor]]\nkey = \"robots.speed_mps\"\nrange = { from = 0.03, to = 0.09, levels = 4 }\n"
      "[[factor]]\nkey = \"behaviour.backup_s\"\nrange = { from = 0.5, to = 2.0, levels = 3, scale = \"log\" }\n"
      "[[factor]]\nkey = \"robots.count\"\nrange = { from = 1, to = 8, levels = 4 }\n");
  EXPECT_EQ(e.factors[0].values, (std::vector<KeyValue>{0.03, 0.05, 0.07, 0.09}));
  EXPECT_EQ(e.factors[1].values, (std::vector<KeyValue>{0.5, 1.0, 2.0}));  // geometric: 0.5 * 2^k
  // A whole-number key rounds its levels: 1, 3.33, 5.67, 8.
  EXPECT_EQ(e.factors[2].values, (std::vector<KeyValue>{std::int64_t{1}, std::int64_t{3}, std::int64_t{6}, std::int64_t{8}}));
  EXPECT_TRUE(e.factors[2].integer);
  EXPECT_EQ(make_design(e).points.size(), 4u * 3u * 4u);
}

TEST(SweepDesign, OneAtATimeVariesEachFactorWithTheOthersAtTheScenariosValue) {
  const Experiment e = parse(
      "design = \"one-at-a-time\"\n"
      "[[factor]]\nkey = \"robots.count\"\nvalues = [1, 2, 4]\n"
      "[[factor]]\nkey = \"robots.speed_mps\"\nvalues = [0.03, 0.07]\n");
  const Design d = make_design(e);
  // The base point (the scenario's 2 robots at 0.05 m/s), then robots 1 and 4 (2 is the base), then the speeds.
  ASSERT_EQ(d.points.size(), 5u);
  EXPECT_EQ(shown(d), (std::vector<std::string>{"2 0.05", "1 0.05", "4 0.05", "2 0.03", "2 0.07"}));
  EXPECT_EQ(d.points[0].varied, -1);
  EXPECT_EQ(d.points[1].varied, 0);
  EXPECT_EQ(d.points[4].varied, 1);
}

TEST(SweepDesign, ACrossedFactorRepeatsTheOneAtATimeDesignAtEachOfItsValues) {
  const Experiment e = parse(
      "design = \"one-at-a-time\"\n"
      "[[factor]]\nkey = \"controller\"\nvalues = [\"immune\", \"rules\"]\ncross = true\n"
      "[[factor]]\nkey = \"robots.count\"\nvalues = [1, 2, 4]\n");
  const Design d = make_design(e);
  // Per controller: its base point (the scenario's 2 robots), then robots 1 and 4; the controller never varies
  // alone.
  ASSERT_EQ(d.points.size(), 6u);
  EXPECT_EQ(shown(d),
            (std::vector<std::string>{"immune 2", "immune 1", "immune 4", "rules 2", "rules 1", "rules 4"}));
  EXPECT_EQ(d.points[0].varied, -1);
  EXPECT_EQ(d.points[2].varied, 1);
  EXPECT_EQ(d.points[3].varied, -1);
}

constexpr const char* kMorris =
    "design = \"morris\"\nseed = 7\n[morris]\ntrajectories = 6\nlevels = 4\n"
    "[[factor]]\nkey = \"controller\"\nvalues = [\"rules\", \"immune\"]\ncross = true\n"
    "[[factor]]\nkey = \"robots.speed_mps\"\nrange = { from = 0.03, to = 0.09 }\n"
    "[[factor]]\nkey = \"network.alpha\"\nrange = { from = 1.0, to = 3.0 }\n"
    "[[factor]]\nkey = \"behaviour.backup_s\"\nrange = { from = 0.5, to = 2.0 }\n";

TEST(SweepDesign, EveryMorrisStepMovesExactlyOneFactorByDelta) {
  const Experiment e = parse(kMorris);
  const Design d = make_design(e);
  const int k = 3, r = 6, strata = 2;
  ASSERT_EQ(d.points.size(), static_cast<std::size_t>(strata * r * (k + 1)));
  EXPECT_DOUBLE_EQ(d.morris_delta, 4.0 / 6.0);  // p / (2 (p - 1)), Morris 1991
  for (std::size_t i = 0; i < d.points.size(); ++i) {
    const DesignPoint& p = d.points[i];
    for (int f = 1; f <= k; ++f) {
      const double u = p.unit[f] * 3.0;  // on the 4-level grid {0, 1/3, 2/3, 1}
      EXPECT_EQ(u, std::round(u)) << i;
    }
    if (p.varied < 0) continue;
    const DesignPoint& before = d.points[i - 1];
    ASSERT_EQ(before.trajectory, p.trajectory);
    int moved = 0;
    for (int f = 0; f <= k; ++f) {
      if (p.values[f] == before.values[f]) continue;
      ++moved;
      EXPECT_EQ(f, p.varied);
      EXPECT_NEAR(std::abs(p.unit[f] - before.unit[f]), d.morris_delta, 1e-15);
    }
    EXPECT_EQ(moved, 1) << "point " << i;
  }
  // Each trajectory moves every screened factor once; the strata repeat the same trajectories.
  std::map<std::pair<int, int>, std::multiset<int>> moves;
  for (const DesignPoint& p : d.points)
    if (p.varied >= 0) moves[{p.stratum, p.trajectory}].insert(p.varied);
  for (const auto& [key, m] : moves) EXPECT_EQ(m, (std::multiset<int>{1, 2, 3}));
  for (std::size_t i = 0; i < d.points.size() / 2; ++i) {
    EXPECT_EQ(d.points[i].unit, d.points[i + d.points.size() / 2].unit);
    EXPECT_EQ(to_string(d.points[i].values[0]), "rules");
    EXPECT_EQ(to_string(d.points[i + d.points.size() / 2].values[0]), "immune");
  }
}

TEST(SweepDesign, TheSameSeedGivesTheSameMorrisDesignAndAnotherSeedAnother) {
  const Design a = make_design(parse(kMorris)), b = make_design(parse(kMorris));
  std::string other_text = kMorris;
  other_text.replace(other_text.find("seed = 7"), 8, "seed = 8");
  const Design c = make_design(parse(other_text));
  std::size_t same = 0;
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    EXPECT_EQ(a.points[i].values, b.points[i].values);
    same += a.points[i].values == c.points[i].values ? 1 : 0;
  }
  EXPECT_LT(same, a.points.size());
}

TEST(SweepDesign, ElementaryEffectsStatisticsByHand) {
  Rng rng(1);
  const std::vector<double> effects{1.0, -3.0, 2.0};
  const ElementaryEffects ee = elementary_effects(effects, 1000, rng);
  EXPECT_EQ(ee.r, 3);
  EXPECT_DOUBLE_EQ(ee.mu, 0.0);
  EXPECT_DOUBLE_EQ(ee.mu_star, 2.0);
  EXPECT_DOUBLE_EQ(ee.sigma, std::sqrt(7.0));  // ((1)^2 + (-3)^2 + 2^2) / (3 - 1)
  EXPECT_LE(ee.mu_star_lo, ee.mu_star);
  EXPECT_GE(ee.mu_star_hi, ee.mu_star);
  EXPECT_GE(ee.mu_star_lo, 1.0);  // a resample's mean of |1|, |3|, |2| lies in [1, 3]
  EXPECT_LE(ee.mu_star_hi, 3.0);
}

// A known function of the unit coordinates fed through the same code as the sweep's metrics:
// y = 3 u1 - 2 u2 + 5 u3^2. Linear terms give their coefficient exactly at every step (mu* = |a|, sigma = 0);
// the square gives 5 (2 u + delta) on the way up, so its sigma is not 0; a factor y ignores gives 0.
TEST(SweepDesign, MorrisEffectsOfAKnownFunction) {
  Experiment e = parse(kMorris);
  const Design d = make_design(e);
  std::vector<double> y(d.points.size());
  for (const DesignPoint& p : d.points) y[p.index] = 3.0 * p.unit[1] - 2.0 * p.unit[2];
  std::vector<const DesignPoint*> stratum;
  for (const DesignPoint& p : d.points)
    if (p.stratum == 0) stratum.push_back(&p);
  Rng rng(3);
  const ElementaryEffects a1 = elementary_effects(morris_effects(d, stratum, 1, y), 100, rng);
  const ElementaryEffects a2 = elementary_effects(morris_effects(d, stratum, 2, y), 100, rng);
  const ElementaryEffects a3 = elementary_effects(morris_effects(d, stratum, 3, y), 100, rng);
  EXPECT_EQ(a1.r, 6);
  EXPECT_NEAR(a1.mu, 3.0, 1e-12);
  EXPECT_NEAR(a1.mu_star, 3.0, 1e-12);
  EXPECT_NEAR(a1.sigma, 0.0, 1e-12);
  EXPECT_NEAR(a2.mu, -2.0, 1e-12);
  EXPECT_NEAR(a2.mu_star, 2.0, 1e-12);
  EXPECT_EQ(a3.mu_star, 0.0);  // not read: exactly zero
  EXPECT_EQ(a3.sigma, 0.0);
  for (const DesignPoint& p : d.points) y[p.index] = 5.0 * p.unit[3] * p.unit[3];
  const std::vector<double> effects = morris_effects(d, stratum, 3, y);
  for (std::size_t t = 0; t < effects.size(); ++t) {
    // (5 (b + delta)^2 - 5 b^2) / delta = 5 (2 b + delta) for a base b in {0, 1/3}: 10/3 or 20/3.
    EXPECT_TRUE(std::abs(effects[t] - 10.0 / 3.0) < 1e-12 || std::abs(effects[t] - 20.0 / 3.0) < 1e-12) << effects[t];
  }
}

TEST(SweepDesign, CommonRandomNumbersGiveReplicateTheSameSeedAtEveryPoint) {
  const Experiment e = parse("seed = 4\n[[factor]]\nkey = \"robots.count\"\nvalues = [1, 2]\n");
  const Design d = make_design(e);
  const Scenario a = point_scenario(e, d.points[0]), b = point_scenario(e, d.points[1]);
  EXPECT_EQ(a.robots.count, 1);
  EXPECT_EQ(b.robots.count, 2);
  for (int r = 0; r < 5; ++r) EXPECT_EQ(run_seed(e, a, r), run_seed(e, b, r));
  EXPECT_NE(run_seed(e, a, 0), run_seed(e, a, 1));
}

TEST(SweepDesign, TheReproduceSeedRuleIsReproducesOwn) {
  const Experiment e = paper_experiment();
  const Design d = make_design(e);
  for (const DesignPoint& p : d.points) {
    const Scenario s = point_scenario(e, p);
    EXPECT_EQ(run_seed(e, s, 3), reproduce_seed(e.scenario.seed, s.controller, s.robots.count, 3));
  }
}

TEST(SweepDesign, PaperTomlIsWhatReproduceRuns) {
  const Experiment file = load_experiment(std::string(STIGMERGY_DATA_DIR) + "/experiments/paper.toml");
  const Experiment built_in = paper_experiment();
  EXPECT_EQ(experiment_fingerprint(file), experiment_fingerprint(built_in));
  EXPECT_EQ(built_in.replicates, kReproduceDefaultRuns);
  EXPECT_EQ(built_in.report, ReportKind::kReproduce);
  EXPECT_EQ(built_in.seed_rule, SeedRule::kReproduce);
  const Design d = make_design(built_in);
  const std::vector<ReproduceSetting> settings = reproduce_design();
  ASSERT_EQ(d.points.size(), settings.size());
  for (std::size_t i = 0; i < settings.size(); ++i) {
    const Scenario s = point_scenario(built_in, d.points[i]);
    EXPECT_EQ(s.controller, settings[i].controller);
    EXPECT_EQ(s.robots.count, settings[i].robots);
  }
}

TEST(SweepDesign, ScenarioValuesAsAFileWritesThem) {
  const Scenario s = paper_scenario();
  EXPECT_EQ(scenario_value(s, "robots.speed_mps"), KeyValue{0.05});
  EXPECT_EQ(scenario_value(s, "robots.count"), KeyValue{std::int64_t{2}});
  EXPECT_EQ(scenario_value(s, "behaviour.corner_escape"), KeyValue{true});
  EXPECT_EQ(scenario_value(s, "pucks.layout"), KeyValue{std::string("grid")});
  EXPECT_EQ(scenario_value(s, "controller"), KeyValue{std::string("random")});
  EXPECT_EQ(scenario_value(s, "motion.gains"), KeyValue{std::string("critical")});
  EXPECT_EQ(scenario_value(s, "network.alpha"), KeyValue{2.0});
  EXPECT_EQ(scenario_value(s, "network.sub_iterations"), KeyValue{std::int64_t{20}});
  EXPECT_EQ(scenario_value(s, "network.natural_death_scale"), KeyValue{1.0});
}

TEST(SweepDesign, EveryShippedExperimentFileLoads) {
  for (const auto& entry : std::filesystem::directory_iterator(std::string(STIGMERGY_DATA_DIR) + "/experiments")) {
    if (entry.path().extension() != ".toml") continue;
    SCOPED_TRACE(entry.path().string());
    const Experiment e = load_experiment(entry.path().string());
    EXPECT_FALSE(make_design(e).points.empty());
  }
}

}  // namespace
}  // namespace stigmergy
