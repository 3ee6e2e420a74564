// ABC-SMC (Beaumont et al. 2009; Del Moral et al. 2012's adaptive tolerance): the prior, the kernel, the
// importance weights and the generations, in the order the algorithm runs them.
#include "experiment/abc_smc.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>
#include <stdexcept>

#include <fmt/format.h>

#include "stigmergy/statistics.hpp"

namespace stigmergy {

namespace {

constexpr std::uint64_t kProposalStream = 0xabc5;  // ancestors and perturbations, apart from every run's stream
constexpr std::uint64_t kModelStream = 0xabc6;     // a model's own draws (the tests' formulas)
constexpr int kMaxDraws = 1000000;                 // outside the support in a row: the support is (nearly) empty
constexpr double kInf = std::numeric_limits<double>::infinity();

// L with L L^T = a (row-major d x d); false when a is not (numerically) positive definite.
bool cholesky(const std::vector<double>& a, int d, std::vector<double>& l) {
  l.assign(static_cast<std::size_t>(d) * d, 0.0);
  for (int i = 0; i < d; ++i)
    for (int j = 0; j <= i; ++j) {
      double sum = a[i * d + j];
      for (int k = 0; k < j; ++k) sum -= l[i * d + k] * l[j * d + k];
      if (i == j) {
        if (!(sum > 0.0) || !std::isfinite(sum)) return false;
        l[i * d + i] = std::sqrt(sum);
      } else {
        l[i * d + j] = sum / l[j * d + j];
      }
    }
  return true;
}

std::uint64_t stream_seed(std::uint64_t seed, std::uint64_t stream, int generation, std::int64_t index) {
  return mix_seed(mix_seed(seed, stream, static_cast<std::uint64_t>(generation)), static_cast<std::uint64_t>(index));
}

void check(const AbcOptions& o) {
  auto bad = [](const std::string& what) { throw std::invalid_argument("abc_smc: " + what); };
  if (o.priors.empty()) bad("no parameters");
  for (const AbcPrior& p : o.priors) {
    if (!std::isfinite(p.a) || !std::isfinite(p.b)) bad("a prior's bounds are not finite");
    if (p.kind == PriorKind::kNormal ? !(p.b > 0.0) : !(p.a < p.b)) bad("a prior is empty");
    if (p.kind == PriorKind::kLogUniform && !(p.a > 0.0)) bad("a log-uniform prior needs a positive range");
  }
  if (o.population < 2) bad("a population of at least 2");
  if (o.generations < 1) bad("at least one generation");
  if (!(o.quantile > 0.0 && o.quantile < 1.0)) bad("the quantile must be in (0, 1)");
  if (!(o.min_acceptance > 0.0 && o.min_acceptance <= 1.0)) bad("min_acceptance must be in (0, 1]");
  if (o.min_batch < 0) bad("a negative batch");
}

// A small variance per coordinate, for a population that collapsed: a millionth of the prior's width.
std::vector<double> floor_variances(const std::vector<AbcPrior>& priors) {
  std::vector<double> out;
  for (const AbcPrior& p : priors) {
    const double width = p.kind == PriorKind::kNormal ? p.b : p.coordinate(p.b) - p.coordinate(p.a);
    out.push_back(width * width * 1e-12);
  }
  return out;
}

// Beaumont et al. 2009: w_i proportional to pi(theta_i) / sum_j w_j K(theta_i | theta_j), normalised; in logs,
// less the largest, so that nothing underflows.
void importance_weights(AbcGeneration& g, const std::vector<std::vector<double>>& coordinates,
                        const std::vector<AbcPrior>& priors, const AbcKernel* kernel) {
  const std::size_t n = g.particles.size();
  std::vector<double> log_w(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    if (!kernel) break;  // generation 0: drawn from the prior, equal weights
    double lp = 0.0;
    for (std::size_t k = 0; k < priors.size(); ++k) lp += priors[k].log_density(coordinates[i][k]);
    log_w[i] = lp - kernel->log_mixture_density(coordinates[i]);
  }
  const double top = *std::max_element(log_w.begin(), log_w.end());
  double sum = 0.0;
  for (double& x : log_w) sum += (x = std::exp(x - top));
  double squares = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    g.particles[i].weight = log_w[i] / sum;
    squares += g.particles[i].weight * g.particles[i].weight;
  }
  g.ess = 1.0 / squares;
}

}  // namespace

