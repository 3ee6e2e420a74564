// Experiment files (TOML): a base scenario, factors, a design and seeded replicates (issue 10). Every value a
// factor takes is checked by override_scenario, the same code a scenario file's key goes through, so that a
// factor's problems read exactly like a scenario file's, with the experiment file's line.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <cstdlib>
#include <map>
#include <set>
#include <vector>

#include <fmt/format.h>

#include "io/experiment_file.hpp"
#include "io/key_checks.hpp"
#include "io/toml_reader.hpp"

namespace stigmergy {

namespace {

// Checks one value of a factor by setting it over the base scenario: the messages of a scenario file's key,
// naming the experiment file and the value's line.
void check_value(const Experiment& e, const std::string& key, const KeyValue& value, int line, ProblemList& problems) {
  (void)check_key_value(e.scenario, e.source, key, value, line, problems);
}

// A range's point at `unit` in [0, 1], mapped to [from, to] (exactly the ends at 0 and 1) and rounded to 12
// significant digits, so that the levels are the decimals a person would write (0.07, not
// 0.06999999999999999) and design.csv shows the values the runs used.
double range_value(const Factor& f, double unit) {
  if (unit <= 0.0) return f.from;
  if (unit >= 1.0) return f.to;
  const double x = f.scale == FactorScale::kLog ? f.from * std::pow(f.to / f.from, unit) : f.from + (f.to - f.from) * unit;
  return std::strtod(fmt::format("{:.12g}", x).c_str(), nullptr);
}

void read_range(const toml::table& range, const std::string& key, Factor& f, ProblemList& problems) {
  TomlReader r(range, key, problems);
  f.is_range = true;
  f.from = f.to = std::nan("");
  r.read("from", f.from);
  r.read("to", f.to);
  r.read("levels", f.levels);
  std::string scale = "linear";
  r.read("scale", scale);
  r.reject_unknown();
  for (const char* k : {"from", "to"})
    if (!range.contains(k)) problems.add(key + "." + k, "missing", "a range needs from and to" + line_of(range));
  if (scale == "log") f.scale = FactorScale::kLog;
  else if (scale != "linear")
    problems.add(key + ".scale", fmt::format("\"{}\"", scale), "one of linear, log" + line_of(*range.get("scale")));
  if (range.contains("from") && range.contains("to") && std::isfinite(f.from) && std::isfinite(f.to)) {
    if (f.scale == FactorScale::kLog && !(f.from > 0.0 && f.to > 0.0))
      problems.add(key, fmt::format("from {} to {}", f.from, f.to), "a log scale needs from and to above 0" + line_of(range));
    if (f.from == f.to) problems.add(key, fmt::format("from {} to {}", f.from, f.to), "from and to must differ" + line_of(range));
  } else if (range.contains("from") && range.contains("to")) {
    problems.add(key, fmt::format("from {} to {}", f.from, f.to), "from and to must be finite numbers" + line_of(range));
  }
  if (range.contains("levels") && (f.levels < 2 || f.levels > kMaxLevels))
    problems.add(key + ".levels", fmt::format("{}", f.levels),
                 fmt::format("must be an integer in [2, {}]", kMaxLevels) + line_of(*range.get("levels")));
}

// Each value listed more than once, reported once with its count, at its first repeat: a line per value, not
// per pair of equal values (1,000 equal values were 499,500 lines), found in n log n.
void report_repeated_values(const Factor& f, const std::string& fkey, ProblemList& problems) {
  // The values' indices in KeyValue's order (by type, then value), equal values by their place in the list;
  // a NaN, never equal to itself, is left out (the scenario's own check refuses it).
  std::vector<std::size_t> order;
  for (std::size_t k = 0; k < f.values.size(); ++k) {
    const double* d = std::get_if<double>(&f.values[k]);
    if (!d || !std::isnan(*d)) order.push_back(k);
  }
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return f.values[a] < f.values[b]; });
  struct Repeat {
    std::size_t first, second, count;
  };
  std::vector<Repeat> repeats;
  for (std::size_t at = 0; at < order.size();) {
    std::size_t end = at + 1;
    while (end < order.size() && f.values[order[end]] == f.values[order[at]]) ++end;
    if (end - at > 1) repeats.push_back({order[at], order[at + 1], end - at});
    at = end;
  }
  std::sort(repeats.begin(), repeats.end(), [](const Repeat& a, const Repeat& b) { return a.second < b.second; });
  for (const Repeat& r : repeats)
    problems.add(fmt::format("{}.values[{}]", fkey, r.second + 1), to_string(f.values[r.second]),
                 fmt::format("is listed {} (first as values[{}]): give each value once (line {})",
                             r.count == 2 ? std::string("twice") : fmt::format("{} times", r.count), r.first + 1,
                             f.value_lines[r.second]));
}

