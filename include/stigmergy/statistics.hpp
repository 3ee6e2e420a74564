// Small, textbook statistics for times to one cluster that may be right-censored at the cap.
// References: Klein and Moeschberger, "Survival Analysis", 2nd ed. (2003), sections 4.2-4.5 and 7.3;
// Hyndman and Fan (1996) for percentiles; Mann and Whitney (1947) with the normal approximation.
// Every function is pure and deterministic; the bootstrap takes its generator from the caller.
#pragma once

#include <optional>
#include <span>
#include <vector>

#include "stigmergy/rng.hpp"

namespace stigmergy {

// Percentile p in [0, 1] of a non-empty sample by linear interpolation between order statistics,
// Hyndman and Fan's definition 7 (R's default, numpy's "linear"): h = (n - 1) p,
// x[floor h] + (h - floor h) (x[floor h + 1] - x[floor h]). Infinite values sort last and are kept exactly.
double percentile(std::span<const double> values, double p);

// One run's outcome: the time of the event (one cluster) or, when censored, the last time it was watched.
struct Observation {
  double time = 0.0;
  bool event = false;  // false: right-censored at `time`
};

// The Kaplan-Meier product-limit estimate at one distinct event time t_i (Klein and Moeschberger 4.2):
// S(t_i) = prod_{t_j <= t_i} (1 - d_j / n_j), and Greenwood's sum G(t_i) = sum_{t_j <= t_i} d_j / (n_j (n_j - d_j)),
// so that Var S(t_i) = S(t_i)^2 G(t_i) (Greenwood 1926). G is infinite once S has reached 0.
struct KaplanMeierStep {
  double time = 0.0;
  int at_risk = 0;  // n_i: still running just before t_i (censored at t_i count as at risk: events first)
  int events = 0;   // d_i
  double survival = 1.0;
  double greenwood_sum = 0.0;
  double variance() const { return survival * survival * greenwood_sum; }
};

struct KaplanMeier {
  std::vector<KaplanMeierStep> steps;  // one per distinct event time, ascending
  int observations = 0;
  double last_time = 0.0;  // the largest time observed (event or censored)
  double survival_at(double t) const;  // S(t), right-continuous
};

KaplanMeier kaplan_meier(std::span<const Observation> observations);

// Median: the first event time with S(t) <= 0.5 (with 1e-12 slack for rounding in the product); empty when
// S stays above one half to the end of follow-up ("not reached").
std::optional<double> km_median(const KaplanMeier& km);

struct Interval {
  std::optional<double> low;   // empty: unbounded below (not met in the data)
  std::optional<double> high;  // empty: unbounded above
};

// Confidence interval of the median by Brookmeyer and Crowley (1982): the times whose pointwise interval for
// S(t) contains 0.5, with the pointwise interval log-log transformed (Kalbfleisch and Prentice 1980; Klein and
// Moeschberger eq. 4.3.2): S^exp(+-z sqrt(G) / |ln S|), which stays inside [0, 1]. The bands fall with t, so
// the set is [first t with lower band <= 0.5, first t with upper band <= 0.5), the same "<=" as the median.
// Where S = 0 Greenwood's variance is undefined and the band is not used (as R's survfit): a limit not met
// before then stays open.
Interval km_median_ci(const KaplanMeier& km, double z = 1.959963984540054);

// Restricted mean survival time up to tau, mu = integral_0^tau S(t) dt (Irwin 1949), with the variance
// sum_{t_i <= tau} A_i^2 d_i / (n_i (n_i - d_i)), A_i = integral_{t_i}^tau S(t) dt (Klein and Moeschberger
// eq. 4.5.2, section 4.5), and the normal interval mu +- z se clipped to [0, tau].
struct RestrictedMean {
  double tau = 0.0;
  double mean = 0.0;
  double variance = 0.0;
  double ci_low = 0.0, ci_high = 0.0;
};

RestrictedMean restricted_mean(const KaplanMeier& km, double tau, double z = 1.959963984540054);

// The two-sample log-rank test (Mantel 1966; Klein and Moeschberger 7.3): at each distinct event time,
// O_a = d_a, E_a = d n_a / n, V = d (n_a / n) (1 - n_a / n) (n - d) / (n - 1); chi2 = (sum O - E)^2 / sum V,
// one degree of freedom, p = erfc(sqrt(chi2 / 2)). With no event at all there is no evidence: p = 1.
struct LogRank {
  double observed_a = 0.0, expected_a = 0.0, variance = 0.0;
  double chi2 = 0.0;
  double p = 1.0;
};

LogRank log_rank(std::span<const Observation> a, std::span<const Observation> b);

// Mann-Whitney U for a against b with mid-ranks for ties: U_a = R_a - n_a (n_a + 1) / 2, the number of pairs
// with a > b plus half the ties. Two-sided p from the normal approximation with the tie correction of the
// variance, sigma^2 = n_a n_b / 12 ((n + 1) - sum (t^3 - t) / (n (n - 1))), and a continuity correction of
// 1/2 (as R's wilcox.test(exact = FALSE)). When every value ties, sigma = 0 and p = 1.
struct MannWhitney {
  double u_a = 0.0;
  double z = 0.0;
  double p = 1.0;
};

MannWhitney mann_whitney(std::span<const double> a, std::span<const double> b);

// Two-sided standard normal tail, P(|Z| >= |z|).
double normal_two_sided_p(double z);

// A bootstrap (Efron and Tibshirani 1993, ch. 13, the percentile interval) of the ratio of two KM medians,
// resampling each group's runs with replacement. A median not reached is known only to lie beyond `cap`:
// each resample's ratio is then an interval [a_lo / b_hi, a_hi / b_lo] (a not reached: a_lo = cap,
// a_hi = infinity), and the interval's low end comes from the 2.5% point of the low ratios, its high end
// from the 97.5% point of the high ratios, which keeps the interval honest under censoring.
struct RatioInterval {
  double low = 0.0;   // may be 0
  double high = 0.0;  // may be +infinity
  bool exact() const { return low == high; }
};

// The ratio of two medians as an interval, for medians that may be not reached (beyond `cap`): exact when
// both are reached, else [a_lo / b_hi, a_hi / b_lo] as above.
RatioInterval median_ratio(std::optional<double> a, std::optional<double> b, double cap);

RatioInterval bootstrap_median_ratio(std::span<const Observation> a, std::span<const Observation> b, double cap,
                                     int resamples, Rng& rng, double level = 0.95);

}  // namespace stigmergy
