// design.csv, runs.csv, points.csv, effects.csv (Morris) and claims.csv of a sweep.
#include "report/sweep_report.hpp"

#include <algorithm>
#include <map>

#include <fmt/format.h>

#include "experiment/morris.hpp"
#include "stigmergy/statistics.hpp"

namespace stigmergy {

namespace {

// Efron and Tibshirani (1993) advise 1000 or more resamples for a percentile interval's 2.5% points.
constexpr int kEffectsResamples = 2000;
constexpr std::uint64_t kEffectsStream = 0xeffec7;  // apart from every simulation stream

std::string num(double x) { return result_number(x); }
std::string num(std::optional<double> x) { return x ? num(*x) : ""; }

std::string factor_header(const Experiment& e) {
  std::string out;
  for (const Factor& f : e.factors) out += "," + csv_field(f.key);
  return out;
}

std::string factor_values(const DesignPoint& p) {
  std::string out;
  for (const KeyValue& v : p.values) out += "," + csv_field(to_string(v));
  return out;
}

// The summary of one point's runs: the minutes to one cluster, right-censored at the cap (SPEC 6).
struct PointStats {
  int runs = 0, completed = 0;
  std::optional<double> median;
  Interval median_ci;
  RestrictedMean rmst;
  double final_clusters_mean = 0.0;
};

PointStats point_stats(const std::vector<const SweepRun*>& runs, int cap) {
  PointStats st;
  std::vector<Observation> obs;
  double clusters = 0.0;
  for (const SweepRun* run : runs) {
    const SweepRun& r = *run;
    const bool done = r.minutes_to_single_cluster.has_value();
    obs.push_back({done ? static_cast<double>(*r.minutes_to_single_cluster) : static_cast<double>(r.clusters.size() - 1),
                   done});
    st.completed += done ? 1 : 0;
    clusters += r.clusters.back();
  }
  st.runs = static_cast<int>(runs.size());
  const KaplanMeier km = kaplan_meier(obs);
  st.median = km_median(km);
  st.median_ci = km_median_ci(km);
  st.rmst = restricted_mean(km, cap);
  st.final_clusters_mean = runs.empty() ? 0.0 : clusters / static_cast<double>(runs.size());
  return st;
}

PointStats point_stats(const std::vector<SweepRun>& runs, int cap) {
  std::vector<const SweepRun*> all;
  for (const SweepRun& r : runs) all.push_back(&r);
  return point_stats(all, cap);
}

// The metrics of Morris's screening, per design point (issue 10: the restricted mean and the share completed
// at least; the mean final clusters tells apart settings where no run completes).
struct Metric {
  const char* name;
  double (*of)(const PointStats&);
};
constexpr Metric kMetrics[] = {
    {"rmst_minutes", [](const PointStats& s) { return s.rmst.mean; }},
    {"share_completed", [](const PointStats& s) { return s.runs ? static_cast<double>(s.completed) / s.runs : 0.0; }},
    {"final_clusters", [](const PointStats& s) { return s.final_clusters_mean; }},
};

std::string design_csv(const Experiment& e, const Design& d) {
  std::string out = "point";
  if (e.design == DesignKind::kOneAtATime) out += ",varied";
  if (e.design == DesignKind::kMorris) out += ",stratum,trajectory,varied";
  out += factor_header(e) + "\n";
  for (const DesignPoint& p : d.points) {
    out += fmt::format("{}", p.index);
    if (e.design == DesignKind::kOneAtATime) out += "," + (p.varied < 0 ? std::string("base") : csv_field(e.factors[p.varied].key));
    if (e.design == DesignKind::kMorris)
      out += fmt::format(",{},{},{}", p.stratum, p.trajectory,
                         p.varied < 0 ? std::string("start") : csv_field(e.factors[p.varied].key));
    out += factor_values(p) + "\n";
  }
  return out;
}

std::string runs_csv(const Experiment& e, const Design& d, const SweepRuns& runs) {
  std::string out = "point,replicate,seed" + factor_header(e) +
                    ",minutes_to_single_cluster,completed,minutes_recorded,final_clusters,final_largest_cluster,"
                    "pickups,drops,contacts\n";
  for (const DesignPoint& p : d.points)
    for (const SweepRun& r : runs[p.index])
      fmt::format_to(std::back_inserter(out), "{},{},{}{},{},{},{},{},{},{},{},{}\n", p.index, r.replicate, r.seed,
                     factor_values(p),
                     r.minutes_to_single_cluster ? fmt::format("{}", *r.minutes_to_single_cluster) : "",
                     r.minutes_to_single_cluster ? 1 : 0, r.clusters.size() - 1, r.clusters.back(), r.largest.back(),
                     r.counters.pickups, r.counters.drops, r.counters.wall_contacts + r.counters.robot_contacts);
  return out;
}

std::string points_csv(const Experiment& e, const Design& d, const std::vector<PointStats>& stats) {
  std::string out = "point" + factor_header(e) +
                    ",runs,completed,share_completed,median_minutes,median_ci_low,median_ci_high,rmst_minutes,"
                    "rmst_ci_low,rmst_ci_high,rmst_tau_minutes,final_clusters_mean\n";
  for (const DesignPoint& p : d.points) {
    const PointStats& s = stats[p.index];
    fmt::format_to(std::back_inserter(out), "{}{},{},{},{},{},{},{},{},{},{},{},{}\n", p.index, factor_values(p),
                   s.runs, s.completed, num(s.runs ? static_cast<double>(s.completed) / s.runs : 0.0), num(s.median),
                   num(s.median_ci.low), num(s.median_ci.high), num(s.rmst.mean), num(s.rmst.ci_low),
                   num(s.rmst.ci_high), num(s.rmst.tau), num(s.final_clusters_mean));
  }
  return out;
}

std::string effects_csv(const Experiment& e, const Design& d, const std::vector<PointStats>& stats) {
  std::string out;
  for (const Factor& f : e.factors)
    if (f.cross) out += csv_field(f.key) + ",";
  out += "factor,metric,r,mu,mu_star,sigma,mu_star_lo,mu_star_hi\n";
  // Points of one stratum, in order: trajectory by trajectory, each step after its start.
  std::map<int, std::vector<const DesignPoint*>> strata;
  for (const DesignPoint& p : d.points) strata[p.stratum].push_back(&p);
  for (const auto& [stratum, points] : strata) {
    std::string prefix;
    for (std::size_t k = 0; k < e.factors.size(); ++k)
      if (e.factors[k].cross) prefix += csv_field(to_string(points.front()->values[k])) + ",";
    for (std::size_t k = 0; k < e.factors.size(); ++k) {
      if (e.factors[k].cross) continue;
      for (std::size_t m = 0; m < std::size(kMetrics); ++m) {
        std::vector<double> y;
        for (const PointStats& st : stats) y.push_back(kMetrics[m].of(st));
        const std::vector<double> effects = morris_effects(d, points, static_cast<int>(k), y);
        Rng rng(mix_seed(mix_seed(e.scenario.seed, kEffectsStream, static_cast<std::uint64_t>(stratum)), k, m));
        const ElementaryEffects ee = elementary_effects(effects, kEffectsResamples, rng);
        fmt::format_to(std::back_inserter(out), "{}{},{},{},{},{},{},{},{}\n", prefix, csv_field(e.factors[k].key),
                       kMetrics[m].name, ee.r, num(ee.mu), num(ee.mu_star), num(ee.sigma), num(ee.mu_star_lo),
                       num(ee.mu_star_hi));
      }
    }
  }
  return out;
}

bool is_numeric(const KeyValue& v) {
  return std::holds_alternative<double>(v) || std::holds_alternative<std::int64_t>(v);
}
double numeric(const KeyValue& v) {
  if (const auto* d = std::get_if<double>(&v)) return *d;
  return static_cast<double>(std::get<std::int64_t>(v));
}

// The values of factor f in the order the figures draw them: a numeric factor's sorted, a categorical one's in
// their listed order (placed at x = 0, 1, 2, ...); one-at-a-time adds the base point's value.
std::vector<KeyValue> drawn_values(const Experiment& e, const Design& d, int f) {
  std::vector<KeyValue> values = e.factors[f].values;
  if (e.design == DesignKind::kOneAtATime) {
    const KeyValue base = d.points.front().values[f];
    if (std::find(values.begin(), values.end(), base) == values.end()) values.push_back(base);
  }
  if (std::all_of(values.begin(), values.end(), is_numeric))
    std::stable_sort(values.begin(), values.end(),
                     [](const KeyValue& a, const KeyValue& b) { return numeric(a) < numeric(b); });
  return values;
}

// The runs at each value of factor f, pooled by group: group -> per drawn value -> runs, groups in the order
// of their first point. `group_of` names a point's group ("" leaves the point out).
struct Pooled {
  std::vector<std::string> groups;
  std::map<std::string, std::vector<std::vector<const SweepRun*>>> runs;
};
template <typename GroupOf>
Pooled pool_runs(const Design& d, const SweepRuns& runs, int f, const std::vector<KeyValue>& values,
                 const GroupOf& group_of) {
  Pooled out;
  for (const DesignPoint& p : d.points) {
    const std::string group = group_of(p);
    if (group.empty()) continue;
    auto [it, fresh] = out.runs.try_emplace(group, values.size());
    if (fresh) out.groups.push_back(group);
    const std::size_t v = std::find(values.begin(), values.end(), p.values[f]) - values.begin();
    for (const SweepRun& r : runs[p.index]) it->second[v].push_back(&r);
  }
  return out;
}

constexpr const char* kResponseHeader =
    "factor,value,x,group,runs,completed,share_completed,median_minutes,median_ci_low,median_ci_high,"
    "rmst_minutes,rmst_ci_low,rmst_ci_high\n";

// The rows of response.csv's columns for factor f, one per group and value with runs.
void response_rows(std::string& out, const Experiment& e, int f, const std::vector<KeyValue>& values,
                   const Pooled& pooled) {
  const int cap = e.scenario.measure.max_minutes;
  const bool numeric_factor = std::all_of(values.begin(), values.end(), is_numeric);
  for (const std::string& group : pooled.groups)
    for (std::size_t v = 0; v < values.size(); ++v) {
      const std::vector<const SweepRun*>& at = pooled.runs.at(group)[v];
      if (at.empty()) continue;
      const PointStats st = point_stats(at, cap);
      fmt::format_to(std::back_inserter(out), "{},{},{},{},{},{},{},{},{},{},{},{},{}\n", csv_field(e.factors[f].key),
                     csv_field(to_string(values[v])), numeric_factor ? num(numeric(values[v])) : fmt::format("{}", v),
                     csv_field(group), st.runs, st.completed,
                     num(st.runs ? static_cast<double>(st.completed) / st.runs : 0.0), num(st.median),
                     num(st.median_ci.low), num(st.median_ci.high), num(st.rmst.mean), num(st.rmst.ci_low),
                     num(st.rmst.ci_high));
    }
}

// The response to each factor, for the figures: the runs at each of its values pooled into one survival
// summary. Grid: one line per combination of the other categorical factors, the other numeric factors
// pooled (a main effect); one-at-a-time: the factor's points and the base point.
std::string response_csv(const Experiment& e, const Design& d, const SweepRuns& runs) {
  std::string out = kResponseHeader;
  const int n = static_cast<int>(e.factors.size());
  for (int f = 0; f < n; ++f) {
    const std::vector<KeyValue> values = drawn_values(e, d, f);
    // Groups: the combination of the other categorical factors (grid), or the single line (one-at-a-time).
    const Pooled pooled = pool_runs(d, runs, f, values, [&](const DesignPoint& p) {
      if (e.design == DesignKind::kOneAtATime && p.varied != f && p.varied != -1) return std::string();
      std::string group;
      if (e.design == DesignKind::kGrid) {
        for (int k = 0; k < n; ++k) {
          if (k == f || is_numeric(p.values[k])) continue;
          if (!group.empty()) group += "; ";  // no comma: gnuplot reads the group from response.csv
          group += e.factors[k].key + " = " + to_string(p.values[k]);
        }
      }
      if (group.empty()) group = e.design == DesignKind::kOneAtATime ? "others at the scenario's values" : "all";
      return group;
    });
    response_rows(out, e, f, values, pooled);
  }
  return out;
}

// A grid's main effects, ranked: each factor's restricted mean to the cap at each of its values, with the runs
// of every other value of every other factor pooled, and the range of those means. The restricted mean is
// the metric because a grid has no elementary effects: it is Morris's first metric (rmst_minutes), defined
// at every value even where no median is reached, and its range is in minutes. The two factors ranked first
// (with two values or more) make the interaction figure.
struct MainEffect {
  int factor = 0;
  double range = 0.0;
  std::size_t fastest = 0, slowest = 0;  // indices into the drawn values
  std::vector<double> rmst;              // per drawn value
};

std::vector<MainEffect> main_effects(const Experiment& e, const Design& d, const SweepRuns& runs) {
  std::vector<MainEffect> out;
  for (int f = 0; f < static_cast<int>(e.factors.size()); ++f) {
    const std::vector<KeyValue> values = drawn_values(e, d, f);
    const Pooled pooled = pool_runs(d, runs, f, values, [](const DesignPoint&) { return std::string("all"); });
    MainEffect m;
    m.factor = f;
    for (const std::vector<const SweepRun*>& at : pooled.runs.at("all"))
      m.rmst.push_back(point_stats(at, e.scenario.measure.max_minutes).rmst.mean);
    m.fastest = std::min_element(m.rmst.begin(), m.rmst.end()) - m.rmst.begin();
    m.slowest = std::max_element(m.rmst.begin(), m.rmst.end()) - m.rmst.begin();
    m.range = m.rmst[m.slowest] - m.rmst[m.fastest];
    out.push_back(std::move(m));
  }
  std::stable_sort(out.begin(), out.end(), [](const MainEffect& a, const MainEffect& b) { return a.range > b.range; });
  return out;
}

std::string main_effects_csv(const Experiment& e, const Design& d, const std::vector<MainEffect>& effects) {
  std::string out =
      "rank,factor,levels,rmst_range_minutes,fastest_value,fastest_rmst_minutes,slowest_value,slowest_rmst_minutes\n";
  for (std::size_t r = 0; r < effects.size(); ++r) {
    const MainEffect& m = effects[r];
    const std::vector<KeyValue> values = drawn_values(e, d, m.factor);
    fmt::format_to(std::back_inserter(out), "{},{},{},{},{},{},{},{}\n", r + 1, csv_field(e.factors[m.factor].key),
                   values.size(), num(m.range), csv_field(to_string(values[m.fastest])), num(m.rmst[m.fastest]),
                   csv_field(to_string(values[m.slowest])), num(m.rmst[m.slowest]));
  }
  return out;
}

// The interaction of the two factors ranked first (with two values or more each): the response to the first
// at each value of the second, one group per value of the second ("KEY = value"), the runs of every other
// factor pooled; response.csv's columns, so that the same figure code draws it. Empty when fewer than two
// factors have two values.
std::string interaction_csv(const Experiment& e, const Design& d, const SweepRuns& runs,
                            const std::vector<MainEffect>& effects) {
  std::vector<int> top;
  for (const MainEffect& m : effects)
    if (top.size() < 2 && drawn_values(e, d, m.factor).size() >= 2) top.push_back(m.factor);
  if (top.size() < 2) return {};
  const int a = top[0], b = top[1];
  const std::vector<KeyValue> values = drawn_values(e, d, a), lines = drawn_values(e, d, b);
  std::string out = kResponseHeader;
  // Groups in the drawn order of the second factor's values, not in the order of the points.
  Pooled pooled = pool_runs(d, runs, a, values, [&](const DesignPoint& p) {
    return e.factors[b].key + " = " + to_string(p.values[b]);
  });
  pooled.groups.clear();
  for (const KeyValue& w : lines) pooled.groups.push_back(e.factors[b].key + " = " + to_string(w));
  response_rows(out, e, a, values, pooled);
  return out;
}

int factor_index(const Experiment& e, const std::string& key) {
  for (std::size_t k = 0; k < e.factors.size(); ++k)
    if (e.factors[k].key == key) return static_cast<int>(k);
  return -1;
}

std::string claims_csv(const Experiment& e, const Design& d, const SweepRuns& runs) {
  const int c = factor_index(e, "controller"), r = factor_index(e, "robots.count");
  std::vector<int> others;
  for (int k = 0; k < static_cast<int>(e.factors.size()); ++k)
    if (k != c && k != r) others.push_back(k);
  std::string out = "group";
  for (int k : others) out += "," + csv_field(e.factors[k].key);
  out += ",claim,setting,verdict,figure,ci\n";
  // Groups in the order of their first point: the combinations of the other factors.
  std::vector<std::vector<int>> groups;
  std::map<std::vector<std::string>, std::size_t> group_of;
  for (const DesignPoint& p : d.points) {
    std::vector<std::string> key;
    for (int k : others) key.push_back(to_string(p.values[k]));
    const auto [it, fresh] = group_of.emplace(key, groups.size());
    if (fresh) groups.emplace_back();
    groups[it->second].push_back(p.index);
  }
  for (std::size_t g = 0; g < groups.size(); ++g) {
    const DesignPoint& first = d.points[groups[g].front()];
    std::string values;
    for (int k : others) values += "," + csv_field(to_string(first.values[k]));
    const std::vector<SettingRuns> settings = reproduce_settings(e, d, runs, groups[g]);
    for (const ClaimResult& claim : paper_claims(e.scenario, e.replicates, settings))
      fmt::format_to(std::back_inserter(out), "{}{},{},{},{},{},{}\n", g, values, claim.id, csv_field(claim.setting),
                     csv_field(claim.verdict), csv_field(claim.figure), csv_field(claim.ci));
  }
  return out;
}

}  // namespace

std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string out = "\"";
  for (char ch : text) {
    if (ch == '"') out += '"';
    out += ch;
  }
  return out + "\"";
}

