// particles.csv, generations.csv, posterior.csv, posterior_summary.csv and calibrated.toml of a calibration.
#include "report/calibration_results.hpp"

#include <cmath>
#include <cstdlib>

#include <fmt/format.h>

#include "report/reproduce_report.hpp"
#include "report/sweep_report.hpp"
#include "io/scenario_toml.hpp"
#include "stigmergy/error.hpp"

namespace stigmergy {

namespace {

// calibrated.toml's values: a posterior median is known to a few digits at best.
constexpr int kCalibratedDigits = 4;

std::string num(double x) { return result_number(x); }

std::string particles_header(const Calibration& c) {
  std::string out = "generation,particle,weight,distance";
  for (const CalibrationParameter& p : c.parameters) out += "," + csv_field(p.key);
  for (const CalibrationTarget& t : c.targets) out += "," + csv_field(t.name);
  return out + "\n";
}

void particle_rows(std::string& out, const AbcGeneration& g) {
  for (std::size_t i = 0; i < g.particles.size(); ++i) {
    const AbcParticle& p = g.particles[i];
    out += fmt::format("{},{},{},{}", g.index, i, num(p.weight), num(p.distance));
    for (double x : p.theta) out += "," + num(x);
    for (double x : p.simulated) out += "," + num(x);
    out += "\n";
  }
}

struct Marginal {
  double median = 0.0, q05 = 0.0, q95 = 0.0, mean = 0.0, sd = 0.0;
};

// The weighted summary of a population's parameter k (`of` = theta) or target k (`of` = simulated).
Marginal marginal(const AbcGeneration& g, std::size_t k, std::vector<double> AbcParticle::*of = &AbcParticle::theta) {
  std::vector<double> values, weights;
  Marginal m;
  for (const AbcParticle& p : g.particles) {
    values.push_back((p.*of)[k]);
    weights.push_back(p.weight);
    m.mean += p.weight * (p.*of)[k];
  }
  for (const AbcParticle& p : g.particles) m.sd += p.weight * ((p.*of)[k] - m.mean) * ((p.*of)[k] - m.mean);
  m.sd = std::sqrt(m.sd);
  m.median = weighted_quantile(values, weights, 0.5);
  m.q05 = weighted_quantile(values, weights, 0.05);
  m.q95 = weighted_quantile(values, weights, 0.95);
  return m;
}

double rounded(const CalibrationParameter& p, double x) {
  if (p.integer) return std::round(x);
  return std::strtod(fmt::format("{:.{}g}", x, kCalibratedDigits).c_str(), nullptr);
}

// `text` as "# " lines of at most 116 characters, broken between words.
std::string comment_block(const std::string& text) {
  std::string out, line;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find(' ', start);
    if (end == std::string::npos) end = text.size();
    const std::string word = text.substr(start, end - start);
    if (!line.empty() && line.size() + 1 + word.size() > 114) {
      out += "# " + line + "\n";
      line.clear();
    }
    line += (line.empty() ? "" : " ") + word;
    start = end + 1;
  }
  if (!line.empty()) out += "# " + line + "\n";
  return out;
}

bool same_network(Network a, Network b) {
  a.name = b.name;
  a.source = b.source;
  return a == b;
}

}  // namespace

std::vector<AbcPrior> calibration_priors(const Calibration& c) {
  std::vector<AbcPrior> priors;
  for (const CalibrationParameter& p : c.parameters)
    priors.push_back({p.scale == FactorScale::kLog ? PriorKind::kLogUniform : PriorKind::kUniform, p.from, p.to});
  return priors;
}

