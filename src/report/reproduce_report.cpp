// The result files of a reproduce sweep: per-run table, per-minute curves, survival summary, pairwise
// comparisons and the verdicts on the paper's four claims (SPEC 7).
#include "report/reproduce_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include <fmt/format.h>

#include "stigmergy/outputs.hpp"
#include "stigmergy/rng.hpp"
#include "stigmergy/statistics.hpp"

namespace stigmergy {

namespace {

// Percentile intervals need their 2.5% points steady: Efron and Tibshirani (1993) advise 1000 or more resamples.
constexpr int kBootstrapResamples = 2000;
constexpr std::uint64_t kBootstrapStream = 0xb007;  // apart from every simulation stream
// Claims 1 and 2: "about 4 times", "more than 4 times" (paper section 4), read as a ratio above 4.
constexpr double kClaimedSpeedup = 4.0;
// Claim 3, "only slightly faster", "the benefit is insignificant": the two times are within a factor 1.5 of
// each other (1.5 is halfway from no gain to the 2x of two robots that never meet), an equivalence margin.
constexpr double kSlightFactor = 1.5;
// Claim 4 (Fig. 5, two immune robots): the median curve at 6, 11 and 16 minutes against the paper's words.
// "most pucks are in small clusters": many clusters, none larger than about a fifth of the 49 pucks;
// "a small number of relatively large clusters": 2 to 6 clusters, the largest at least a quarter of them;
// "a single cluster is formed in the end": one.
constexpr int kClaim4SmallMinute = 6, kClaim4FewMinute = 11, kClaim4OneMinute = 16;
constexpr int kSmallMinClusters = 8, kSmallMaxLargest = 10;
constexpr int kFewMinClusters = 2, kFewMaxClusters = 6, kFewMinLargest = 12;

std::string num(double x) { return result_number(x); }
std::string num(std::optional<double> x) { return x ? num(*x) : ""; }

// The same rounding in JSON, so the two files agree; null for none or an open bound.
nlohmann::ordered_json jnum(double x) {
  if (!std::isfinite(x)) return nullptr;
  return std::strtod(fmt::format("{:.6g}", x).c_str(), nullptr);
}
nlohmann::ordered_json jnum(std::optional<double> x) { return x ? jnum(*x) : nullptr; }

// Numbers for people (claims.md).
std::string show(double x) {
  if (std::isinf(x)) return "∞";
  return fmt::format("{:.3g}", x);
}
std::string show_p(double p) { return p < 1e-4 ? fmt::format("{:.1e}", p) : fmt::format("{:.2g}", p); }

struct SettingStats {
  const SettingRuns* runs = nullptr;
  std::vector<Observation> observations;
  std::vector<double> ranked_times;  // Mann-Whitney values: censored runs tied, after every finished one
  KaplanMeier km;
  std::optional<double> median;
  Interval median_ci;
  RestrictedMean rmst;
  int completed = 0;
};

SettingStats stats_of(const SettingRuns& s, int cap) {
  SettingStats st;
  st.runs = &s;
  for (const ReproduceRun& r : s.runs) {
    const bool done = r.minutes_to_single_cluster.has_value();
    const double t = done ? *r.minutes_to_single_cluster : static_cast<double>(r.clusters.size() - 1);
    st.observations.push_back({t, done});
    st.ranked_times.push_back(done ? t : cap + 0.5);
    st.completed += done ? 1 : 0;
  }
  st.km = kaplan_meier(st.observations);
  st.median = km_median(st.km);
  st.median_ci = km_median_ci(st.km);
  st.rmst = restricted_mean(st.km, cap);
  return st;
}

struct Comparison {
  const SettingStats* a = nullptr;  // the one expected slower: the ratio is a / b
  const SettingStats* b = nullptr;
  RatioInterval ratio;  // point estimate, an interval when a median is not reached
  RatioInterval ci;
  LogRank log_rank_test;
  MannWhitney mann_whitney_test;
};

struct Pair {
  const char* a_controller;
  int a_robots;
  const char* b_controller;
  int b_robots;
};
// The comparisons the claims need (SPEC 7), slower-expected first.
constexpr Pair kPairs[] = {
    {"random", 1, "rules", 1},  {"random", 2, "rules", 2},  {"random", 1, "immune", 1}, {"random", 2, "immune", 2},
    {"rules", 1, "immune", 1},  {"rules", 2, "immune", 2},  {"random", 1, "random", 2}, {"rules", 1, "rules", 2},
    {"immune", 1, "immune", 2},
};

std::string label(const ReproduceSetting& s) {
  return fmt::format("{} {}", s.controller, s.robots == 1 ? "1 robot" : fmt::format("{} robots", s.robots));
}

// Values of every run at one minute, a finished run holding its final record.
std::vector<double> values_at(const SettingRuns& s, int minute, bool largest) {
  std::vector<double> v;
  for (const ReproduceRun& r : s.runs) {
    const std::vector<int>& series = largest ? r.largest : r.clusters;
    v.push_back(series[std::min<std::size_t>(minute, series.size() - 1)]);
  }
  return v;
}

double mean(const std::vector<double>& v) {
  double sum = 0.0;
  for (double x : v) sum += x;
  return v.empty() ? 0.0 : sum / static_cast<double>(v.size());
}

std::string runs_csv(const std::vector<SettingRuns>& settings) {
  std::string out =
      "controller,robots,run,seed,minutes_to_single_cluster,completed,minutes_recorded,final_clusters,"
      "final_largest_cluster,pickups,drops,contacts\n";
  for (const SettingRuns& s : settings)
    for (const ReproduceRun& r : s.runs)
      fmt::format_to(std::back_inserter(out), "{},{},{},{},{},{},{},{},{},{},{},{}\n", r.controller, r.robots,
                     r.replicate, r.seed,
                     r.minutes_to_single_cluster ? fmt::format("{}", *r.minutes_to_single_cluster) : "",
                     r.minutes_to_single_cluster ? 1 : 0, r.clusters.size() - 1, r.clusters.back(),
                     r.largest.back(), r.counters.pickups, r.counters.drops,
                     r.counters.wall_contacts + r.counters.robot_contacts);
  return out;
}

// The figures' thin lines: the paper's Figs. 6 and 7 show four experiments per setting.
constexpr int kSampleRuns = 4;

std::string sample_runs_csv(const std::vector<SettingRuns>& settings) {
  std::string out = "controller,robots,run,minute,clusters,largest_cluster\n";
  for (const SettingRuns& s : settings)
    for (std::size_t k = 0; k < s.runs.size() && k < kSampleRuns; ++k) {
      const ReproduceRun& r = s.runs[k];
      for (std::size_t m = 0; m < r.clusters.size(); ++m)
        fmt::format_to(std::back_inserter(out), "{},{},{},{},{},{}\n", r.controller, r.robots, r.replicate, m,
                       r.clusters[m], r.largest[m]);
      out += "\n";  // gnuplot breaks the line between runs
    }
  return out;
}

std::string curves_csv(const std::vector<SettingRuns>& settings) {
  std::string out =
      "controller,robots,minute,running,clusters_mean,clusters_median,clusters_p10,clusters_p90,"
      "largest_mean,largest_median,largest_p10,largest_p90\n";
  for (const SettingRuns& s : settings) {
    std::size_t last = 0;
    for (const ReproduceRun& r : s.runs) last = std::max(last, r.clusters.size() - 1);
    for (std::size_t m = 0; m <= last && !s.runs.empty(); ++m) {
      int running = 0;
      for (const ReproduceRun& r : s.runs)
        running += !r.minutes_to_single_cluster || static_cast<std::size_t>(*r.minutes_to_single_cluster) > m;
      const std::vector<double> c = values_at(s, static_cast<int>(m), false);
      const std::vector<double> l = values_at(s, static_cast<int>(m), true);
      fmt::format_to(std::back_inserter(out), "{},{},{},{},{},{},{},{},{},{},{},{}\n", s.setting.controller,
                     s.setting.robots, m, running, num(mean(c)), num(percentile(c, 0.5)), num(percentile(c, 0.1)),
                     num(percentile(c, 0.9)), num(mean(l)), num(percentile(l, 0.5)), num(percentile(l, 0.1)),
                     num(percentile(l, 0.9)));
    }
  }
  return out;
}

// One line of claims.md.
struct ClaimRow {
  ClaimRow(std::string id_, std::string claim_, std::string setting_)
      : id(std::move(id_)), claim(std::move(claim_)), setting(std::move(setting_)) {}
  std::string id, claim, setting, figure, ci, test;
  Verdict verdict = Verdict::kInconclusive;
  std::string note;  // appended to the verdict
};

Verdict above(const RatioInterval& ci, double value) {
  if (ci.low > value) return Verdict::kHolds;
  if (ci.high < value) return Verdict::kDoesNotHold;
  return Verdict::kInconclusive;
}

Verdict both(Verdict x, Verdict y) {
  if (x == Verdict::kNotRun || y == Verdict::kNotRun) return Verdict::kNotRun;
  if (x == Verdict::kDoesNotHold || y == Verdict::kDoesNotHold) return Verdict::kDoesNotHold;
  if (x == Verdict::kHolds && y == Verdict::kHolds) return Verdict::kHolds;
  return Verdict::kInconclusive;
}

std::string show_ratio(const RatioInterval& r) {
  if (r.exact()) return show(r.low);
  if (std::isinf(r.high)) return r.low > 0 ? "≥ " + show(r.low) : "unknown";
  if (r.low == 0) return "≤ " + show(r.high);
  return fmt::format("{} to {}", show(r.low), show(r.high));
}
std::string show_ci(const RatioInterval& ci) {
  return fmt::format("[{}, {}{}", show(ci.low), show(ci.high), std::isinf(ci.high) ? ")" : "]");
}
std::string show_tests(const Comparison& c) {
  return fmt::format("log-rank p = {}; Mann-Whitney p = {}", show_p(c.log_rank_test.p), show_p(c.mann_whitney_test.p));
}
// Why a ratio is only a bound: which medians lie beyond the cap.
std::string bound_note(const Comparison& c, int cap) {
  if (!c.a->median && !c.b->median) return fmt::format(" (neither median reached by the {}-min cap)", cap);
  for (const SettingStats* s : {c.a, c.b})
    if (!s->median) return fmt::format(" ({}: median beyond the {}-min cap)", label(s->runs->setting), cap);
  return "";
}

class Report {
 public:
  Report(const Scenario& base, int runs, const std::vector<SettingRuns>& settings)
      : base_(base), runs_(runs), settings_(settings), cap_(base.measure.max_minutes) {
    for (const SettingRuns& s : settings_)
      if (s.ran) stats_.push_back(stats_of(s, cap_));
    for (const Pair& p : kPairs) {
      const SettingStats* a = find(p.a_controller, p.a_robots);
      const SettingStats* b = find(p.b_controller, p.b_robots);
      if (!a || !b) continue;
      Comparison c;
      c.a = a;
      c.b = b;
      c.ratio = median_ratio(a->median, b->median, cap_);
      // A generator per comparison, from the base seed and the two settings: deterministic, and a
      // comparison's interval does not change when another setting is added.
      Rng rng(mix_seed(mix_seed(base_.seed, kBootstrapStream, fnv1a(p.a_controller) + p.a_robots),
                       fnv1a(p.b_controller) + p.b_robots));
      c.ci = bootstrap_median_ratio(a->observations, b->observations, cap_, kBootstrapResamples, rng);
      c.log_rank_test = log_rank(a->observations, b->observations);
      c.mann_whitney_test = mann_whitney(a->ranked_times, b->ranked_times);
      comparisons_.push_back(c);
    }
    make_claims();
  }

