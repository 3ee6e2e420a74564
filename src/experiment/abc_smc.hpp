// ABC-SMC, approximate Bayesian computation by sequential Monte Carlo (Beaumont, Cornuet, Marin and Robert 2009,
// "Adaptive approximate Bayesian computation"), with the adaptive tolerance of Del Moral, Doucet and Jasra
// (2012): epsilon_t is a quantile of generation t-1's accepted distances. A pure, deterministic sampler: the
// model is a function behind AbcModel (the simulator's runs in the engine, a formula in the tests), and every
// draw comes from a generator seeded by (seed, generation, proposal), never from a global one.
//
// Proposals are numbered within their generation and accepted in that order: the population of generation t is
// the first `population` proposals whose distance is within epsilon_t, whatever the model evaluated them
// alongside or in which order its runs finished. The model is handed proposals in batches (to run their
// simulations in parallel); the batch sizes change how many proposals beyond the last accepted one are
// evaluated, never which are accepted.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "stigmergy/rng.hpp"

namespace stigmergy {

enum class PriorKind { kUniform, kLogUniform, kNormal };

// One parameter's prior. The sampler perturbs a coordinate in which the prior is uniform (the value itself, or
// its logarithm for a log-uniform prior) or normal: kernels, covariances and densities are in that coordinate.
struct AbcPrior {
  PriorKind kind = PriorKind::kUniform;
  double a = 0.0;  // uniform, log-uniform: the lower end of the value's range; normal: the mean
  double b = 1.0;  // uniform, log-uniform: the upper end; normal: the standard deviation
  double coordinate(double value) const;
  double value(double coordinate) const;
  bool contains(double coordinate) const;       // within the prior's support
  double log_density(double coordinate) const;  // up to a constant (which cancels in the weights)
  double draw(Rng& rng) const;                  // a coordinate
};

// A standard normal draw (Marsaglia's polar method: no sin or cos, only exact arithmetic, sqrt and log).
double standard_normal(Rng& rng);

// The weighted mean and covariance (sum_i w_i (x_i - mean)(x_i - mean)^T, the weights summing to 1) of points
// given as rows, row-major d x d.
std::vector<double> weighted_covariance(const std::vector<std::vector<double>>& points, const std::vector<double>& weights);

// The perturbation kernel of a generation (Beaumont et al. 2009): a multivariate normal around an ancestor drawn
// by weight from the previous population. Truncated to the prior: ancestor and perturbation are drawn again
// until the proposal lies in the support, so that the proposal density is the kernel mixture restricted to the
// support and scaled by one constant, which cancels when the weights are normalised (as pyABC does).
class AbcKernel {
 public:
  // `covariance` row-major d x d. A covariance that is not positive definite (a population collapsed onto a
  // line) gets `floor_variance` (per coordinate) added to its diagonal until it is.
  AbcKernel(std::vector<std::vector<double>> ancestors, std::vector<double> weights, std::vector<double> covariance,
            const std::vector<double>& floor_variance);
  // Twice the population's weighted covariance (Beaumont et al. 2009).
  static AbcKernel from_population(std::vector<std::vector<double>> ancestors, std::vector<double> weights,
                                   const std::vector<double>& floor_variance);

  // A proposal with inside(coordinates) true. Throws std::runtime_error after a million draws outside.
  std::vector<double> propose(Rng& rng, const std::function<bool(const std::vector<double>&)>& inside) const;
  // log sum_j w_j exp(-(x - x_j)^T C^-1 (x - x_j) / 2): the mixture's density without the normal's constant,
  // which is the same for every ancestor and cancels in the normalised weights.
  double log_mixture_density(const std::vector<double>& x) const;
  const std::vector<double>& covariance() const { return covariance_; }