// A product of counts as a decimal, exactly (a grid of 64 factors of 10,000 values has 10^256 points), for
// the message that refuses it.
std::string exact_product(const std::vector<std::size_t>& counts) {
  std::vector<std::uint32_t> digits{1};  // base 10^9, least significant first
  for (const std::size_t n : counts) {
    // n is at most a factor's 10,000 values (or 640,001 points of one-at-a-time): no product overflows.
    std::uint64_t carry = 0;
    for (std::uint32_t& d : digits) {
      const std::uint64_t x = static_cast<std::uint64_t>(d) * n + carry;
      d = static_cast<std::uint32_t>(x % 1000000000u);
      carry = x / 1000000000u;
    }
    for (; carry > 0; carry /= 1000000000u) digits.push_back(static_cast<std::uint32_t>(carry % 1000000000u));
  }
  std::string out = fmt::format("{}", digits.back());
  for (std::size_t i = digits.size() - 1; i-- > 0;) out += fmt::format("{:09}", digits[i]);
  return out;
}

}  // namespace

Experiment parse_experiment_table(const toml::table& root, const std::string& path, const std::string& base_dir) {
  Experiment e;
  e.source = path;
  e.name = std::filesystem::path(path).stem().string();
  ProblemList problems(path);
  TomlReader top(root, "", problems);
  top.read("name", e.name);
  std::string scenario_file, design = "grid", seed_rule = "common", report = "sweep";
  top.read("scenario", scenario_file);
  top.read("design", design);
  top.read("replicates", e.replicates);
  std::uint64_t seed = 1;
  top.read("seed", seed);
  std::optional<int> max_minutes;
  if (root.contains("max_minutes")) {
    int m = 0;
    top.read("max_minutes", m);
    max_minutes = m;
  }
  top.read("seed_rule", seed_rule);
  top.read("report", report);
  top.read("claims", e.claims);
  const toml::array* factors = top.array("factor");
  const toml::table* morris = top.table("morris");
  top.reject_unknown();

  auto where = [&](const char* key) { return root.contains(key) ? line_of(*root.get(key)) : std::string(); };
  if (design == "grid") e.design = DesignKind::kGrid;
  else if (design == "one-at-a-time") e.design = DesignKind::kOneAtATime;
  else if (design == "morris") e.design = DesignKind::kMorris;
  else problems.add("design", fmt::format("\"{}\"", design), "one of grid, one-at-a-time, morris" + where("design"));
  if (seed_rule == "common") e.seed_rule = SeedRule::kCommon;
  else if (seed_rule == "reproduce") e.seed_rule = SeedRule::kReproduce;
  else problems.add("seed_rule", fmt::format("\"{}\"", seed_rule), "one of common, reproduce" + where("seed_rule"));
  if (report == "sweep") e.report = ReportKind::kSweep;
  else if (report == "reproduce") e.report = ReportKind::kReproduce;
  else problems.add("report", fmt::format("\"{}\"", report), "one of sweep, reproduce" + where("report"));
  if (e.replicates < 1 || e.replicates > kMaxReplicates)
    problems.add("replicates", fmt::format("{}", e.replicates),
                 fmt::format("must be an integer in [1, {}]", kMaxReplicates) + where("replicates"));
  if (max_minutes && *max_minutes < 1 && !problems.has_key("max_minutes"))  // not after "must be an integer"
    problems.add("max_minutes", fmt::format("{}", *max_minutes), "must be at least 1" + where("max_minutes"));
  if (!problems.empty()) problems.throw_if_any();

  // The base scenario: the file (relative to this one), or the built-in paper scenario; then the
  // experiment's seed and cap.
  if (!scenario_file.empty()) e.scenario = load_named_scenario(scenario_file, base_dir, path, where("scenario"));
  e.scenario.seed = seed;
  if (max_minutes) e.scenario.measure.max_minutes = *max_minutes;
  validate(e.scenario);

  if (morris) {
    TomlReader r(*morris, "morris", problems);
    r.read("trajectories", e.morris_trajectories);
    r.read("levels", e.morris_levels);
    r.reject_unknown();
    if (e.design != DesignKind::kMorris)
      problems.add("morris", "a table", "only for design = \"morris\"" + line_of(*morris));
    if (e.morris_trajectories < 2 || e.morris_trajectories > kMaxTrajectories)
      problems.add("morris.trajectories", fmt::format("{}", e.morris_trajectories),
                   fmt::format("must be an integer in [2, {}] (sigma needs two elementary effects)", kMaxTrajectories) +
                       (morris->contains("trajectories") ? line_of(*morris->get("trajectories")) : line_of(*morris)));
    if (e.morris_levels < 2 || e.morris_levels > kMaxLevels || e.morris_levels % 2 != 0)
      problems.add("morris.levels", fmt::format("{}", e.morris_levels),
                   fmt::format("must be an even integer in [2, {}] (Morris 1991: the step p / (2 (p - 1)) lies on "
                               "the grid only for even p)",
                               kMaxLevels) +
                       (morris->contains("levels") ? line_of(*morris->get("levels")) : line_of(*morris)));
  } else if (e.design == DesignKind::kMorris) {
    problems.add("morris", "missing", "design = \"morris\" needs a [morris] table with trajectories and levels");
  }

  std::set<std::string> keys;
  const std::size_t n_factors = factors ? factors->size() : 0;
  if (n_factors > kMaxFactors)
    problems.add("factor", fmt::format("{} factors", n_factors), fmt::format("at most {}", kMaxFactors));
  for (std::size_t i = 0; i < n_factors && i < kMaxFactors; ++i) {
    const std::string fkey = fmt::format("factor[{}]", i + 1);
    const toml::table* t = (*factors)[i].as_table();
    if (!t) {
      problems.add(fkey, show((*factors)[i]), "must be a table ([[factor]])" + line_of((*factors)[i]));
      continue;
    }
    Factor f;
    f.line = static_cast<int>(t->source().begin.line);
    TomlReader r(*t, fkey, problems);
    r.read("key", f.key);
    r.read("cross", f.cross);
    const toml::array* values = r.array("values");
    const toml::table* range = r.table("range");
    r.reject_unknown();
    if (f.key.empty()) {
      problems.add(fkey + ".key", "missing", "each factor names a scenario key" + line_of(*t));
      continue;
    }
    if (f.key == "seed")
      problems.add(fkey + ".key", "\"seed\"", "the replicates set the seeds; vary `replicates` or the top-level seed" +
                                                  line_of(*t->get("key")));
    if (!keys.insert(f.key).second)
      problems.add(fkey + ".key", fmt::format("\"{}\"", f.key), "is already a factor" + line_of(*t->get("key")));
    if (f.cross && e.design == DesignKind::kGrid)
      problems.add(fkey + ".cross", "true", "only for design = \"morris\" or \"one-at-a-time\" (a grid crosses every "
                                            "factor)" + line_of(*t->get("cross")));
    if (values && range)
      problems.add(fkey, "values and range", "give one of them" + line_of(*t));
    else if (!values && !range)
      problems.add(fkey, "no values", "give values = [...] or range = { from, to, levels }" + line_of(*t));
    const KeyValue base = scenario_value(e.scenario, f.key);
    f.integer = std::holds_alternative<std::int64_t>(base);
    if (values && values->size() > static_cast<std::size_t>(kMaxLevels)) {
      // Checked no further: each value is a scenario's check, and no design has a use for more.
      problems.add(fkey + ".values", fmt::format("{} values", values->size()),
                   fmt::format("at most {}", kMaxLevels) + line_of(*values));
      values = nullptr;
    } else if (values) {
      if (values->empty()) problems.add(fkey + ".values", "[]", "must list at least one value" + line_of(*values));
      for (std::size_t k = 0; k < values->size(); ++k) {
        const toml::node& n = (*values)[k];
        const std::optional<KeyValue> v = to_key_value(n);
        if (!v) {
          problems.add(fmt::format("{}.values[{}]", fkey, k + 1), show(n), "must be a number, string or boolean" + line_of(n));
          continue;
        }
        f.values.push_back(*v);
        f.value_lines.push_back(static_cast<int>(n.source().begin.line));
      }
      report_repeated_values(f, fkey, problems);
    } else if (range) {
      read_range(*range, fkey + ".range", f, problems);
      if (!std::holds_alternative<double>(base) && !f.integer)
        problems.add(fkey + ".range", "a range", fmt::format("{} is not a number: list its values", f.key) + line_of(*range));
      if (e.design == DesignKind::kMorris) {
        if (range->contains("levels"))
          problems.add(fkey + ".range.levels", fmt::format("{}", f.levels),
                       "a Morris design sets the levels in [morris]" + line_of(*range->get("levels")));
        f.levels = e.morris_levels;
      } else if (!range->contains("levels")) {
        problems.add(fkey + ".range", "no levels", "a range needs levels (how many values from `from` to `to`)" +
                                                      line_of(*range));
      }
      if (f.levels >= 2 && f.levels <= kMaxLevels && std::isfinite(f.from) && std::isfinite(f.to)) {
        for (int k = 0; k < f.levels; ++k) {
          const double x = range_value(f, static_cast<double>(k) / (f.levels - 1));
          if (f.integer) f.values.emplace_back(std::in_place_type<std::int64_t>, std::llround(x));
          else f.values.emplace_back(std::in_place_type<double>, x);
          f.value_lines.push_back(static_cast<int>(range->source().begin.line));
        }
        for (int k = 1; k < f.levels; ++k)
          if (f.values[k] == f.values[k - 1]) {
            problems.add(fkey + ".range", fmt::format("from {} to {}, {} levels", f.from, f.to, f.levels),
                         fmt::format("{} takes whole numbers: the levels must round to different values", f.key) +
                             line_of(*range));
            break;
          }
      }
    }
    if (e.design == DesignKind::kMorris && !f.cross && !f.is_range && values)
      problems.add(fkey, f.key,
                   "a Morris design screens numeric ranges: give range = { from, to }, or cross = true to repeat the "
                   "screening at each value" + line_of(*t));
    // Every value through the scenario's own checks.
    if (!problems.has_key(fkey + ".key") && !problems.has_key(fkey + ".range"))
      for (std::size_t k = 0; k < f.values.size(); ++k) check_value(e, f.key, f.values[k], f.value_lines[k], problems);
    e.factors.push_back(std::move(f));
  }
  if (e.design == DesignKind::kMorris &&
      std::none_of(e.factors.begin(), e.factors.end(), [](const Factor& f) { return !f.cross; }))
    problems.add("factor", "none screened", "a Morris design needs at least one factor with a range");
  if (e.claims) {
    auto has = [&](const char* key) {
      return std::any_of(e.factors.begin(), e.factors.end(), [&](const Factor& f) { return f.key == key; });
    };
    if (!has("controller") || !has("robots.count"))
      problems.add("claims", "true", "the paper's claims compare controllers and robot counts: add the factors "
                                     "controller and robots.count" + where("claims"));
  }
  problems.throw_if_any();

  // The design's points, as the product of the counts that make it: a grid multiplies every factor's values;
  // one-at-a-time repeats (1 + the varied values) for each combination of the crossed factors; Morris
  // repeats trajectories x (screened + 1).
  std::vector<std::size_t> counts;
  if (e.design == DesignKind::kGrid) {
    for (const Factor& f : e.factors) counts.push_back(f.values.size());
  } else if (e.design == DesignKind::kOneAtATime) {
    std::size_t varied = 1;
    for (const Factor& f : e.factors) {
      if (f.cross) counts.push_back(f.values.size());
      else varied += f.values.size();
    }
    counts.push_back(varied);
  } else {
    std::size_t screened = 0;
    for (const Factor& f : e.factors) {
      if (f.cross) counts.push_back(f.values.size());
      else ++screened;
    }
    counts.push_back(static_cast<std::size_t>(e.morris_trajectories));
    counts.push_back(screened + 1);
  }
  long long runs = e.replicates;  // saturates just past kMaxRuns: the counts are at most 10,000 each
  for (const std::size_t n : counts) runs = std::min(runs * static_cast<long long>(n), kMaxRuns + 1);
  if (runs > kMaxRuns)
    throw InputError(Problem{path, "replicates", fmt::format("{} x {} design points", e.replicates, exact_product(counts)),
                             fmt::format("at most {} runs in one experiment", kMaxRuns)});
  return e;
}

Experiment parse_experiment(const std::string& text, const std::string& path) {
  return parse_experiment_table(parse_toml_text(text, path), path, std::filesystem::path(path).parent_path().string());
}

Experiment load_experiment(const std::string& path) { return parse_experiment(read_text_file(path), path); }

}  // namespace stigmergy