  std::vector<ClaimResult> claims() const {
    std::vector<ClaimResult> out;
    for (const ClaimRow& c : claims_) out.push_back({c.id, c.claim, c.setting, c.figure, c.ci, c.test, verdict_text(c)});
    return out;
  }

  ReproduceFiles files() const {
    ReproduceFiles f;
    f.runs_csv = runs_csv(settings_);
    f.curves_csv = curves_csv(settings_);
    f.summary_csv = summary_csv();
    f.comparisons_csv = comparisons_csv();
    f.summary_json = summary_json().dump(2) + "\n";
    f.claims_md = claims_md();
    f.sample_runs_csv = sample_runs_csv(settings_);
    return f;
  }

 private:
  const SettingStats* find(const std::string& controller, int robots) const {
    for (const SettingStats& s : stats_)
      if (s.runs->setting.controller == controller && s.runs->setting.robots == robots) return &s;
    return nullptr;
  }
  const Comparison* compare(const std::string& a, int ra, const std::string& b, int rb) const {
    for (const Comparison& c : comparisons_)
      if (c.a->runs->setting.controller == a && c.a->runs->setting.robots == ra &&
          c.b->runs->setting.controller == b && c.b->runs->setting.robots == rb)
        return &c;
    return nullptr;
  }
  std::string not_run(std::initializer_list<std::string> controllers) const {
    std::vector<std::string> missing;
    for (const std::string& c : controllers)
      if (!find(c, kReproduceRobots[0]) && std::find(missing.begin(), missing.end(), c) == missing.end())
        missing.push_back(c);
    return fmt::format("{} not registered", fmt::join(missing, ", "));
  }