CalibrationFiles make_calibration_files(const Calibration& c, const AbcResult& r) {
  CalibrationFiles f;
  f.particles_csv = particles_header(c);
  for (const AbcGeneration& g : r.generations)
    if (g.complete) particle_rows(f.particles_csv, g);
  const AbcGeneration& post = r.generations.at(static_cast<std::size_t>(r.posterior));
  f.posterior_csv = particles_header(c);
  particle_rows(f.posterior_csv, post);

  f.generations_csv = "generation,epsilon,proposed,accepted,acceptance_rate,ess,complete,runs,runs_saved,cpu_s\n";
  for (const AbcGeneration& g : r.generations)
    f.generations_csv += fmt::format("{},{},{},{},{},{},{},{},{},{:.1f}\n", g.index, num(g.epsilon), g.proposed,
                                     g.accepted, num(g.acceptance_rate), g.complete ? num(g.ess) : "",
                                     g.complete ? 1 : 0, g.runs, g.runs_saved, g.cpu_s);

  f.targets_csv = "target,statistic,setting,minute,observed,scale,median,q05,q95,mean\n";
  for (std::size_t k = 0; k < c.targets.size(); ++k) {
    const CalibrationTarget& t = c.targets[k];
    const Marginal m = marginal(post, k, &AbcParticle::simulated);
    const bool by_minute = t.statistic == Statistic::kClustersAt || t.statistic == Statistic::kLargestAt;
    f.targets_csv += fmt::format(
        "{},{},{},{},{},{},{},{},{},{}\n", csv_field(t.name), to_string(t.statistic),
        csv_field(t.statistic == Statistic::kRatio
                      ? c.settings[t.setting].label + " / " + c.settings[t.denominator].label
                      : c.settings[t.setting].label),
        by_minute ? std::to_string(t.minute) : std::string(), num(t.observed), num(t.scale), num(m.median), num(m.q05),
        num(m.q95), num(m.mean));
  }

  // The scenario at the posterior medians, rounded; should the rounded values not make a scenario together
  // (a combination at an edge of what validates), the medians as they are.
  std::vector<Marginal> marginals;
  f.posterior_summary_csv = "parameter,scale,prior_from,prior_to,median,q05,q95,mean,sd,calibrated\n";
  std::vector<KeyOverride> exact, round;
  for (std::size_t k = 0; k < c.parameters.size(); ++k) {
    const CalibrationParameter& p = c.parameters[k];
    marginals.push_back(marginal(post, k));
    exact.push_back({p.key, parameter_value(p, marginals[k].median), p.line});
    round.push_back({p.key, parameter_value(p, rounded(p, marginals[k].median)), p.line});
  }
  Scenario base = c.scenario;
  base.seed = c.scenario_seed;
  base.measure.max_minutes = c.scenario_max_minutes;
  Scenario calibrated;
  bool was_rounded = true;
  try {
    calibrated = override_scenario(base, round, c.source);
  } catch (const InputError&) {
    calibrated = override_scenario(base, exact, c.source);
    was_rounded = false;
  }
  calibrated.name = c.name + "-calibrated";
  std::map<std::string, std::string> comments;
  std::string lines;
  for (std::size_t k = 0; k < c.parameters.size(); ++k) {
    const CalibrationParameter& p = c.parameters[k];
    const Marginal& m = marginals[k];
    const KeyValue v = was_rounded ? round[k].value : exact[k].value;
    f.posterior_summary_csv += fmt::format("{},{},{},{},{},{},{},{},{},{}\n", csv_field(p.key),
                                           p.scale == FactorScale::kLog ? "log" : "linear", num(p.from), num(p.to),
                                           num(m.median), num(m.q05), num(m.q95), num(m.mean), num(m.sd), to_string(v));
    comments[p.key] = fmt::format("calibrated: the posterior median; 90% interval [{:.3g}, {:.3g}]", m.q05, m.q95);
    lines += fmt::format("#   {} = {}: 90% interval [{:.3g}, {:.3g}], prior [{}, {}]{}\n", p.key, to_string(v), m.q05,
                         m.q95, num(p.from), num(p.to), p.scale == FactorScale::kLog ? " (log-uniform)" : "");
  }
  const bool own_network = !same_network(calibrated.network, default_network());
  for (const CalibrationParameter& p : c.parameters)
    if (p.key.rfind("network.", 0) == 0) comments.erase(p.key);  // in the network file
  f.calibrated_toml =
      comment_block(fmt::format(
          "calibrated.toml: the scenario that `stigmergy calibrate` found for the calibration \"{}\" ({}): each "
          "parameter at its weighted posterior median in generation {} ({} particles, epsilon {}){}; everything else "
          "as the calibration's scenario ({}) has it. The posterior is in posterior.csv and posterior_summary.csv.",
          c.name, c.source, post.index, post.particles.size(), num(post.epsilon),
          was_rounded ? fmt::format(", rounded to {} significant digits", kCalibratedDigits) : std::string(),
          c.scenario_file.empty() ? std::string("the built-in paper scenario") : c.scenario_file)) +
      lines;
  if (own_network) {
    f.calibrated_toml += fmt::format("# The immune network, with the calibrated constants, is in {}.\n", kCalibratedNetworkFile);
    Network n = calibrated.network;
    n.name = c.name + "-calibrated";
    f.calibrated_network_toml =
        fmt::format("# {}: the immune network of {}-calibrated.toml (stigmergy calibrate, \"{}\").\n", kCalibratedNetworkFile,
                    c.name, c.name) +
        network_toml(n);
  }
  f.calibrated_toml += "\n" + scenario_toml(calibrated, own_network ? kCalibratedNetworkFile : "", comments);
  return f;
}

}  // namespace stigmergy
