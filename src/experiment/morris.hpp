// Morris's (1991) elementary-effects statistics, as SALib's morris.analyze computes them (Campolongo, Cariboni
// and Saltelli 2007 for mu*): from the r elementary effects of one factor, their mean mu, the mean of their
// absolute values mu*, and their standard deviation sigma (n - 1 in the denominator), with a percentile
// bootstrap interval of mu*.
#pragma once

#include <span>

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

}  // namespace stigmergy