  void ratio_claim(const std::string& id, const std::string& claim, const std::string& slow, const std::string& fast,
                   int robots, double value) {
    ClaimRow row{id, claim, robots == 1 ? "1 robot" : fmt::format("{} robots", robots)};
    const Comparison* c = compare(slow, robots, fast, robots);
    if (!c) {
      row.verdict = Verdict::kNotRun;
      row.note = not_run({slow, fast});
    } else {
      row.figure = fmt::format("{} / {} = {}{}", slow, fast, show_ratio(c->ratio), bound_note(*c, cap_));
      row.ci = show_ci(c->ci);
      row.test = fmt::format("CI of the median ratio vs {}; {}", show(value), show_tests(*c));
      row.verdict = above(c->ci, value);
    }
    claims_.push_back(row);
  }

  void make_claims() {
    for (int r : kReproduceRobots)
      ratio_claim("1", "Rules 1-5 cluster about 4x faster than the random walk", "random", "rules", r,
                  kClaimedSpeedup);
    for (int r : kReproduceRobots) {
      // Reading (a): random / immune > 4 and immune faster than Rules 1-5.
      ClaimRow row{"2a", "The immune navigator is more than 4x faster than the random walk, and faster than Rules 1-5",
                   r == 1 ? "1 robot" : fmt::format("{} robots", r)};
      const Comparison* x = compare("random", r, "immune", r);
      const Comparison* y = compare("rules", r, "immune", r);
      if (!x || !y) {
        row.verdict = Verdict::kNotRun;
        row.note = not_run({"random", "rules", "immune"});
      } else {
        row.figure = fmt::format("random / immune = {}{}; rules / immune = {}{}", show_ratio(x->ratio),
                                 bound_note(*x, cap_), show_ratio(y->ratio), bound_note(*y, cap_));
        row.ci = fmt::format("{}; {}", show_ci(x->ci), show_ci(y->ci));
        row.test = fmt::format("CIs vs {} and vs 1; random vs immune: {}; rules vs immune: {}", show(kClaimedSpeedup),
                               show_tests(*x), show_tests(*y));
        row.verdict = both(above(x->ci, kClaimedSpeedup), above(y->ci, 1.0));
      }
      claims_.push_back(row);
    }
    for (int r : kReproduceRobots)
      ratio_claim("2b", "The immune navigator is more than 4x faster than Rules 1-5", "rules", "immune", r,
                  kClaimedSpeedup);
    for (std::string_view name : kReproduceControllers) {
      const std::string controller(name);
      ClaimRow row{"3", "Two robots are only slightly faster than one", controller};
      const Comparison* c = compare(controller, 1, controller, 2);
      if (!c) {
        row.verdict = Verdict::kNotRun;
        row.note = not_run({controller});
      } else {
        row.figure = fmt::format("1 robot / 2 robots = {}{}", show_ratio(c->ratio), bound_note(*c, cap_));
        row.ci = show_ci(c->ci);
        row.test = fmt::format("CI of the median ratio within [1/{0}, {0}]; {1}", show(kSlightFactor), show_tests(*c));
        if (c->ci.low > 1.0 / kSlightFactor && c->ci.high < kSlightFactor)
          row.verdict = Verdict::kHolds;
        else if (c->ci.low > kSlightFactor || c->ci.high < 1.0 / kSlightFactor)
          row.verdict = Verdict::kDoesNotHold;
        else
          row.verdict = Verdict::kInconclusive;
      }
      claims_.push_back(row);
    }
    claim_4();
  }

