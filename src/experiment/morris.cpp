#include "experiment/morris.hpp"

#include <cmath>
#include <limits>
#include <vector>

#include "stigmergy/statistics.hpp"
#include "stigmergy/sweep.hpp"

namespace stigmergy {

ElementaryEffects elementary_effects(std::span<const double> effects, int resamples, Rng& rng, double level) {
  ElementaryEffects out;
  out.r = static_cast<int>(effects.size());
  if (effects.empty()) {
    out.mu = out.mu_star = out.sigma = out.mu_star_lo = out.mu_star_hi = std::numeric_limits<double>::quiet_NaN();
    return out;
  }
  double sum = 0.0, sum_abs = 0.0;
  for (double e : effects) {
    sum += e;
    sum_abs += std::abs(e);
  }
  const double n = static_cast<double>(effects.size());
  out.mu = sum / n;
  out.mu_star = sum_abs / n;
  if (effects.size() >= 2) {
    double ss = 0.0;
    for (double e : effects) ss += (e - out.mu) * (e - out.mu);
    out.sigma = std::sqrt(ss / (n - 1.0));
  } else {
    out.sigma = std::numeric_limits<double>::quiet_NaN();
  }
  // The bootstrap (Efron and Tibshirani 1993, ch. 13): mu* of r effects drawn with replacement, many times.
  std::vector<double> means(static_cast<std::size_t>(resamples));
  for (double& m : means) {
    double s = 0.0;
    for (std::size_t k = 0; k < effects.size(); ++k) s += std::abs(effects[rng.below(effects.size())]);
    m = s / n;
  }
  const double tail = (1.0 - level) / 2.0;
  out.mu_star_lo = resamples > 0 ? percentile(means, tail) : out.mu_star;
  out.mu_star_hi = resamples > 0 ? percentile(means, 1.0 - tail) : out.mu_star;
  return out;
}

std::vector<double> morris_effects(const Design& d, const std::vector<const DesignPoint*>& points, int k,
                                   std::span<const double> y) {
  std::vector<double> effects;
  for (std::size_t i = 1; i < points.size(); ++i) {
    const DesignPoint& now = *points[i];
    const DesignPoint& before = *points[i - 1];
    if (now.varied != k || now.trajectory != before.trajectory) continue;
    // Morris's step, exactly +-delta, so that equal differences give equal effects to the bit.
    const double step = now.unit[k] > before.unit[k] ? d.morris_delta : -d.morris_delta;
    effects.push_back((y[now.index] - y[before.index]) / step);
  }
  return effects;
}

}  // namespace stigmergy