 private:
  int d_ = 0;
  std::vector<std::vector<double>> ancestors_;
  std::vector<double> weights_, cumulative_;
  std::vector<double> covariance_;
  std::vector<double> cholesky_;  // lower triangular L, L L^T = covariance (with any floor added)
};

// A proposal handed to the model: its values (not coordinates), and a seed for the model's own draws.
struct AbcProposal {
  int generation = 0;
  std::int64_t index = 0;  // within its generation: the order of acceptance
  std::vector<double> theta;
  std::uint64_t seed = 0;
};

struct AbcEvaluation {
  // Complete: the distance. Rejected early: a lower bound that already exceeds epsilon.
  double distance = std::numeric_limits<double>::infinity();
  bool complete = false;
  std::vector<double> simulated;  // per target; NaN where not simulated
  std::int64_t runs = 0;          // the model's runs spent on it
  std::int64_t runs_saved = 0;    // runs that early rejection made unnecessary
  double cpu_s = 0.0;
};

class AbcModel {
 public:
  virtual ~AbcModel() = default;
  // Whether the model can run at theta: the prior's support is its box restricted to these.
  virtual bool valid(const std::vector<double>& theta) const {
    (void)theta;
    return true;
  }
  // Evaluates every proposal at tolerance epsilon (infinite: every target), out[i] for batch[i]. Each result
  // must depend on its proposal and epsilon alone. False when asked to stop part way (out is then ignored).
  virtual bool evaluate(const std::vector<AbcProposal>& batch, double epsilon, std::vector<AbcEvaluation>& out) = 0;
};

struct AbcParticle {
  std::int64_t proposal = 0;  // its index in its generation
  std::vector<double> theta;
  double weight = 0.0;  // normalised: a generation's weights sum to 1
  double distance = 0.0;
  std::vector<double> simulated;
};

struct AbcGeneration {
  int index = 0;
  double epsilon = std::numeric_limits<double>::infinity();
  // The proposals a sampler evaluating one at a time would have drawn: up to the last one accepted (all
  // evaluated, when the generation stopped short).
  std::int64_t proposed = 0;
  std::int64_t evaluated = 0;  // with those beyond the last accepted in its batch
  int accepted = 0;
  double acceptance_rate = 0.0;  // accepted / proposed
  double ess = 0.0;              // effective sample size, 1 / sum w^2
  std::int64_t runs = 0, runs_saved = 0;  // of every proposal evaluated
  double cpu_s = 0.0;
  int batches = 0;
  // False: min_acceptance stopped it before `population` proposals were accepted; its particles have no
  // weights, and the posterior is the generation before.
  bool complete = false;
  std::vector<AbcParticle> particles;  // in the order accepted
};

struct AbcProgress {
  int generation = 0;
  int generations = 0;
  double epsilon = 0.0;
  std::int64_t evaluated = 0;
  int accepted = 0;
  int population = 0;
  std::int64_t runs = 0;  // in this generation so far
};

struct AbcOptions {
  std::vector<AbcPrior> priors;
  int population = 200;
  int generations = 8;
  double quantile = 0.5;         // in (0, 1)
  double min_acceptance = 0.02;  // in (0, 1]
  std::uint64_t seed = 1;
  // The smallest batch handed to the model (0: a quarter of the population). It changes the proposals
  // evaluated beyond the last accepted one, never the results.
  int min_batch = 0;
  std::function<void(const AbcProgress&)> on_progress;  // after every batch
};

struct AbcResult {
  std::vector<AbcGeneration> generations;
  int posterior = -1;  // the last complete generation; -1 when none completed
  bool stopped = false;  // the model was asked to stop part way
  std::string stop_reason;  // "generations", "min_acceptance" or "stopped"
};

// Runs ABC-SMC: generation 0 from the prior (epsilon infinite, every proposal accepted), then each generation
// from the previous one's kernel at epsilon_t, until `generations` are done or one accepts fewer than
// min_acceptance of its proposals (it stops after population / min_acceptance proposals). Throws
// std::invalid_argument for bad options.
AbcResult abc_smc(const AbcOptions& options, AbcModel& model);

// The weighted quantile p of values: the smallest value whose cumulative weight (values sorted, weights summing
// to 1) reaches p; for summaries of a population (the posterior median, a 90% interval).
double weighted_quantile(const std::vector<double>& values, const std::vector<double>& weights, double p);

}  // namespace stigmergy