  void claim_4() {
    ClaimRow row{"4", "Two immune robots: small clusters at 6 min, a few large ones at 11, one at 16 (Fig. 5)",
                 "immune 2 robots"};
    const SettingStats* s = find("immune", 2);
    if (!s) {
      row.verdict = Verdict::kNotRun;
      row.note = not_run({"immune"});
      claims_.push_back(row);
      return;
    }
    struct Check {
      int minute;
      bool ok;
      std::string text, band;
    };
    std::vector<Check> checks;
    for (int m : {kClaim4SmallMinute, kClaim4FewMinute, kClaim4OneMinute}) {
      const std::vector<double> c = values_at(*s->runs, m, false), l = values_at(*s->runs, m, true);
      const double clusters = percentile(c, 0.5), largest = percentile(l, 0.5);
      bool ok = false;
      if (m == kClaim4SmallMinute) ok = clusters >= kSmallMinClusters && largest <= kSmallMaxLargest;
      if (m == kClaim4FewMinute)
        ok = clusters >= kFewMinClusters && clusters <= kFewMaxClusters && largest >= kFewMinLargest;
      if (m == kClaim4OneMinute) ok = clusters == 1.0;
      checks.push_back({m, ok, fmt::format("{} min: {} clusters, largest {}", m, show(clusters), show(largest)),
                        fmt::format("{} min: {} to {} clusters", m, show(percentile(c, 0.1)), show(percentile(c, 0.9)))});
    }
    std::vector<std::string> texts, bands, failed;
    for (const Check& c : checks) {
      texts.push_back(c.text);
      bands.push_back(c.band);
      if (!c.ok) failed.push_back(fmt::format("{} min", c.minute));
    }
    row.figure = "median curve: " + fmt::format("{}", fmt::join(texts, "; "));
    row.ci = "10-90%: " + fmt::format("{}", fmt::join(bands, "; "));
    row.test = fmt::format(
        "median curve vs the description: >= {} clusters and largest <= {} at {} min; {}-{} clusters and largest "
        ">= {} at {} min; 1 cluster at {} min",
        kSmallMinClusters, kSmallMaxLargest, kClaim4SmallMinute, kFewMinClusters, kFewMaxClusters, kFewMinLargest,
        kClaim4FewMinute, kClaim4OneMinute);
    if (cap_ < kClaim4OneMinute) {
      row.verdict = Verdict::kInconclusive;
      row.note = fmt::format("the cap, {} min, ends before minute {}", cap_, kClaim4OneMinute);
    } else if (failed.empty()) {
      row.verdict = Verdict::kHolds;
    } else {
      row.verdict = Verdict::kDoesNotHold;
      row.note = fmt::format("differs at {}", fmt::join(failed, ", "));
    }
    claims_.push_back(row);
  }