std::vector<SettingRuns> reproduce_settings(const Experiment& e, const Design& d, const SweepRuns& runs,
                                            const std::vector<int>& points) {
  const int c = factor_index(e, "controller"), r = factor_index(e, "robots.count");
  std::vector<SettingRuns> settings;
  for (const ReproduceSetting& setting : reproduce_design()) {
    SettingRuns s;
    s.setting = setting;
    for (int index : points) {
      const DesignPoint& p = d.points[index];
      const std::string controller = c >= 0 ? to_string(p.values[c]) : e.scenario.controller;
      const int robots = r >= 0 ? static_cast<int>(std::get<std::int64_t>(p.values[r])) : e.scenario.robots.count;
      if (controller != setting.controller || robots != setting.robots) continue;
      s.ran = true;
      for (const SweepRun& run : runs[index]) {
        ReproduceRun out;
        static_cast<SweepRun&>(out) = run;
        out.controller = controller;
        out.robots = robots;
        s.runs.push_back(std::move(out));
      }
      break;
    }
    settings.push_back(std::move(s));
  }
  return settings;
}

SweepFiles make_sweep_files(const Experiment& e, const Design& d, const SweepRuns& runs) {
  std::vector<PointStats> stats;
  for (const DesignPoint& p : d.points) stats.push_back(point_stats(runs[p.index], e.scenario.measure.max_minutes));
  SweepFiles f;
  f.design_csv = design_csv(e, d);
  f.runs_csv = runs_csv(e, d, runs);
  f.points_csv = points_csv(e, d, stats);
  if (e.design == DesignKind::kMorris) f.effects_csv = effects_csv(e, d, stats);
  else f.response_csv = response_csv(e, d, runs);
  if (e.design == DesignKind::kGrid) {
    const std::vector<MainEffect> effects = main_effects(e, d, runs);
    f.main_effects_csv = main_effects_csv(e, d, effects);
    f.interaction_csv = interaction_csv(e, d, runs, effects);
  }
  if (e.claims) f.claims_csv = claims_csv(e, d, runs);
  return f;
}

}  // namespace stigmergy
