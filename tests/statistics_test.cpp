// Unit tests of the survival statistics against cases worked by hand (the working is in the comments).
#include "stigmergy/statistics.hpp"

#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

namespace {

using stigmergy::Observation;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kTol = 1e-9;

// Times 1, 2+, 3, 4, 5+ ("+": censored). By hand (Klein and Moeschberger 4.2):
//   t=1: n=5, d=1: S = 4/5 = 0.8,            G = 1/(5*4) = 0.05,                Var = 0.64 * 0.05 = 0.032
//   t=2: censored, 3 left at risk
//   t=3: n=3, d=1: S = 0.8 * 2/3 = 0.53333,  G = 0.05 + 1/(3*2) = 0.216667,     Var = 0.284444 * 0.216667 = 0.0616296
//   t=4: n=2, d=1: S = 0.53333 / 2 = 0.26667, G = 0.216667 + 1/(2*1) = 0.716667, Var = 0.0509630
//   t=5: censored.
// Median: S(3) = 0.533 > 0.5, S(4) = 0.267 <= 0.5, so 4.
const std::vector<Observation> kSmall{{1, true}, {2, false}, {3, true}, {4, true}, {5, false}};

TEST(Statistics, KaplanMeierOnASmallCensoredSet) {
  const stigmergy::KaplanMeier km = stigmergy::kaplan_meier(kSmall);
  ASSERT_EQ(km.steps.size(), 3u);
  EXPECT_EQ(km.steps[0].time, 1.0);
  EXPECT_EQ(km.steps[0].at_risk, 5);
  EXPECT_EQ(km.steps[1].at_risk, 3);
  EXPECT_EQ(km.steps[2].at_risk, 2);
  EXPECT_NEAR(km.steps[0].survival, 0.8, kTol);
  EXPECT_NEAR(km.steps[1].survival, 8.0 / 15.0, kTol);
  EXPECT_NEAR(km.steps[2].survival, 4.0 / 15.0, kTol);
  EXPECT_NEAR(km.survival_at(2.5), 0.8, kTol);
  EXPECT_NEAR(km.survival_at(0.5), 1.0, kTol);
  EXPECT_EQ(km.last_time, 5.0);
  ASSERT_TRUE(stigmergy::km_median(km));
  EXPECT_EQ(*stigmergy::km_median(km), 4.0);
}

TEST(Statistics, GreenwoodVariance) {
  const stigmergy::KaplanMeier km = stigmergy::kaplan_meier(kSmall);
  EXPECT_NEAR(km.steps[0].greenwood_sum, 0.05, kTol);
  EXPECT_NEAR(km.steps[1].greenwood_sum, 0.05 + 1.0 / 6.0, kTol);
  EXPECT_NEAR(km.steps[2].greenwood_sum, 0.05 + 1.0 / 6.0 + 0.5, kTol);
  EXPECT_NEAR(km.steps[0].variance(), 0.032, kTol);
  EXPECT_NEAR(km.steps[1].variance(), 0.0616296296296, 1e-12);
  EXPECT_NEAR(km.steps[2].variance(), 0.0509629629630, 1e-12);
}

// Log-log bands S^exp(+-1.96 sigma), sigma = sqrt(G) / |ln S|, from the numbers above:
//   t=1: sigma = 0.22361 / 0.22314 = 1.00209: lower 0.8^7.1286 = 0.2038 (<= 0.5: the low limit is 1),
//        upper 0.8^(1/7.1286) = 0.9692
//   t=3: upper 0.8631; t=4: upper 0.6861: the upper band never reaches 0.5, so the high limit is open.
TEST(Statistics, MedianIntervalByBrookmeyerCrowleyLogLog) {
  const stigmergy::Interval ci = stigmergy::km_median_ci(stigmergy::kaplan_meier(kSmall));
  ASSERT_TRUE(ci.low);
  EXPECT_EQ(*ci.low, 1.0);
  EXPECT_FALSE(ci.high);

  // Forty runs, one event a minute: S(t) = 1 - t/40, median 20; the interval closes on both sides, around it.
  std::vector<Observation> many;
  for (int t = 1; t <= 40; ++t) many.push_back({static_cast<double>(t), true});
  const stigmergy::KaplanMeier km = stigmergy::kaplan_meier(many);
  EXPECT_EQ(*stigmergy::km_median(km), 20.0);
  const stigmergy::Interval wide = stigmergy::km_median_ci(km);
  ASSERT_TRUE(wide.low && wide.high);
  EXPECT_LT(*wide.low, 20.0);
  EXPECT_GT(*wide.high, 20.0);
  EXPECT_GE(*wide.low, 12.0);
  EXPECT_LE(*wide.high, 28.0);
}

TEST(Statistics, MedianAtExactlyOneHalfAndNotReached) {
  // Events at 1, 2, 3, 4: S(2) = 3/4 * 2/3 = 1/2 exactly, and the median is the first time S <= 1/2.
  const std::vector<Observation> four{{1, true}, {2, true}, {3, true}, {4, true}};
  EXPECT_EQ(*stigmergy::km_median(stigmergy::kaplan_meier(four)), 2.0);
  // One event in four, the rest censored at the cap: S = 3/4 to the end, median not reached.
  const std::vector<Observation> censored{{10, true}, {100, false}, {100, false}, {100, false}};
  EXPECT_FALSE(stigmergy::km_median(stigmergy::kaplan_meier(censored)));
}

// RMST of kSmall up to tau = 5: 1 * 1 + 0.8 * 2 + 0.53333 * 1 + 0.26667 * 1 = 3.4.
// A_1 = 1.6 + 0.53333 + 0.26667 = 2.4, A_3 = 0.8, A_4 = 0.26667;
// Var = 2.4^2 / (5*4) + 0.8^2 / (3*2) + 0.26667^2 / (2*1) = 0.288 + 0.106667 + 0.035556 = 0.430222.
TEST(Statistics, RestrictedMeanAndItsVariance) {
  const stigmergy::RestrictedMean r = stigmergy::restricted_mean(stigmergy::kaplan_meier(kSmall), 5.0);
  EXPECT_NEAR(r.mean, 3.4, kTol);
  EXPECT_NEAR(r.variance, 0.430222222222, 1e-11);
  EXPECT_NEAR(r.ci_low, 3.4 - 1.959963984540054 * std::sqrt(0.430222222222), 1e-9);
  EXPECT_NEAR(r.ci_high, std::min(5.0, 3.4 + 1.959963984540054 * std::sqrt(0.430222222222)), 1e-9);
  // Everything censored at the cap: the mean is the cap, with no spread.
  const std::vector<Observation> all_capped{{60, false}, {60, false}};
  const stigmergy::RestrictedMean c = stigmergy::restricted_mean(stigmergy::kaplan_meier(all_capped), 60.0);
  EXPECT_EQ(c.mean, 60.0);
  EXPECT_EQ(c.variance, 0.0);
}

// A = {2, 4}, B = {1, 3+, 5}:
//   t=1 (B): n_a=2, n=5, d=1: E_a = 0.4,  V = 1 * 0.4 * 0.6 * 4/4 = 0.24
//   t=2 (A): n_a=2, n=4, d=1: E_a = 0.5,  V = 0.25
//   t=3: B censored
//   t=4 (A): n_a=1, n=2, d=1: E_a = 0.5,  V = 0.25
//   t=5 (B): n_a=0: E_a = 0, V = 0
// O_a = 2, E_a = 1.4, V = 0.74: chi2 = 0.6^2 / 0.74 = 0.486486, p = erfc(sqrt(chi2 / 2)) = 0.485499.
TEST(Statistics, LogRankTwoGroups) {
  const std::vector<Observation> a{{2, true}, {4, true}};
  const std::vector<Observation> b{{1, true}, {3, false}, {5, true}};
  const stigmergy::LogRank r = stigmergy::log_rank(a, b);
  EXPECT_NEAR(r.observed_a, 2.0, kTol);
  EXPECT_NEAR(r.expected_a, 1.4, kTol);
  EXPECT_NEAR(r.variance, 0.74, kTol);
  EXPECT_NEAR(r.chi2, 0.36 / 0.74, kTol);
  EXPECT_NEAR(r.p, 0.48549880264428236, 1e-9);
}

// Tied events: A = {1, 1, 2}, B = {1, 3}:
//   t=1: n_a=3, n=5, d=3 (2 in A): E_a = 1.8, V = 3 * 0.6 * 0.4 * (5-3)/(5-1) = 0.36
//   t=2: n_a=1, n=2, d=1: E_a = 0.5, V = 0.25;  t=3: n_a = 0.
// O_a = 3, E_a = 2.3, V = 0.61: chi2 = 0.49 / 0.61 = 0.803279, p = 0.370115.
TEST(Statistics, LogRankWithTiedEvents) {
  const std::vector<Observation> a{{1, true}, {1, true}, {2, true}};
  const std::vector<Observation> b{{1, true}, {3, true}};
  const stigmergy::LogRank r = stigmergy::log_rank(a, b);
  EXPECT_NEAR(r.expected_a, 2.3, kTol);
  EXPECT_NEAR(r.variance, 0.61, kTol);
  EXPECT_NEAR(r.chi2, 0.49 / 0.61, kTol);
  EXPECT_NEAR(r.p, 0.37011489991724633, 1e-9);
  // No event anywhere: no evidence of a difference.
  const std::vector<Observation> capped{{9, false}, {9, false}};
  EXPECT_EQ(stigmergy::log_rank(capped, capped).p, 1.0);
}

// a = {1, 2, 3}, b = {4, 5}: no pair with a > b, so U_a = 0 (R_a = 6, minus 3*4/2).
// mu = 3, sigma^2 = 3*2/12 * 6 = 3; z = (0 - 3 + 1/2) / sqrt(3) = -1.44338, p = 0.148915
// (R: wilcox.test(c(1,2,3), c(4,5), exact = FALSE) gives W = 0, p = 0.1489).
TEST(Statistics, MannWhitneyWithoutTies) {
  const std::vector<double> a{3, 1, 2}, b{5, 4};
  const stigmergy::MannWhitney r = stigmergy::mann_whitney(a, b);
  EXPECT_NEAR(r.u_a, 0.0, kTol);
  EXPECT_NEAR(r.z, -2.5 / std::sqrt(3.0), kTol);
  EXPECT_NEAR(r.p, 0.14891467317876567, 1e-9);
  EXPECT_NEAR(stigmergy::mann_whitney(b, a).u_a, 6.0, kTol);  // U_a + U_b = n_a n_b
}

// a = {1, 2, 2}, b = {2, 3}: ranks 1, 3, 3 | 3, 5 (three tied at 2 take mid-rank 3); R_a = 7, U_a = 1
// (the pairs 2 vs 2 count a half each). Ties: 3^3 - 3 = 24; sigma^2 = 6/12 * (6 - 24/20) = 2.4;
// z = (1 - 3 + 1/2) / sqrt(2.4) = -0.968246, p = 0.332922.
TEST(Statistics, MannWhitneyWithTies) {
  const std::vector<double> a{1, 2, 2}, b{2, 3};
  const stigmergy::MannWhitney r = stigmergy::mann_whitney(a, b);
  EXPECT_NEAR(r.u_a, 1.0, kTol);
  EXPECT_NEAR(r.p, 0.33292160806556603, 1e-9);
  const std::vector<double> same{7, 7};
  EXPECT_EQ(stigmergy::mann_whitney(same, same).p, 1.0);
}

// Hyndman and Fan type 7 on {1, 2, 3, 4}: h = 3p; p=0.1: 1 + 0.3 = 1.3; 0.5: 2.5; 0.9: 3 + 0.7 = 3.7.
TEST(Statistics, PercentilesByLinearInterpolation) {
  const std::vector<double> x{4, 1, 3, 2};
  EXPECT_NEAR(stigmergy::percentile(x, 0.1), 1.3, kTol);
  EXPECT_NEAR(stigmergy::percentile(x, 0.5), 2.5, kTol);
  EXPECT_NEAR(stigmergy::percentile(x, 0.9), 3.7, kTol);
  EXPECT_EQ(stigmergy::percentile(x, 0.0), 1.0);
  EXPECT_EQ(stigmergy::percentile(x, 1.0), 4.0);
  EXPECT_EQ(stigmergy::percentile(std::vector<double>{5}, 0.3), 5.0);
  const std::vector<double> open{1, kInf};
  EXPECT_EQ(stigmergy::percentile(open, 0.0), 1.0);
  EXPECT_EQ(stigmergy::percentile(open, 0.5), kInf);
  EXPECT_EQ(stigmergy::percentile(std::vector<double>{kInf, kInf}, 0.5), kInf);
}

TEST(Statistics, RatioOfMediansBeyondTheCap) {
  const stigmergy::RatioInterval exact = stigmergy::median_ratio(20.0, 10.0, 100.0);
  EXPECT_TRUE(exact.exact());
  EXPECT_EQ(exact.low, 2.0);
  const stigmergy::RatioInterval above = stigmergy::median_ratio(std::nullopt, 10.0, 100.0);
  EXPECT_EQ(above.low, 10.0);  // a beyond 100: a / 10 >= 10
  EXPECT_EQ(above.high, kInf);
  const stigmergy::RatioInterval below = stigmergy::median_ratio(10.0, std::nullopt, 100.0);
  EXPECT_EQ(below.low, 0.0);
  EXPECT_NEAR(below.high, 0.1, kTol);
  const stigmergy::RatioInterval unknown = stigmergy::median_ratio(std::nullopt, std::nullopt, 100.0);
  EXPECT_EQ(unknown.low, 0.0);
  EXPECT_EQ(unknown.high, kInf);
}

TEST(Statistics, BootstrapRatioIsSeededAndHonestUnderCensoring) {
  // a never finishes by the cap 100, b always at 10: every resample's ratio is at least 100 / 10.
  const std::vector<Observation> a(8, Observation{100, false});
  const std::vector<Observation> b(8, Observation{10, true});
  stigmergy::Rng rng(7);
  const stigmergy::RatioInterval ci = stigmergy::bootstrap_median_ratio(a, b, 100.0, 500, rng);
  EXPECT_EQ(ci.low, 10.0);
  EXPECT_EQ(ci.high, kInf);

  // Two spread samples: the interval contains the point estimate, and the same seed gives the same bits.
  std::vector<Observation> x, y;
  for (int k = 1; k <= 12; ++k) {
    x.push_back({40.0 + 3.0 * k, true});
    y.push_back({10.0 + 1.0 * k, true});
  }
  stigmergy::Rng r1(42), r2(42);
  const stigmergy::RatioInterval c1 = stigmergy::bootstrap_median_ratio(x, y, 1000.0, 1000, r1);
  const stigmergy::RatioInterval c2 = stigmergy::bootstrap_median_ratio(x, y, 1000.0, 1000, r2);
  EXPECT_EQ(c1.low, c2.low);
  EXPECT_EQ(c1.high, c2.high);
  const double point = 58.0 / 16.0;  // medians: x's 6th value 58, y's 6th value 16 (S = 6/12 <= 0.5)
  EXPECT_EQ(stigmergy::median_ratio(stigmergy::km_median(stigmergy::kaplan_meier(x)),
                                    stigmergy::km_median(stigmergy::kaplan_meier(y)), 1000.0)
                .low,
            point);
  EXPECT_LT(c1.low, point);
  EXPECT_GT(c1.high, point);
}

}  // namespace