double AbcPrior::coordinate(double v) const { return kind == PriorKind::kLogUniform ? std::log(v) : v; }
double AbcPrior::value(double c) const { return kind == PriorKind::kLogUniform ? std::exp(c) : c; }

bool AbcPrior::contains(double c) const {
  switch (kind) {
    case PriorKind::kUniform: return c >= a && c <= b;
    case PriorKind::kLogUniform: return c >= std::log(a) && c <= std::log(b);
    case PriorKind::kNormal: return std::isfinite(c);
  }
  return false;
}

double AbcPrior::log_density(double c) const {
  if (kind != PriorKind::kNormal) return 0.0;  // uniform in its coordinate
  const double z = (c - a) / b;
  return -0.5 * z * z;
}

double AbcPrior::draw(Rng& rng) const {
  switch (kind) {
    case PriorKind::kUniform: return rng.uniform(a, b);
    case PriorKind::kLogUniform: return rng.uniform(std::log(a), std::log(b));
    case PriorKind::kNormal: return a + b * standard_normal(rng);
  }
  return a;
}

double standard_normal(Rng& rng) {
  for (;;) {
    const double u = 2.0 * rng.uniform() - 1.0, v = 2.0 * rng.uniform() - 1.0;
    const double s = u * u + v * v;
    if (s > 0.0 && s < 1.0) return u * std::sqrt(-2.0 * std::log(s) / s);
  }
}

std::vector<double> weighted_covariance(const std::vector<std::vector<double>>& points, const std::vector<double>& weights) {
  const std::size_t d = points.empty() ? 0 : points[0].size();
  std::vector<double> mean(d, 0.0), cov(d * d, 0.0);
  for (std::size_t i = 0; i < points.size(); ++i)
    for (std::size_t k = 0; k < d; ++k) mean[k] += weights[i] * points[i][k];
  for (std::size_t i = 0; i < points.size(); ++i)
    for (std::size_t r = 0; r < d; ++r)
      for (std::size_t c = 0; c < d; ++c)
        cov[r * d + c] += weights[i] * (points[i][r] - mean[r]) * (points[i][c] - mean[c]);
  return cov;
}

AbcKernel::AbcKernel(std::vector<std::vector<double>> ancestors, std::vector<double> weights,
                     std::vector<double> covariance, const std::vector<double>& floor_variance)
    : d_(static_cast<int>(floor_variance.size())),
      ancestors_(std::move(ancestors)),
      weights_(std::move(weights)),
      covariance_(std::move(covariance)) {
  if (ancestors_.empty() || weights_.size() != ancestors_.size() ||
      covariance_.size() != static_cast<std::size_t>(d_) * d_)
    throw std::invalid_argument("AbcKernel: ancestors, weights and covariance disagree");
  double total = 0.0;
  for (double w : weights_) cumulative_.push_back(total += w);
  std::vector<double> c = covariance_;
  // A population that collapsed onto a point or a line has no (full) covariance: widen it a little, more each
  // time, until it is positive definite.
  for (int attempt = 0; !cholesky(c, d_, cholesky_); ++attempt) {
    if (attempt > 30) throw std::runtime_error("AbcKernel: the covariance cannot be made positive definite");
    const double grow = std::pow(100.0, attempt);
    for (int k = 0; k < d_; ++k) c[k * d_ + k] = covariance_[k * d_ + k] + floor_variance[k] * grow;
  }
}

AbcKernel AbcKernel::from_population(std::vector<std::vector<double>> ancestors, std::vector<double> weights,
                                     const std::vector<double>& floor_variance) {
  std::vector<double> cov = weighted_covariance(ancestors, weights);
  for (double& x : cov) x *= 2.0;
  return AbcKernel(std::move(ancestors), std::move(weights), std::move(cov), floor_variance);
}

