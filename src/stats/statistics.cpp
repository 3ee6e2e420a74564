// Survival statistics for censored times to one cluster; the formulas and their sources are in statistics.hpp.
#include "stigmergy/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace stigmergy {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// S(t) is a product of fractions: 1/2 may come out as 0.49999999999999994 or 0.5000000000000001.
constexpr double kHalfSlack = 1e-12;

std::vector<Observation> sorted(std::span<const Observation> observations) {
  std::vector<Observation> v(observations.begin(), observations.end());
  // Events before censorings at the same time: a run censored at t was still at risk at t (K&M 4.2).
  std::sort(v.begin(), v.end(), [](const Observation& x, const Observation& y) {
    return x.time != y.time ? x.time < y.time : (x.event && !y.event);
  });
  return v;
}

// Two samples pooled, each value tagged with its sample (a or b) and sorted by `key`; tied values come in any
// order, which the tests below never see (they take a group of ties as one).
template <class T>
struct Tagged {
  T value;
  bool in_a;
};
template <class T, class Key>
std::vector<Tagged<T>> pooled(std::span<const T> a, std::span<const T> b, Key key) {
  std::vector<Tagged<T>> v;
  for (const T& x : a) v.push_back({x, true});
  for (const T& x : b) v.push_back({x, false});
  std::sort(v.begin(), v.end(), [&](const Tagged<T>& x, const Tagged<T>& y) { return key(x.value) < key(y.value); });
  return v;
}

}  // namespace

double percentile(std::span<const double> values, double p) {
  std::vector<double> x(values.begin(), values.end());
  std::sort(x.begin(), x.end());
  if (x.empty()) return std::numeric_limits<double>::quiet_NaN();
  const double h = (static_cast<double>(x.size()) - 1.0) * std::clamp(p, 0.0, 1.0);
  const auto j = static_cast<std::size_t>(std::floor(h));
  const double g = h - static_cast<double>(j);
  // Written so that an infinite neighbour with zero weight, or two equal infinities, give no NaN.
  if (g == 0.0 || j + 1 >= x.size() || x[j] == x[j + 1]) return x[j];
  return x[j] + g * (x[j + 1] - x[j]);
}

double KaplanMeier::survival_at(double t) const {
  double s = 1.0;
  for (const KaplanMeierStep& step : steps) {
    if (step.time > t) break;
    s = step.survival;
  }
  return s;
}

KaplanMeier kaplan_meier(std::span<const Observation> observations) {
  const std::vector<Observation> v = sorted(observations);
  KaplanMeier km;
  km.observations = static_cast<int>(v.size());
  double survival = 1.0, greenwood = 0.0;
  int at_risk = km.observations;
  for (std::size_t i = 0; i < v.size();) {
    const double t = v[i].time;
    int events = 0, leaving = 0;
    for (; i < v.size() && v[i].time == t; ++i, ++leaving) events += v[i].event ? 1 : 0;
    if (events > 0) {
      const double n = at_risk, d = events;
      survival *= 1.0 - d / n;
      greenwood = events < at_risk ? greenwood + d / (n * (n - d)) : kInf;
      km.steps.push_back({t, at_risk, events, survival, greenwood});
    }
    at_risk -= leaving;
    km.last_time = t;
  }
  return km;
}

std::optional<double> km_median(const KaplanMeier& km) {
  for (const KaplanMeierStep& step : km.steps)
    if (step.survival <= 0.5 + kHalfSlack) return step.time;
  return std::nullopt;
}

Interval km_median_ci(const KaplanMeier& km, double z) {
  Interval ci;
  for (const KaplanMeierStep& step : km.steps) {
    if (!(step.survival > 0.0) || !std::isfinite(step.greenwood_sum)) break;  // S = 0: no band (see header)
    const double sigma = std::sqrt(step.greenwood_sum) / std::abs(std::log(step.survival));
    const double lower = std::pow(step.survival, std::exp(z * sigma));
    const double upper = std::pow(step.survival, std::exp(-z * sigma));
    if (!ci.low && lower <= 0.5 + kHalfSlack) ci.low = step.time;
    if (!ci.high && upper <= 0.5 + kHalfSlack) ci.high = step.time;
    if (ci.high) break;
  }
  return ci;
}

RestrictedMean restricted_mean(const KaplanMeier& km, double tau, double z) {
  RestrictedMean r;
  r.tau = tau;
  // Areas under S from each event time to tau, accumulated from the right: A_i (K&M eq. 4.5.2).
  std::vector<const KaplanMeierStep*> steps;
  for (const KaplanMeierStep& step : km.steps)
    if (step.time <= tau) steps.push_back(&step);
  double area_right = 0.0;  // integral of S from the current step's time to tau
  double next_time = tau;
  for (std::size_t k = steps.size(); k-- > 0;) {
    area_right += steps[k]->survival * (next_time - steps[k]->time);
    next_time = steps[k]->time;
    const double n = steps[k]->at_risk, d = steps[k]->events;
    if (area_right > 0.0 && n > d) r.variance += area_right * area_right * d / (n * (n - d));
  }
  r.mean = area_right + next_time;  // S = 1 from 0 to the first event
  const double half = z * std::sqrt(r.variance);
  r.ci_low = std::max(0.0, r.mean - half);
  r.ci_high = std::min(tau, r.mean + half);
  return r;
}