  std::string summary_csv() const {
    std::string out =
        "controller,robots,runs,completed,median_minutes,median_ci_low,median_ci_high,rmst_minutes,rmst_ci_low,"
        "rmst_ci_high,rmst_tau_minutes\n";
    for (const SettingStats& s : stats_)
      fmt::format_to(std::back_inserter(out), "{},{},{},{},{},{},{},{},{},{},{}\n", s.runs->setting.controller,
                     s.runs->setting.robots, s.observations.size(), s.completed, num(s.median),
                     num(s.median_ci.low), num(s.median_ci.high), num(s.rmst.mean), num(s.rmst.ci_low),
                     num(s.rmst.ci_high), num(s.rmst.tau));
    return out;
  }

  std::string comparisons_csv() const {
    std::string out =
        "a_controller,a_robots,b_controller,b_robots,median_ratio,median_ratio_low,median_ratio_high,"
        "ratio_ci_low,ratio_ci_high,logrank_chi2,logrank_p,mannwhitney_u,mannwhitney_p\n";
    for (const Comparison& c : comparisons_)
      fmt::format_to(std::back_inserter(out), "{},{},{},{},{},{},{},{},{},{},{},{},{}\n",
                     c.a->runs->setting.controller, c.a->runs->setting.robots, c.b->runs->setting.controller,
                     c.b->runs->setting.robots, c.ratio.exact() ? num(c.ratio.low) : "", num(c.ratio.low),
                     num(c.ratio.high), num(c.ci.low), num(c.ci.high), num(c.log_rank_test.chi2),
                     num(c.log_rank_test.p), num(c.mann_whitney_test.u_a), num(c.mann_whitney_test.p));
    return out;
  }

