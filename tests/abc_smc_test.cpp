// ABC-SMC against known posteriors, with a formula standing in for the simulator: a normal mean under a normal
// prior and under a uniform one (conjugate, so the posterior is known exactly), a parameter the distance never
// reads (its posterior is its prior), the kernel truncated to the prior, the importance weights by hand, the
// stopping rules, and the order of acceptance (independent of how proposals are batched).
#include <cmath>
#include <numbers>
#include <numeric>

#include <gtest/gtest.h>

#include "experiment/abc_smc.hpp"

namespace stigmergy {
namespace {

// The mean of n = 10 observations with unit variance is 1.3: the model draws the sample mean of n at mu.
constexpr int kObservations = 10;
constexpr double kObservedMean = 1.3;

// distance = (ybar_sim - ybar_obs)^2, ybar_sim ~ N(mu, 1 / n) from the proposal's own seed; the other
// parameters are not read.
class NormalMeanModel final : public AbcModel {
 public:
  bool evaluate(const std::vector<AbcProposal>& batch, double epsilon, std::vector<AbcEvaluation>& out) override {
    (void)epsilon;
    for (std::size_t i = 0; i < batch.size(); ++i) {
      Rng rng(batch[i].seed);
      const double ybar = batch[i].theta[0] + standard_normal(rng) / std::sqrt(static_cast<double>(kObservations));
      out[i].distance = (ybar - kObservedMean) * (ybar - kObservedMean);
      out[i].complete = true;
      out[i].simulated = {ybar};
      out[i].runs = 1;
      ++calls;
    }
    return true;
  }
  std::int64_t calls = 0;
};

struct Summary {
  double mean = 0.0, sd = 0.0;
};

Summary weighted_summary(const AbcGeneration& g, int k) {
  Summary s;
  for (const AbcParticle& p : g.particles) s.mean += p.weight * p.theta[k];
  for (const AbcParticle& p : g.particles) s.sd += p.weight * (p.theta[k] - s.mean) * (p.theta[k] - s.mean);
  s.sd = std::sqrt(s.sd);
  return s;
}

AbcOptions options(std::vector<AbcPrior> priors) {
  AbcOptions o;
  o.priors = std::move(priors);
  o.population = 1000;
  o.generations = 9;
  o.quantile = 0.5;
  o.min_acceptance = 0.005;
  o.seed = 7;
  return o;
}

TEST(AbcSmc, NormalMeanUnderANormalPriorHasTheConjugatePosterior) {
  // mu ~ N(0, 2^2), ybar | mu ~ N(mu, 1/10): the posterior is normal with precision 1/4 + 10 (Gelman et al. 2013,
  // section 2.5).
  const double precision = 1.0 / 4.0 + kObservations;
  const double mean = kObservations * kObservedMean / precision, sd = std::sqrt(1.0 / precision);
  NormalMeanModel model;
  const AbcResult r = abc_smc(options({{PriorKind::kNormal, 0.0, 2.0}}), model);
  ASSERT_EQ(r.posterior, 8) << r.stop_reason;
  const AbcGeneration& last = r.generations[r.posterior];
  // A small epsilon: the ABC posterior is then the posterior, widened by at most sqrt(epsilon) / sqrt(3).
  EXPECT_LT(std::sqrt(last.epsilon), 0.03);
  const Summary s = weighted_summary(last, 0);
  EXPECT_NEAR(s.mean, mean, 0.03) << "posterior mean " << mean;
  EXPECT_NEAR(s.sd, sd, 0.1 * sd) << "posterior sd " << sd;
  // Each generation's tolerance is below the last, and the first one's is infinite (all accepted).
  EXPECT_TRUE(std::isinf(r.generations[0].epsilon));
  EXPECT_EQ(r.generations[0].proposed, 1000);
  for (std::size_t t = 2; t < r.generations.size(); ++t)
    EXPECT_LT(r.generations[t].epsilon, r.generations[t - 1].epsilon);
}

TEST(AbcSmc, UniformPriorsGiveTheLikelihoodAndLeaveAnUnreadParameterAtItsPrior) {
  // mu ~ U(-5, 5): far from the data, the posterior is N(ybar, 1/10); nu ~ U(0, 1) and lambda ~ log-uniform on
  // [0.01, 100] are never read, so their posteriors are their priors.
  NormalMeanModel model;
  const AbcResult r = abc_smc(options({{PriorKind::kUniform, -5.0, 5.0},
                                        {PriorKind::kUniform, 0.0, 1.0},
                                        {PriorKind::kLogUniform, 0.01, 100.0}}),
                              model);
  ASSERT_GE(r.posterior, 6) << r.stop_reason;
  const AbcGeneration& last = r.generations[r.posterior];
  const Summary mu = weighted_summary(last, 0), nu = weighted_summary(last, 1);
  const double sd = std::sqrt(1.0 / kObservations);
  EXPECT_NEAR(mu.mean, kObservedMean, 0.04);
  EXPECT_NEAR(mu.sd, sd, 0.12 * sd);
  EXPECT_NEAR(nu.mean, 0.5, 0.04);
  EXPECT_NEAR(nu.sd, std::sqrt(1.0 / 12.0), 0.03);
  std::vector<double> lambda, weights;
  for (const AbcParticle& p : last.particles) {
    EXPECT_GE(p.theta[1], 0.0);
    EXPECT_LE(p.theta[1], 1.0);
    EXPECT_GE(p.theta[2], 0.01);
    EXPECT_LE(p.theta[2], 100.0);
    lambda.push_back(p.theta[2]);
    weights.push_back(p.weight);
  }
  // Log-uniform: the median is the geometric mean of the ends, 1; the quartiles 0.1 and 10.
  EXPECT_NEAR(std::log10(weighted_quantile(lambda, weights, 0.5)), 0.0, 0.25);
  EXPECT_NEAR(std::log10(weighted_quantile(lambda, weights, 0.25)), -1.0, 0.3);
  EXPECT_NEAR(std::log10(weighted_quantile(lambda, weights, 0.75)), 1.0, 0.3);
}

TEST(AbcSmc, WeightsAreNormalisedAndAreBeaumontsImportanceWeights) {
  NormalMeanModel model;
  AbcOptions o = options({{PriorKind::kUniform, -5.0, 5.0}, {PriorKind::kUniform, 0.0, 1.0}});
  o.population = 200;
  o.generations = 4;
  const AbcResult r = abc_smc(o, model);
  ASSERT_EQ(r.posterior, 3);
  for (const AbcGeneration& g : r.generations) {
    double sum = 0.0, squares = 0.0;
    for (const AbcParticle& p : g.particles) {
      EXPECT_GT(p.weight, 0.0);
      sum += p.weight;
      squares += p.weight * p.weight;
    }
    EXPECT_NEAR(sum, 1.0, 1e-12) << "generation " << g.index;
    EXPECT_DOUBLE_EQ(g.ess, 1.0 / squares);
    EXPECT_GE(g.ess, 1.0);
    EXPECT_LE(g.ess, 200.0 + 1e-9);
    EXPECT_EQ(g.accepted, 200);
    EXPECT_DOUBLE_EQ(g.acceptance_rate, 200.0 / static_cast<double>(g.proposed));
  }
  for (const AbcParticle& p : r.generations[0].particles) EXPECT_EQ(p.weight, 1.0 / 200.0);  // from the prior
  // Generation t's weights, recomputed from generation t-1 by Beaumont et al.'s formula with a uniform prior:
  // w_i proportional to 1 / sum_j w_j N(theta_i; theta_j, 2 Sigma).
  for (std::size_t t = 1; t < r.generations.size(); ++t) {
    std::vector<std::vector<double>> ancestors;
    std::vector<double> weights;
    for (const AbcParticle& p : r.generations[t - 1].particles) {
      ancestors.push_back(p.theta);
      weights.push_back(p.weight);
    }
    const AbcKernel kernel = AbcKernel::from_population(ancestors, weights, {1e-12, 1e-12});
    const std::vector<double>& c = kernel.covariance();
    const double det = c[0] * c[3] - c[1] * c[2];
    std::vector<double> by_hand;
    for (const AbcParticle& p : r.generations[t].particles) {
      double mixture = 0.0;
      for (std::size_t j = 0; j < ancestors.size(); ++j) {
        const double dx = p.theta[0] - ancestors[j][0], dy = p.theta[1] - ancestors[j][1];
        const double m2 = (c[3] * dx * dx - 2.0 * c[1] * dx * dy + c[0] * dy * dy) / det;
        mixture += weights[j] * std::exp(-0.5 * m2);
      }
      by_hand.push_back(1.0 / mixture);
    }
    const double total = std::accumulate(by_hand.begin(), by_hand.end(), 0.0);
    for (std::size_t i = 0; i < by_hand.size(); ++i)
      EXPECT_NEAR(r.generations[t].particles[i].weight, by_hand[i] / total, 1e-9 * by_hand[i] / total);
  }
}

TEST(AbcSmc, TheMixtureDensityByHand) {
  // Two ancestors in one dimension, weights 1/4 and 3/4, variance 1/2.
  const AbcKernel k({{0.0}, {1.0}}, {0.25, 0.75}, {0.5}, {1e-12});
  EXPECT_NEAR(k.log_mixture_density({0.5}), -0.25, 1e-14);
  EXPECT_NEAR(k.log_mixture_density({2.0}), std::log(0.25 * std::exp(-4.0) + 0.75 * std::exp(-1.0)), 1e-14);
  // Far away it does not underflow to -inf (log-sum-exp).
  EXPECT_NEAR(k.log_mixture_density({1000.0}), std::log(0.75) - 999.0 * 999.0, 1e-6);
  // Correlated, in two dimensions: C = [[2, 1], [1, 2]], C^-1 = [[2, -1], [-1, 2]] / 3.
  const AbcKernel c({{0.0, 0.0}}, {1.0}, {2.0, 1.0, 1.0, 2.0}, {1e-12, 1e-12});
  EXPECT_NEAR(c.log_mixture_density({1.0, 2.0}), -0.5 * (2.0 * 1 - 2.0 * 1 * 2 + 2.0 * 4) / 3.0, 1e-14);
}

TEST(AbcSmc, TheKernelIsTwiceTheWeightedCovarianceAndTruncatedToThePrior) {
  // (0, 0), (1, 1), (2, 0) weighted 1/4, 1/2, 1/4: mean (1, 1/2), variances 1/2 and 1/4, no covariance.
  const std::vector<double> cov = weighted_covariance({{0.0, 0.0}, {1.0, 1.0}, {2.0, 0.0}}, {0.25, 0.5, 0.25});
  EXPECT_EQ(cov, (std::vector<double>{0.5, 0.0, 0.0, 0.25}));
  const AbcKernel k = AbcKernel::from_population({{0.0, 0.0}, {1.0, 1.0}, {2.0, 0.0}}, {0.25, 0.5, 0.25}, {0.0, 0.0});
  EXPECT_EQ(k.covariance(), (std::vector<double>{1.0, 0.0, 0.0, 0.5}));

  // One ancestor at 0.1 of U(0, 1), sigma 0.2: the proposals follow the normal truncated to [0, 1], whose mean is
  // mu + sigma (phi(a) - phi(b)) / (Phi(b) - Phi(a)), a = (0 - mu) / sigma, b = (1 - mu) / sigma.
  const AbcPrior prior{PriorKind::kUniform, 0.0, 1.0};
  const AbcKernel one({{0.1}}, {1.0}, {0.04}, {1e-12});
  auto phi = [](double z) { return std::exp(-0.5 * z * z) / std::sqrt(2.0 * std::numbers::pi); };
  auto cdf = [](double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); };
  const double a = -0.1 / 0.2, b = 0.9 / 0.2;
  const double expected = 0.1 + 0.2 * (phi(a) - phi(b)) / (cdf(b) - cdf(a));
  Rng rng(3);
  double sum = 0.0;
  int below_mu = 0;
  constexpr int kDraws = 40000;
  for (int i = 0; i < kDraws; ++i) {
    const std::vector<double> x = one.propose(rng, [&](const std::vector<double>& c) { return prior.contains(c[0]); });
    ASSERT_GE(x[0], 0.0);
    ASSERT_LE(x[0], 1.0);
    sum += x[0];
    below_mu += x[0] < 0.1 ? 1 : 0;
  }
  EXPECT_NEAR(sum / kDraws, expected, 0.003);  // its standard error is 0.0007
  // The share below the ancestor: (Phi(0) - Phi(a)) / (Phi(b) - Phi(a)).
  EXPECT_NEAR(static_cast<double>(below_mu) / kDraws, (0.5 - cdf(a)) / (cdf(b) - cdf(a)), 0.01);
  // A collapsed population (every ancestor at one point) still proposes, within the prior.
  const AbcKernel collapsed = AbcKernel::from_population({{0.5}, {0.5}}, {0.5, 0.5}, {1e-12});
  const std::vector<double> x = collapsed.propose(rng, [&](const std::vector<double>& c) { return prior.contains(c[0]); });
  EXPECT_NEAR(x[0], 0.5, 1e-3);
}

TEST(AbcSmc, AcceptanceIsInProposalOrderWhateverTheBatches) {
  NormalMeanModel model;
  AbcOptions o = options({{PriorKind::kUniform, -5.0, 5.0}, {PriorKind::kLogUniform, 0.1, 10.0}});
  o.population = 100;
  o.generations = 4;
  const AbcResult a = abc_smc(o, model);
  o.min_batch = 1;
  const AbcResult b = abc_smc(o, model);
  o.min_batch = 5000;
  const AbcResult c = abc_smc(o, model);
  ASSERT_EQ(a.generations.size(), 4u);
  for (const AbcResult* other : {&b, &c}) {
    ASSERT_EQ(other->generations.size(), a.generations.size());
    for (std::size_t t = 0; t < a.generations.size(); ++t) {
      const AbcGeneration &x = a.generations[t], &y = other->generations[t];
      EXPECT_EQ(x.epsilon, y.epsilon);
      EXPECT_EQ(x.proposed, y.proposed);
      ASSERT_EQ(x.particles.size(), y.particles.size());
      for (std::size_t i = 0; i < x.particles.size(); ++i) {
        EXPECT_EQ(x.particles[i].proposal, y.particles[i].proposal);
        EXPECT_EQ(x.particles[i].theta, y.particles[i].theta);
        EXPECT_EQ(x.particles[i].weight, y.particles[i].weight);
        EXPECT_EQ(x.particles[i].distance, y.particles[i].distance);
      }
    }
  }
  // Larger batches evaluate more proposals beyond the last accepted one: the cost differs, the results do not.
  EXPECT_GT(c.generations[2].evaluated, b.generations[2].evaluated);
  // Another seed, another sample.
  o.seed = 8;
  const AbcResult d = abc_smc(o, model);
  EXPECT_NE(d.generations[1].particles[0].theta, a.generations[1].particles[0].theta);
}

// The distance is |theta| over U(-1, 1), and a proposal the model reports as rejected early carries a bound.
class EarlyRejectingModel final : public AbcModel {
 public:
  bool evaluate(const std::vector<AbcProposal>& batch, double epsilon, std::vector<AbcEvaluation>& out) override {
    for (std::size_t i = 0; i < batch.size(); ++i) {
      const double d = std::abs(batch[i].theta[0]);
      out[i].complete = !(d > epsilon);  // beyond: rejected after the first of two "settings"
      out[i].distance = d;
      out[i].runs = out[i].complete ? 2 : 1;
      out[i].runs_saved = out[i].complete ? 0 : 1;
    }
    return stop_after-- != 0;
  }
  bool valid(const std::vector<double>& theta) const override { return theta[0] != 0.25; }
  int stop_after = -1;
};

TEST(AbcSmc, MinAcceptanceStopsAGenerationAndThePosteriorIsTheOneBefore) {
  EarlyRejectingModel model;
  AbcOptions o;
  o.priors = {{PriorKind::kUniform, -1.0, 1.0}};
  o.population = 50;
  o.generations = 5;
  o.min_acceptance = 0.9;  // generation 1 accepts about 60% of its proposals
  const AbcResult r = abc_smc(o, model);
  ASSERT_EQ(r.generations.size(), 2u);
  EXPECT_EQ(r.stop_reason, "min_acceptance");
  EXPECT_EQ(r.posterior, 0);
  const AbcGeneration& g = r.generations[1];
  EXPECT_FALSE(g.complete);
  EXPECT_LT(g.accepted, 50);
  EXPECT_EQ(g.evaluated, 56);  // ceil(50 / 0.9)
  EXPECT_EQ(g.proposed, g.evaluated);
  EXPECT_LT(g.acceptance_rate, 0.9);
  // Runs and the runs saved count every proposal evaluated; each rejected one saved one run.
  EXPECT_EQ(g.runs_saved, g.evaluated - g.accepted);
  EXPECT_EQ(g.runs, 2 * g.accepted + (g.evaluated - g.accepted));
  for (const AbcParticle& p : g.particles) EXPECT_LE(std::abs(p.theta[0]), g.epsilon);

  o.min_acceptance = 0.01;
  const AbcResult all = abc_smc(o, model);
  EXPECT_EQ(all.stop_reason, "generations");
  EXPECT_EQ(all.generations.size(), 5u);
  EXPECT_EQ(all.posterior, 4);

  model.stop_after = 2;  // the model is stopped in its third batch
  const AbcResult stopped = abc_smc(o, model);
  EXPECT_TRUE(stopped.stopped);
  EXPECT_EQ(stopped.stop_reason, "stopped");
}

// Every third proposal comes back incomplete (as if its runs were cut short) with a distance of 0.
class HalfDoneModel final : public AbcModel {
 public:
  bool evaluate(const std::vector<AbcProposal>& batch, double epsilon, std::vector<AbcEvaluation>& out) override {
    (void)epsilon;
    for (std::size_t i = 0; i < batch.size(); ++i) {
      out[i].complete = batch[i].index % 3 != 0;
      out[i].distance = out[i].complete ? std::abs(batch[i].theta[0]) : 0.0;
    }
    return true;
  }
};

TEST(AbcSmc, AnIncompleteEvaluationIsNeverAccepted) {
  HalfDoneModel model;
  AbcOptions o;
  o.priors = {{PriorKind::kUniform, -1.0, 1.0}};
  o.population = 30;
  o.generations = 3;
  const AbcResult r = abc_smc(o, model);
  ASSERT_EQ(r.posterior, 2);
  for (const AbcGeneration& g : r.generations)
    for (const AbcParticle& p : g.particles) EXPECT_NE(p.proposal % 3, 0) << "generation " << g.index;
}

TEST(AbcSmc, BadOptionsAreRefused) {
  NormalMeanModel model;
  AbcOptions o = options({{PriorKind::kUniform, 1.0, 0.0}});
  EXPECT_THROW(abc_smc(o, model), std::invalid_argument);
  o = options({{PriorKind::kLogUniform, 0.0, 1.0}});
  EXPECT_THROW(abc_smc(o, model), std::invalid_argument);
  o = options({{PriorKind::kUniform, 0.0, 1.0}});
  o.population = 1;
  EXPECT_THROW(abc_smc(o, model), std::invalid_argument);
  o.population = 10;
  o.quantile = 1.0;
  EXPECT_THROW(abc_smc(o, model), std::invalid_argument);
  EXPECT_EQ(model.calls, 0);
}

TEST(AbcSmc, WeightedQuantiles) {
  EXPECT_EQ(weighted_quantile({3.0, 1.0, 2.0}, {0.2, 0.3, 0.5}, 0.5), 2.0);   // 0.3, then 0.8
  EXPECT_EQ(weighted_quantile({3.0, 1.0, 2.0}, {0.2, 0.3, 0.5}, 0.3), 1.0);
  EXPECT_EQ(weighted_quantile({3.0, 1.0, 2.0}, {0.2, 0.3, 0.5}, 0.95), 3.0);
  EXPECT_EQ(weighted_quantile({1.0, 2.0}, {0.5, 0.5}, 0.5), 1.0);  // the lower of two halves
}

}  // namespace
}  // namespace stigmergy