std::vector<double> AbcKernel::propose(Rng& rng, const std::function<bool(const std::vector<double>&)>& inside) const {
  std::vector<double> z(d_), x(d_);
  for (int draw = 0; draw < kMaxDraws; ++draw) {
    // An ancestor by weight: the first whose cumulative weight exceeds a uniform draw.
    const double u = rng.uniform() * cumulative_.back();
    const std::size_t j = std::min<std::size_t>(
        static_cast<std::size_t>(std::upper_bound(cumulative_.begin(), cumulative_.end(), u) - cumulative_.begin()),
        ancestors_.size() - 1);
    for (int k = 0; k < d_; ++k) z[k] = standard_normal(rng);
    for (int r = 0; r < d_; ++r) {
      double s = ancestors_[j][r];
      for (int k = 0; k <= r; ++k) s += cholesky_[r * d_ + k] * z[k];
      x[r] = s;
    }
    if (inside(x)) return x;
  }
  throw std::runtime_error(fmt::format("the kernel drew {} proposals outside the prior's support in a row", kMaxDraws));
}

double AbcKernel::log_mixture_density(const std::vector<double>& x) const {
  // log sum_j w_j exp(-m_j^2 / 2), m_j = |L^-1 (x - x_j)| (forward substitution), by log-sum-exp.
  std::vector<double> terms(ancestors_.size());
  std::vector<double> y(d_);
  double top = -kInf;
  for (std::size_t j = 0; j < ancestors_.size(); ++j) {
    double m2 = 0.0;
    for (int r = 0; r < d_; ++r) {
      double s = x[r] - ancestors_[j][r];
      for (int k = 0; k < r; ++k) s -= cholesky_[r * d_ + k] * y[k];
      y[r] = s / cholesky_[r * d_ + r];
      m2 += y[r] * y[r];
    }
    terms[j] = weights_[j] > 0.0 ? std::log(weights_[j]) - 0.5 * m2 : -kInf;
    top = std::max(top, terms[j]);
  }
  if (top == -kInf) return -kInf;
  double sum = 0.0;
  for (double t : terms) sum += std::exp(t - top);
  return top + std::log(sum);
}

