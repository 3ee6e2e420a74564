// The designs of an experiment (issue 10): the full factorial, one factor at a time, and Morris's (1991)
// elementary-effects screening; the seeds of the runs; the scenario of a point.
#include <algorithm>
#include <numeric>

#include "stigmergy/reproduce.hpp"
#include "stigmergy/rng.hpp"
#include "stigmergy/sweep.hpp"

namespace stigmergy {

namespace {

constexpr std::uint64_t kCommonSeedStream = 0x5eed;   // replicate seeds under common random numbers
constexpr std::uint64_t kMorrisStream = 0x3022155;    // the Morris trajectories, apart from every run's stream

bool same_value(const KeyValue& a, const KeyValue& b) {
  const auto number = [](const KeyValue& v) -> std::optional<double> {
    if (const auto* d = std::get_if<double>(&v)) return *d;
    if (const auto* i = std::get_if<std::int64_t>(&v)) return static_cast<double>(*i);
    return std::nullopt;
  };
  const auto x = number(a), y = number(b);
  if (x && y) return *x == *y;
  return a == b;
}

// Every combination of the given factors' values, the last factor fastest (nested loops in file order).
std::vector<std::vector<int>> combinations(const std::vector<const Factor*>& factors) {
  std::vector<std::vector<int>> out;
  std::vector<int> index(factors.size(), 0);
  for (;;) {
    out.push_back(index);
    int k = static_cast<int>(factors.size()) - 1;
    while (k >= 0 && ++index[k] == static_cast<int>(factors[k]->values.size())) index[k--] = 0;
    if (k < 0) return out;
  }
}

}  // namespace

Design make_design(const Experiment& e) {
  Design d;
  const int n = static_cast<int>(e.factors.size());
  auto add = [&](DesignPoint p) {
    p.index = static_cast<int>(d.points.size());
    if (p.unit.empty()) p.unit.assign(n, 0.0);
    d.points.push_back(std::move(p));
  };
  switch (e.design) {
    case DesignKind::kGrid: {
      std::vector<const Factor*> all;
      for (const Factor& f : e.factors) all.push_back(&f);
      for (const std::vector<int>& c : combinations(all)) {
        DesignPoint p;
        for (int k = 0; k < n; ++k) p.values.push_back(e.factors[k].values[c[k]]);
        add(std::move(p));
      }
      break;
    }
    case DesignKind::kOneAtATime: {
      // The base point, then each factor across its values with the others at the scenario's; a value equal to
      // the scenario's own is the base point, run once. A crossed factor (cross = true, e.g. the controller) is
      // not varied alone: the whole one-at-a-time design repeats at each of its values, as Morris's strata do.
      std::vector<const Factor*> crossed;
      std::vector<int> crossed_index;
      for (int k = 0; k < n; ++k)
        if (e.factors[k].cross) {
          crossed.push_back(&e.factors[k]);
          crossed_index.push_back(k);
        }
      for (const std::vector<int>& stratum : combinations(crossed)) {
        DesignPoint base;
        for (const Factor& f : e.factors) base.values.push_back(scenario_value(e.scenario, f.key));
        for (std::size_t c = 0; c < crossed.size(); ++c)
          base.values[crossed_index[c]] = crossed[c]->values[stratum[c]];
        add(base);
        for (int k = 0; k < n; ++k) {
          if (e.factors[k].cross) continue;
          for (const KeyValue& v : e.factors[k].values) {
            if (same_value(v, base.values[k])) continue;
            DesignPoint p = base;
            p.values[k] = v;
            p.varied = k;
            add(std::move(p));
          }
        }
      }
      break;
    }
    case DesignKind::kMorris: {
      // Morris (1991): on a p-level grid of the unit cube, each trajectory starts at a random point and moves
      // one factor at a time, in a random order, by delta = p / (2 (p - 1)) up or down, so that each step
      // gives one elementary effect. On grid indices the step is p / 2 and a base index lies in [0, p / 2),
      // so both ends stay on the grid. The crossed factors repeat the same trajectories at each of their values.
      const int p = e.morris_levels, half = p / 2;
      d.morris_delta = static_cast<double>(p) / (2.0 * (p - 1));
      std::vector<const Factor*> crossed;
      std::vector<int> crossed_index, screened;
      for (int k = 0; k < n; ++k) {
        if (e.factors[k].cross) {
          crossed.push_back(&e.factors[k]);
          crossed_index.push_back(k);
        } else {
          screened.push_back(k);
        }
      }
      const std::vector<std::vector<int>> strata = combinations(crossed);
      std::vector<std::vector<int>> starts;  // per trajectory: the grid index of each factor at the start
      std::vector<std::vector<int>> orders;  // per trajectory: the order in which factors move
      for (int t = 0; t < e.morris_trajectories; ++t) {
        Rng rng(mix_seed(e.scenario.seed, kMorrisStream, static_cast<std::uint64_t>(t)));
        std::vector<int> start(n, 0);
        for (int k : screened) {
          const int b = static_cast<int>(rng.below(static_cast<std::uint64_t>(half)));
          start[k] = rng.coin() ? b : b + half;  // up from b, or down from b + p / 2
        }
        std::vector<int> order = screened;
        for (int i = static_cast<int>(order.size()) - 1; i > 0; --i)  // Fisher-Yates
          std::swap(order[i], order[rng.below(static_cast<std::uint64_t>(i) + 1)]);
        starts.push_back(std::move(start));
        orders.push_back(std::move(order));
      }
      for (std::size_t s = 0; s < strata.size(); ++s) {
        for (int t = 0; t < e.morris_trajectories; ++t) {
          std::vector<int> at = starts[t];
          for (std::size_t step = 0; step <= screened.size(); ++step) {
            DesignPoint pt;
            pt.trajectory = t;
            pt.stratum = static_cast<int>(s);
            if (step > 0) {
              const int k = orders[t][step - 1];
              at[k] = at[k] < half ? at[k] + half : at[k] - half;
              pt.varied = k;
            }
            pt.unit.assign(n, 0.0);
            for (int k = 0; k < n; ++k) {
              if (e.factors[k].cross) continue;
              pt.unit[k] = static_cast<double>(at[k]) / (p - 1);
            }
            for (int k = 0; k < n; ++k) {
              const auto c = std::find(crossed_index.begin(), crossed_index.end(), k);
              pt.values.push_back(c != crossed_index.end() ? e.factors[k].values[strata[s][c - crossed_index.begin()]]
                                                           : e.factors[k].values[at[k]]);
            }
            add(std::move(pt));
          }
        }
      }
      break;
    }
  }
  return d;
}

Scenario point_scenario(const Experiment& e, const DesignPoint& point) {
  std::vector<KeyOverride> overrides;
  for (std::size_t k = 0; k < e.factors.size(); ++k) {
    const Factor& f = e.factors[k];
    int line = f.line;
    for (std::size_t v = 0; v < f.values.size(); ++v)
      if (f.values[v] == point.values[k] && v < f.value_lines.size()) line = f.value_lines[v];
    overrides.push_back({f.key, point.values[k], line});
  }
  return overrides.empty() ? e.scenario : override_scenario(e.scenario, overrides, e.source);
}

std::uint64_t common_seed(std::uint64_t seed, int replicate) {
  return mix_seed(seed, kCommonSeedStream, static_cast<std::uint64_t>(replicate));
}

std::uint64_t run_seed(const Experiment& e, const Scenario& s, int replicate) {
  switch (e.seed_rule) {
    case SeedRule::kCommon:
      return common_seed(e.scenario.seed, replicate);
    case SeedRule::kReproduce:
      return reproduce_seed(e.scenario.seed, s.controller, s.robots.count, replicate);
  }
  return 0;
}

}  // namespace stigmergy