  nlohmann::ordered_json summary_json() const {
    nlohmann::ordered_json j;
    auto& design = j["design"];
    design["controllers"] = nlohmann::ordered_json::array();
    for (std::string_view c : kReproduceControllers) design["controllers"].push_back(std::string(c));
    design["robots"] = kReproduceRobots;
    design["runs"] = runs_;
    design["seed"] = base_.seed;
    design["max_minutes"] = cap_;
    design["not_run"] = nlohmann::ordered_json::array();
    for (const SettingRuns& s : settings_)
      if (!s.ran) design["not_run"].push_back({{"controller", s.setting.controller}, {"robots", s.setting.robots}});
    j["methods"] = {
        {"time", "minutes to the first record with one cluster of all pucks; runs at the cap are right-censored"},
        {"median", "Kaplan-Meier median: the first time S(t) <= 0.5; null when not reached by the cap"},
        {"median_ci", "95%, Brookmeyer-Crowley inversion of log-log transformed pointwise intervals with "
                      "Greenwood's variance; null bound: not reached"},
        {"rmst", "restricted mean survival time up to the cap, 95% normal interval, variance of Klein and "
                 "Moeschberger eq. 4.5.2"},
        {"median_ratio", "median(a) / median(b); an interval [low, high] when a median is not reached (it lies "
                         "beyond the cap); null high: unbounded"},
        {"ratio_ci", fmt::format("95% percentile bootstrap of the runs, {} resamples, seeded from the base seed",
                                 kBootstrapResamples)},
        {"logrank", "two-sample log-rank chi-square, 1 degree of freedom"},
        {"mann_whitney", "U of a vs b with mid-ranks; censored runs tied with each other after every finished run; "
                         "normal approximation with tie and continuity corrections"},
        {"percentiles", "linear interpolation between order statistics (Hyndman and Fan type 7, R's default)"}};
    j["scenario"] = design_scenario_json(base_, true);
    auto& settings = j["settings"] = nlohmann::ordered_json::array();
    for (const SettingStats& s : stats_) {
      nlohmann::ordered_json e;
      e["controller"] = s.runs->setting.controller;
      e["robots"] = s.runs->setting.robots;
      e["runs"] = s.observations.size();
      e["completed"] = s.completed;
      e["median_minutes"] = jnum(s.median);
      e["median_ci"] = {jnum(s.median_ci.low), jnum(s.median_ci.high)};
      e["rmst_minutes"] = jnum(s.rmst.mean);
      e["rmst_ci"] = {jnum(s.rmst.ci_low), jnum(s.rmst.ci_high)};
      e["rmst_tau_minutes"] = jnum(s.rmst.tau);
      settings.push_back(e);
    }
    auto& comparisons = j["comparisons"] = nlohmann::ordered_json::array();
    for (const Comparison& c : comparisons_) {
      nlohmann::ordered_json e;
      e["a"] = {{"controller", c.a->runs->setting.controller}, {"robots", c.a->runs->setting.robots}};
      e["b"] = {{"controller", c.b->runs->setting.controller}, {"robots", c.b->runs->setting.robots}};
      e["median_ratio"] = {{"low", jnum(c.ratio.low)}, {"high", jnum(c.ratio.high)}};
      e["ratio_ci"] = {jnum(c.ci.low), jnum(c.ci.high)};
      e["logrank"] = {{"chi2", jnum(c.log_rank_test.chi2)}, {"p", jnum(c.log_rank_test.p)}};
      e["mann_whitney"] = {{"u", jnum(c.mann_whitney_test.u_a)}, {"p", jnum(c.mann_whitney_test.p)}};
      comparisons.push_back(e);
    }
    auto& claims = j["claims"] = nlohmann::ordered_json::array();
    for (const ClaimRow& c : claims_)
      claims.push_back({{"claim", c.id},
                        {"text", c.claim},
                        {"setting", c.setting},
                        {"figure", c.figure},
                        {"ci", c.ci},
                        {"test", c.test},
                        {"verdict", verdict_text(c)}});
    return j;
  }

