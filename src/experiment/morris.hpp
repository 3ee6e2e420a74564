// Morris's (1991) elementary-effects statistics, as SALib's morris.analyze computes them (Campolongo, Cariboni
// and Saltelli 2007 for mu*): from the r elementary effects of one factor, their mean mu, the mean of their
// absolute values mu*, and their standard deviation sigma (n - 1 in the denominator), with a percentile
// bootstrap interval of mu*.
#pragma once

#include <span>
#include <vector>

#include "stigmergy/rng.hpp"

namespace stigmergy {

struct ElementaryEffects {
  int r = 0;  // how many effects
  double mu = 0.0;
  double mu_star = 0.0;
  double sigma = 0.0;  // NaN when r < 2
  double mu_star_lo = 0.0, mu_star_hi = 0.0;  // 95% percentile bootstrap of mu*, resampling the effects
};

ElementaryEffects elementary_effects(std::span<const double> effects, int resamples, Rng& rng, double level = 0.95);

struct Design;
struct DesignPoint;
struct Experiment;

// The elementary effects of screened factor k in one stratum of a Morris design, from a metric y at every
// design point (y[point index]): at each step of a trajectory that moves k, (y(x + delta e_k) - y(x)) /
// (+-delta) on the unit grid, one per trajectory, in trajectory order.
std::vector<double> morris_effects(const Design& d, const std::vector<const DesignPoint*>& stratum, int k,
                                   std::span<const double> y);

}  // namespace stigmergy