LogRank log_rank(std::span<const Observation> a, std::span<const Observation> b) {
  const auto v = pooled(a, b, [](const Observation& o) { return o.time; });
  LogRank r;
  double n_a = static_cast<double>(a.size()), n_b = static_cast<double>(b.size());
  for (std::size_t i = 0; i < v.size();) {
    const double t = v[i].value.time;
    double d_a = 0, d_b = 0, leave_a = 0, leave_b = 0;
    for (; i < v.size() && v[i].value.time == t; ++i) {
      (v[i].in_a ? leave_a : leave_b) += 1;
      if (v[i].value.event) (v[i].in_a ? d_a : d_b) += 1;
    }
    const double n = n_a + n_b, d = d_a + d_b;
    if (d > 0) {
      r.observed_a += d_a;
      r.expected_a += d * n_a / n;
      if (n > 1) r.variance += d * (n_a / n) * (1.0 - n_a / n) * (n - d) / (n - 1.0);
    }
    n_a -= leave_a;
    n_b -= leave_b;
  }
  if (r.variance > 0.0) {
    const double diff = r.observed_a - r.expected_a;
    r.chi2 = diff * diff / r.variance;
    r.p = std::erfc(std::sqrt(r.chi2 / 2.0));
  }
  return r;
}

MannWhitney mann_whitney(std::span<const double> a, std::span<const double> b) {
  const auto v = pooled(a, b, [](double x) { return x; });
  const double n = static_cast<double>(v.size());
  const double na = static_cast<double>(a.size()), nb = static_cast<double>(b.size());
  double rank_sum_a = 0.0, ties = 0.0;  // ties: sum of t^3 - t over groups of tied values
  for (std::size_t i = 0; i < v.size();) {
    std::size_t j = i;
    while (j < v.size() && v[j].value == v[i].value) ++j;
    const double mid_rank = 0.5 * (static_cast<double>(i + 1) + static_cast<double>(j));
    for (std::size_t k = i; k < j; ++k)
      if (v[k].in_a) rank_sum_a += mid_rank;
    const double t = static_cast<double>(j - i);
    ties += t * t * t - t;
    i = j;
  }
  MannWhitney r;
  r.u_a = rank_sum_a - na * (na + 1.0) / 2.0;
  if (na == 0 || nb == 0) return r;
  const double variance = na * nb / 12.0 * ((n + 1.0) - ties / (n * (n - 1.0)));
  if (!(variance > 0.0)) return r;
  const double diff = r.u_a - na * nb / 2.0;
  const double corrected = diff > 0 ? diff - 0.5 : diff < 0 ? diff + 0.5 : 0.0;
  r.z = corrected / std::sqrt(variance);
  r.p = normal_two_sided_p(r.z);
  return r;
}

double normal_two_sided_p(double z) { return std::erfc(std::abs(z) / std::sqrt(2.0)); }

RatioInterval median_ratio(std::optional<double> a, std::optional<double> b, double cap) {
  const double a_lo = a ? *a : cap, a_hi = a ? *a : kInf;
  const double b_lo = b ? *b : cap, b_hi = b ? *b : kInf;
  RatioInterval r;
  r.low = std::isinf(b_hi) || a_lo == 0.0 ? 0.0 : a_lo / b_hi;
  r.high = std::isinf(a_hi) || b_lo == 0.0 ? kInf : a_hi / b_lo;
  if (a_hi == 0.0 && b_lo > 0.0) r.high = 0.0;
  if (r.low > r.high) r.low = r.high;
  return r;
}

RatioInterval bootstrap_median_ratio(std::span<const Observation> a, std::span<const Observation> b, double cap,
                                     int resamples, Rng& rng, double level) {
  if (a.empty() || b.empty() || resamples < 1) return {0.0, kInf};
  std::vector<double> lows, highs;
  lows.reserve(resamples);
  highs.reserve(resamples);
  std::vector<Observation> ra(a.size()), rb(b.size());
  for (int k = 0; k < resamples; ++k) {
    for (Observation& o : ra) o = a[rng.below(a.size())];
    for (Observation& o : rb) o = b[rng.below(b.size())];
    const RatioInterval r = median_ratio(km_median(kaplan_meier(ra)), km_median(kaplan_meier(rb)), cap);
    lows.push_back(r.low);
    highs.push_back(r.high);
  }
  const double tail = (1.0 - level) / 2.0;
  return {percentile(lows, tail), percentile(highs, 1.0 - tail)};
}

}  // namespace stigmergy