  static std::string verdict_text(const ClaimRow& c) {
    if (c.verdict == Verdict::kNotRun) return fmt::format("inconclusive (not run: {})", c.note);
    if (c.note.empty()) return to_string(c.verdict);
    return fmt::format("{} ({})", to_string(c.verdict), c.note);
  }

  std::string claims_md() const {
    std::string out = "# The paper's claims, tested\n\n";
    fmt::format_to(std::back_inserter(out),
                   "Tsankova et al. (2005), section 4, as listed in SPEC section 7. {} runs per setting, cap {} "
                   "minutes (runs at the cap are right-censored), base seed {}, scenario \"{}\". Times are "
                   "Kaplan-Meier medians of the minutes to one cluster; a ratio a / b above 1 means b is faster.\n\n",
                   runs_, cap_, base_.seed, base_.name);
    out += "| claim | setting | our figure | 95% CI | test | verdict |\n|---|---|---|---|---|---|\n";
    for (const ClaimRow& c : claims_) {
      auto cell = [](const std::string& s) { return s.empty() ? std::string("-") : s; };
      fmt::format_to(std::back_inserter(out), "| {} {} | {} | {} | {} | {} | {} |\n", c.id, c.claim, c.setting,
                     cell(c.figure), cell(c.ci), cell(c.test), verdict_text(c));
    }
    fmt::format_to(std::back_inserter(out), R"md(
How the verdicts are made:
- Ratio claims (1, 2a, 2b): the claim "a / b > x" holds when the 95% interval of the ratio of medians lies above x,
  does not hold when it lies below, and is inconclusive otherwise. "About 4 times" (claim 1) is read as at least 4.
  Claim 2 is read both ways: (a) random / immune > 4 and rules / immune > 1; (b) rules / immune > 4.
- Claim 3: "only slightly faster" holds when the interval of median(1 robot) / median(2 robots) lies within
  [1/{0}, {0}], does not hold when it lies wholly outside, and is inconclusive otherwise.
- Claim 4: the median curve of the two-robot immune runs at 6, 11 and 16 minutes against the criteria in the
  test column; finished runs hold their final value.
- The interval of a ratio is a percentile bootstrap of the runs ({1} resamples, seeded). A median not reached by
  the cap is only known to lie beyond it, so its ratios are bounds ("≥"), and the interval stays open on that side.
- The log-rank and Mann-Whitney p-values (censored runs tied after every finished one) are a second opinion on
  whether the two settings differ at all; they do not set the verdict.
- A controller that is not registered makes the claims that need it "inconclusive (not run)".
)md",
                   show(kSlightFactor), kBootstrapResamples);
    return out;
  }

  const Scenario& base_;
  int runs_;
  const std::vector<SettingRuns>& settings_;
  int cap_;
  std::vector<SettingStats> stats_;
  std::vector<Comparison> comparisons_;
  std::vector<ClaimRow> claims_;
};

}  // namespace

std::string result_number(double x) {
  if (std::isnan(x)) return "";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  return fmt::format("{:.6g}", x);
}

std::vector<ClaimResult> paper_claims(const Scenario& base, int runs, const std::vector<SettingRuns>& settings) {
  return Report(base, runs, settings).claims();
}

std::uint64_t fnv1a(std::string_view text) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : text) h = (h ^ c) * 0x100000001b3ULL;
  return h;
}

const char* to_string(Verdict v) {
  switch (v) {
    case Verdict::kHolds: return "holds";
    case Verdict::kDoesNotHold: return "does not hold";
    case Verdict::kInconclusive: return "inconclusive";
    case Verdict::kNotRun: return "inconclusive (not run)";
  }
  return "?";
}

nlohmann::ordered_json design_scenario_json(const Scenario& base, bool with_source) {
  Scenario s = base;
  s.controller = "immune";  // so that to_json includes the network, which the immune settings use
  nlohmann::ordered_json j = to_json(s);
  j.erase("controller");
  j["robots"].erase("count");
  if (!with_source) {
    j.erase("source");
    j["network"].erase("source");
  }
  return j;
}

ReproduceFiles make_reproduce_files(const Scenario& base, int runs, const std::vector<SettingRuns>& settings) {
  return Report(base, runs, settings).files();
}

}  // namespace stigmergy