AbcResult abc_smc(const AbcOptions& o, AbcModel& model) {
  check(o);
  const int d = static_cast<int>(o.priors.size());
  const int n = o.population;
  // A generation stops short after this many proposals: it could then accept at most min_acceptance of them.
  const std::int64_t max_proposals =
      std::max<std::int64_t>(n, static_cast<std::int64_t>(std::ceil(static_cast<double>(n) / o.min_acceptance)));
  const int min_batch = o.min_batch > 0 ? o.min_batch : std::max(1, n / 4);
  const std::vector<double> floors = floor_variances(o.priors);
  auto values_of = [&](const std::vector<double>& coordinates) {
    std::vector<double> theta(d);
    for (int k = 0; k < d; ++k) theta[k] = o.priors[k].value(coordinates[k]);
    return theta;
  };
  auto inside = [&](const std::vector<double>& coordinates) {
    for (int k = 0; k < d; ++k)
      if (!o.priors[k].contains(coordinates[k])) return false;
    return model.valid(values_of(coordinates));
  };

  AbcResult result;
  std::vector<std::vector<double>> previous;  // the last complete generation's coordinates
  for (int t = 0; t < o.generations; ++t) {
    AbcGeneration g;
    g.index = t;
    std::optional<AbcKernel> kernel;
    if (t > 0) {
      const AbcGeneration& last = result.generations.back();
      std::vector<double> distances, weights;
      for (const AbcParticle& p : last.particles) {
        distances.push_back(p.distance);
        weights.push_back(p.weight);
      }
      g.epsilon = percentile(distances, o.quantile);  // Del Moral et al. 2012, as the issue defines it
      kernel.emplace(AbcKernel::from_population(previous, weights, floors));
    }
    std::vector<std::vector<double>> accepted_coordinates;
    std::vector<std::vector<double>> batch_coordinates;
    while (g.accepted < n && g.evaluated < max_proposals) {
      // How many to propose: enough to reach the population at the acceptance seen so far in this generation
      // (the previous generation's before any, which is usually higher: the next batch corrects it), at least
      // min_batch; a function of counts alone, so that the same proposals are evaluated on any machine.
      double rate = 1.0;
      if (t > 0) {
        rate = g.evaluated > 0 ? static_cast<double>(g.accepted) / static_cast<double>(g.evaluated)
                               : result.generations.back().acceptance_rate;
        rate = std::max(rate, o.min_acceptance);
      }
      std::int64_t size = static_cast<std::int64_t>(std::ceil((n - g.accepted) / rate));
      size = std::min(std::max<std::int64_t>(size, t == 0 ? n - g.accepted : min_batch), max_proposals - g.evaluated);
      std::vector<AbcProposal> batch;
      batch_coordinates.clear();
      for (std::int64_t i = 0; i < size; ++i) {
        AbcProposal p;
        p.generation = t;
        p.index = g.evaluated + i;
        p.seed = stream_seed(o.seed, kModelStream, t, p.index);
        Rng rng(stream_seed(o.seed, kProposalStream, t, p.index));
        std::vector<double> x;
        if (kernel) {
          x = kernel->propose(rng, inside);
        } else {
          x.resize(d);
          int draw = 0;
          do {
            if (++draw > kMaxDraws)
              throw std::runtime_error(fmt::format("{} draws from the prior in a row gave no valid parameters", kMaxDraws));
            for (int k = 0; k < d; ++k) x[k] = o.priors[k].draw(rng);
          } while (!inside(x));
        }
        p.theta = values_of(x);
        batch_coordinates.push_back(std::move(x));
        batch.push_back(std::move(p));
      }
      std::vector<AbcEvaluation> out(batch.size());
      if (!model.evaluate(batch, g.epsilon, out)) {
        result.stopped = true;
        result.stop_reason = "stopped";
        return result;
      }
      ++g.batches;
      for (std::size_t i = 0; i < batch.size(); ++i) {
        const AbcEvaluation& e = out[i];
        g.runs += e.runs;
        g.runs_saved += e.runs_saved;
        g.cpu_s += e.cpu_s;
        if (g.accepted < n && e.complete && e.distance <= g.epsilon) {
          g.particles.push_back({batch[i].index, batch[i].theta, 0.0, e.distance, e.simulated});
          accepted_coordinates.push_back(batch_coordinates[i]);
          ++g.accepted;
          g.proposed = batch[i].index + 1;
        }
      }
      g.evaluated += static_cast<std::int64_t>(batch.size());
      if (o.on_progress) o.on_progress({t, o.generations, g.epsilon, g.evaluated, g.accepted, n, g.runs});
    }
    g.complete = g.accepted == n;
    if (!g.complete) g.proposed = g.evaluated;
    g.acceptance_rate = g.proposed > 0 ? static_cast<double>(g.accepted) / static_cast<double>(g.proposed) : 0.0;
    if (g.complete) importance_weights(g, accepted_coordinates, o.priors, kernel ? &*kernel : nullptr);
    result.generations.push_back(std::move(g));
    if (!result.generations.back().complete) {
      result.stop_reason = "min_acceptance";
      return result;
    }
    result.posterior = t;
    previous = std::move(accepted_coordinates);
  }
  result.stop_reason = "generations";
  return result;
}

double weighted_quantile(const std::vector<double>& values, const std::vector<double>& weights, double p) {
  if (values.empty() || values.size() != weights.size()) throw std::invalid_argument("weighted_quantile: no values");
  std::vector<std::size_t> order(values.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return values[a] < values[b]; });
  double total = 0.0;
  for (double w : weights) total += w;
  double cumulative = 0.0;
  for (std::size_t i : order) {
    cumulative += weights[i];
    if (cumulative >= p * total * (1.0 - 1e-12)) return values[i];
  }
  return values[order.back()];
}

}  // namespace stigmergy
