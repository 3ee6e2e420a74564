// Calibration files (TOML, issue 25): a base scenario, the unknowns as parameters with prior ranges, and the
// paper's pattern as targets. Every value a parameter's range or a target's setting takes is checked by
// override_scenario, the code a scenario file's key goes through, so that its problems read exactly like a
// scenario file's, with the calibration file's line.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <set>

#include <fmt/format.h>

#include "io/calibration_file.hpp"
#include "io/key_checks.hpp"
#include "io/toml_reader.hpp"

namespace stigmergy {

namespace {

constexpr int kMaxReplicates = 100000;
constexpr int kMaxPopulation = 100000;
constexpr int kMaxGenerations = 1000;
constexpr int kMaxParameters = 64;
constexpr int kMaxTargets = 256;
constexpr const char* kStatistics = "median_minutes, ratio, clusters_at, largest_at, share_completed";
// particles.csv's own columns, which a target's name may not take.
constexpr const char* kReservedColumns[] = {"generation", "particle", "weight", "distance"};

// The line of a table's key, or of the table when the key is absent.
std::string line_at(const toml::table& t, const char* key) {
  return t.contains(key) ? line_of(*t.get(key)) : line_of(t);
}

// One value of a key, over the base scenario, with the messages of a scenario file's key.
bool check_value(const Calibration& c, const std::string& key, const KeyValue& value, int line, ProblemList& problems) {
  return check_key_value(c.scenario, c.source, key, value, line, problems);
}

bool is_number(const KeyValue& v) { return std::holds_alternative<double>(v) || std::holds_alternative<std::int64_t>(v); }

bool name_is_safe(const std::string& name) {
  return !name.empty() && std::all_of(name.begin(), name.end(), [](char ch) {
    return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-' || ch == '.';
  });
}

// Keys that a parameter or a setting cannot set: the calibration's own (its seeds; a parameter also its cap, which
// a setting may lower for its own runs), and names.
std::optional<std::string> reserved_key(const std::string& key, bool parameter) {
  if (key == "seed") return "the replicates set the seeds (common random numbers): set the top-level seed";
  if (key == "measure.max_minutes" && parameter)
    return "the cap is the calibration's: set the top-level max_minutes (or a setting's measure.max_minutes)";
  if (key == "name" || key == "source") return "not a model parameter";
  return std::nullopt;
}

class Reader {
 public:
  Reader(const toml::table& root, const std::string& path, const std::string& base_dir)
      : root_(root), base_dir_(base_dir), problems_(path) {
    c_.source = path;
    c_.name = std::filesystem::path(path).stem().string();
  }

  Calibration read() {
    read_top();
    problems_.throw_if_any();  // the scenario and every check below need a sound top level
    load_base_scenario();
    read_parameters();
    read_targets();
    check_parameters_against_settings();
    problems_.throw_if_any();
    return std::move(c_);
  }

 private:
  std::string where(const char* key) const { return line_at(root_, key); }

  void read_top() {
    TomlReader top(root_, "", problems_);
    top.read("name", c_.name);
    top.read("scenario", scenario_file_);
    std::string method = "abc-smc";
    top.read("method", method);
    top.read("seed", seed_);
    top.read("replicates", c_.replicates);
    if (root_.contains("max_minutes")) {
      int m = 0;
      top.read("max_minutes", m);
      max_minutes_ = m;
    }
    const toml::table* abc = top.table("abc");
    parameters_ = top.array("parameter");
    targets_ = top.array("target");
    top.reject_unknown();
    if (method != "abc-smc")
      problems_.add("method", fmt::format("\"{}\"", method), "one of abc-smc" + where("method"));
    if (c_.replicates < 1 || c_.replicates > kMaxReplicates)
      problems_.add("replicates", fmt::format("{}", c_.replicates),
                    fmt::format("must be an integer in [1, {}]", kMaxReplicates) + where("replicates"));
    if (max_minutes_ && *max_minutes_ < 1 && !problems_.has_key("max_minutes"))
      problems_.add("max_minutes", fmt::format("{}", *max_minutes_), "must be at least 1" + where("max_minutes"));
    if (abc) read_abc(*abc);
    if (!parameters_ || parameters_->empty())
      problems_.add("parameter", "none", "a calibration needs at least one [[parameter]] (a scenario key and its range)");
    if (!targets_ || targets_->empty())
      problems_.add("target", "none", "a calibration needs at least one [[target]] (a statistic and its observed value)");
  }

  void read_abc(const toml::table& abc) {
    TomlReader r(abc, "abc", problems_);
    r.read("population", c_.population);
    r.read("generations", c_.generations);
    r.read("quantile", c_.quantile);
    r.read("min_acceptance", c_.min_acceptance);
    r.reject_unknown();
    auto in = [&](const char* key) { return line_at(abc, key); };
    if (!problems_.has_key("abc.population") && (c_.population < 2 || c_.population > kMaxPopulation))
      problems_.add("abc.population", fmt::format("{}", c_.population),
                    fmt::format("must be an integer in [2, {}] (the kernel needs a population's covariance)",
                                kMaxPopulation) + in("population"));
    if (!problems_.has_key("abc.generations") && (c_.generations < 1 || c_.generations > kMaxGenerations))
      problems_.add("abc.generations", fmt::format("{}", c_.generations),
                    fmt::format("must be an integer in [1, {}]", kMaxGenerations) + in("generations"));
    if (!problems_.has_key("abc.quantile") && !(c_.quantile > 0.0 && c_.quantile < 1.0))
      problems_.add("abc.quantile", fmt::format("{}", c_.quantile),
                    "must be a number in (0, 1): epsilon_t is this quantile of generation t-1's accepted distances" +
                        in("quantile"));
    if (!problems_.has_key("abc.min_acceptance") && !(c_.min_acceptance > 0.0 && c_.min_acceptance <= 1.0))
      problems_.add("abc.min_acceptance", fmt::format("{}", c_.min_acceptance),
                    "must be a number in (0, 1]: a generation stops after population / min_acceptance proposals" +
                        in("min_acceptance"));
  }

  // The base scenario: the file (relative to this one), or the built-in paper scenario; then the
  // calibration's seed and cap.
  void load_base_scenario() {
    if (!scenario_file_.empty())
      c_.scenario = load_named_scenario(scenario_file_, base_dir_, c_.source, where("scenario"));
    c_.scenario_file = scenario_file_;
    c_.scenario_seed = c_.scenario.seed;
    c_.scenario_max_minutes = c_.scenario.measure.max_minutes;
    c_.scenario.seed = seed_;
    if (max_minutes_) c_.scenario.measure.max_minutes = *max_minutes_;
    validate(c_.scenario);
  }

  void read_parameters() {
    std::set<std::string> keys;
    const std::size_t n = parameters_ ? parameters_->size() : 0;
    if (n > kMaxParameters)
      problems_.add("parameter", fmt::format("{} parameters", n), fmt::format("at most {}", kMaxParameters));
    for (std::size_t i = 0; i < n && i < kMaxParameters; ++i) {
      const std::string pkey = fmt::format("parameter[{}]", i + 1);
      const toml::table* t = (*parameters_)[i].as_table();
      if (!t) {
        problems_.add(pkey, show((*parameters_)[i]), "must be a table ([[parameter]])" + line_of((*parameters_)[i]));
        continue;
      }
      CalibrationParameter p;
      p.line = static_cast<int>(t->source().begin.line);
      TomlReader r(*t, pkey, problems_);
      r.read("key", p.key);
      const toml::table* range = r.table("range");
      if (t->contains("scale")) {
        std::string misplaced;
        r.read("scale", misplaced);  // known, so that it is reported once, here
        problems_.add(pkey + ".scale", show(*t->get("scale")),
                      "unknown key: a prior's scale goes in its range, range = { from, to, scale = \"log\" }" +
                          line_of(*t->get("scale")));
      }
      r.reject_unknown();
      if (p.key.empty()) {
        problems_.add(pkey + ".key", "missing", "each parameter names a scenario key" + line_of(*t));
        continue;
      }
      const std::string kline = line_at(*t, "key");
      if (const auto why = reserved_key(p.key, true)) {
        problems_.add(pkey + ".key", fmt::format("\"{}\"", p.key), *why + kline);
        continue;
      }
      if (!keys.insert(p.key).second) {
        problems_.add(pkey + ".key", fmt::format("\"{}\"", p.key), "is already a parameter" + kline);
        continue;
      }
      const KeyValue base = scenario_value(c_.scenario, p.key);
      const int key_line = static_cast<int>(t->get("key")->source().begin.line);
      if (const auto* text = std::get_if<std::string>(&base); text && text->empty()) {
        // Not a key of a scenario: the scenario's own message, as a sweep's factor gets it.
        check_value(c_, p.key, KeyValue{range && range->contains("from") ? range->get("from")->value_or(0.0) : 0.0},
                    key_line, problems_);
        continue;
      }
      p.integer = std::holds_alternative<std::int64_t>(base);
      if (!is_number(base)) {
        problems_.add(pkey + ".key", fmt::format("\"{}\"", p.key),
                      fmt::format("{} is not a number: a parameter's prior is a range of numbers", p.key) + kline);
        continue;
      }
      if (!range) {
        problems_.add(pkey + ".range", "missing", "each parameter needs its prior, range = { from, to }" + line_of(*t));
        continue;
      }
      if (read_range(*range, pkey + ".range", p)) {
        const int line = static_cast<int>(range->source().begin.line);
        for (double v : {p.from, p.to}) check_value(c_, p.key, parameter_value(p, v), line, problems_);
      }
      c_.parameters.push_back(std::move(p));
    }
  }

  // False when the range is unusable (its ends are not checked against the scenario then).
  bool read_range(const toml::table& range, const std::string& key, CalibrationParameter& p) {
    TomlReader r(range, key, problems_);
    p.from = p.to = std::nan("");
    r.read("from", p.from);
    r.read("to", p.to);
    std::string scale = "linear";
    r.read("scale", scale);
    r.reject_unknown();
    bool ok = true;
    for (const char* k : {"from", "to"})
      if (!range.contains(k)) {
        problems_.add(key + "." + k, "missing", "a range needs from and to" + line_of(range));
        ok = false;
      }
    if (problems_.has_key(key + ".from") || problems_.has_key(key + ".to")) ok = false;
    if (scale == "log") p.scale = FactorScale::kLog;
    else if (scale != "linear") {
      problems_.add(key + ".scale", fmt::format("\"{}\"", scale), "one of linear, log" + line_of(*range.get("scale")));
      ok = false;
    }
    if (!ok) return false;
    const std::string values = fmt::format("from {} to {}", p.from, p.to);
    if (!std::isfinite(p.from) || !std::isfinite(p.to)) {
      problems_.add(key, values, "from and to must be finite numbers" + line_of(range));
      return false;
    }
    if (!(p.from < p.to)) {
      problems_.add(key, values, "from must be below to (a uniform prior over [from, to])" + line_of(range));
      return false;
    }
    if (p.scale == FactorScale::kLog && !(p.from > 0.0)) {
      problems_.add(key, values, "a log scale needs from and to above 0 (log-uniform over [from, to])" + line_of(range));
      return false;
    }
    if (p.integer && std::floor(p.to) - std::ceil(p.from) < 1.0) {
      problems_.add(key, values,
                    fmt::format("{} takes whole numbers: the range must hold at least two of them", p.key) +
                        line_of(range));
      return false;
    }
    return true;
  }

  // The setting of `key` (target[1].setting): its index in c_.settings, a new one when no target named the same
  // keys and values before; -1 when it has a problem.
  int read_setting(const toml::table& t, const std::string& key) {
    CalibrationSetting s;
    bool ok = true;
    std::map<std::string, std::pair<KeyValue, int>> values;  // by key: sorted, so that the order does not matter
    // Dotted keys (robots.count = 2) are nested tables in TOML: every value under its dotted name.
    std::vector<std::pair<std::string, const toml::node*>> leaves;
    std::function<void(const toml::table&, const std::string&)> flatten = [&](const toml::table& table,
                                                                              const std::string& prefix) {
      for (const auto& [k, node] : table) {
        const std::string name = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
        if (const toml::table* inner = node.as_table()) flatten(*inner, name);
        else leaves.emplace_back(name, &node);
      }
    };
    flatten(t, "");
    for (const auto& [written, leaf] : leaves) {
      const toml::node& node = *leaf;
      const std::string full = written == "robots" ? "robots.count" : written;
      const std::string vkey = key + "." + written;
      const std::optional<KeyValue> v = to_key_value(node);
      if (!v) {
        problems_.add(vkey, show(node), "must be a number, string or boolean (a scenario key's value)" + line_of(node));
        ok = false;
        continue;
      }
      if (const auto why = reserved_key(full, false)) {
        problems_.add(vkey, show(node), *why + line_of(node));
        ok = false;
        continue;
      }
      if (values.count(full)) {
        problems_.add(vkey, show(node), fmt::format("sets {} twice", full) + line_of(node));
        ok = false;
        continue;
      }
      const int line = static_cast<int>(node.source().begin.line);
      if (!check_value(c_, full, *v, line, problems_)) ok = false;
      values.emplace(full, std::make_pair(*v, line));
    }
    if (!ok) return -1;
    std::vector<std::string> parts;
    for (const auto& [k, v] : values) {
      s.values.push_back({k, v.first, v.second});
      parts.push_back(fmt::format("{} = {}", k, to_string(v.first)));
    }
    s.label = parts.empty() ? std::string("the scenario") : fmt::format("{}", fmt::join(parts, ", "));
    for (std::size_t i = 0; i < c_.settings.size(); ++i)
      if (c_.settings[i].label == s.label) return static_cast<int>(i);
    // Together, the keys must make a scenario (robots that fit the arena, say).
    try {
      s.max_minutes = override_scenario(c_.scenario, s.values, c_.source).measure.max_minutes;
    } catch (const InputError& error) {
      for (const Problem& p : error.problems())
        if (!problems_.has_key(p.key)) problems_.add(p.key, p.value, p.allowed + fmt::format(" (in {})", key));
      return -1;
    }
    if (s.max_minutes < 1) {
      problems_.add(key + ".measure.max_minutes", fmt::format("{}", s.max_minutes),
                    "must be at least 1 (the cap of the setting's runs)" + line_of(t));
      return -1;
    }
    c_.settings.push_back(std::move(s));
    setting_sources_.push_back(key + line_of(t));
    return static_cast<int>(c_.settings.size()) - 1;
  }

  void read_targets() {
    std::set<std::string> names;
    const std::size_t n = targets_ ? targets_->size() : 0;
    if (n > kMaxTargets) problems_.add("target", fmt::format("{} targets", n), fmt::format("at most {}", kMaxTargets));
    const int cap = c_.scenario.measure.max_minutes;
    for (std::size_t i = 0; i < n && i < kMaxTargets; ++i) {
      const std::string tkey = fmt::format("target[{}]", i + 1);
      const toml::table* t = (*targets_)[i].as_table();
      if (!t) {
        problems_.add(tkey, show((*targets_)[i]), "must be a table ([[target]])" + line_of((*targets_)[i]));
        continue;
      }
      CalibrationTarget g;
      g.line = static_cast<int>(t->source().begin.line);
      TomlReader r(*t, tkey, problems_);
      std::string statistic;
      r.read("name", g.name);
      r.read("statistic", statistic);
      const toml::table* setting = r.table("setting");
      const toml::table* numerator = r.table("numerator");
      const toml::table* denominator = r.table("denominator");
      r.read("minute", g.minute);
      g.observed = g.scale = std::nan("");
      r.read("observed", g.observed);
      r.read("scale", g.scale);
      r.reject_unknown();
      auto in = [&](const char* key) { return line_at(*t, key); };

      if (g.name.empty()) {
        problems_.add(tkey + ".name", "missing", "each target has a name (its column in particles.csv)" + line_of(*t));
      } else if (!name_is_safe(g.name)) {
        problems_.add(tkey + ".name", fmt::format("\"{}\"", g.name),
                      "letters, digits, '_', '-' and '.' only (a column of particles.csv)" + in("name"));
      } else if (std::find(std::begin(kReservedColumns), std::end(kReservedColumns), g.name) !=
                     std::end(kReservedColumns) ||
                 std::any_of(c_.parameters.begin(), c_.parameters.end(),
                             [&](const CalibrationParameter& p) { return p.key == g.name; })) {
        problems_.add(tkey + ".name", fmt::format("\"{}\"", g.name),
                      "is a column of particles.csv already (generation, particle, weight, distance, a parameter)" +
                          in("name"));
      } else if (!names.insert(g.name).second) {
        problems_.add(tkey + ".name", fmt::format("\"{}\"", g.name), "is already a target's name" + in("name"));
      }

      bool known = true;
      if (statistic == "median_minutes") g.statistic = Statistic::kMedianMinutes;
      else if (statistic == "ratio") g.statistic = Statistic::kRatio;
      else if (statistic == "clusters_at") g.statistic = Statistic::kClustersAt;
      else if (statistic == "largest_at") g.statistic = Statistic::kLargestAt;
      else if (statistic == "share_completed") g.statistic = Statistic::kShareCompleted;
      else {
        known = false;
        if (!problems_.has_key(tkey + ".statistic"))
          problems_.add(tkey + ".statistic", statistic.empty() ? "missing" : fmt::format("\"{}\"", statistic),
                        fmt::format("one of {}", kStatistics) + in("statistic"));
      }
      if (known) read_statistic_keys(*t, tkey, g, setting, numerator, denominator);

      // observed and scale: the distance adds ((simulated - observed) / scale)^2.
      if (!t->contains("observed")) {
        problems_.add(tkey + ".observed", "missing", "each target needs the value observed (in the paper)" + line_of(*t));
      } else if (!problems_.has_key(tkey + ".observed")) {
        if (!std::isfinite(g.observed))
          problems_.add(tkey + ".observed", fmt::format("{}", g.observed), "must be a finite number" + in("observed"));
        else if (known)
          check_observed(g, tkey, g.setting >= 0 ? c_.settings[g.setting].max_minutes : cap, in("observed"));
      }
      if (!t->contains("scale")) {
        problems_.add(tkey + ".scale", "missing",
                      "each target needs a scale: the distance adds ((simulated - observed) / scale)^2" + line_of(*t));
      } else if (!problems_.has_key(tkey + ".scale") && !(g.scale > 0.0 && std::isfinite(g.scale))) {
        problems_.add(tkey + ".scale", fmt::format("{}", g.scale),
                      "must be a finite number above 0 (the distance adds ((simulated - observed) / scale)^2)" +
                          in("scale"));
      }
      c_.targets.push_back(std::move(g));
    }
  }

  // Which of setting, numerator, denominator and minute the statistic needs, and which it must not have.
  void read_statistic_keys(const toml::table& t, const std::string& tkey, CalibrationTarget& g,
                           const toml::table* setting, const toml::table* numerator, const toml::table* denominator) {
    const char* name = to_string(g.statistic);
    auto refuse = [&](const char* key, const char* why) {
      if (t.contains(key))
        problems_.add(tkey + "." + key, show(*t.get(key)), fmt::format("{}: {}", name, why) + line_of(*t.get(key)));
    };
    auto need = [&](const char* key, const char* what) {
      problems_.add(tkey + "." + key, "missing", fmt::format("{} needs {}", name, what) + line_of(t));
    };
    const bool by_minute = g.statistic == Statistic::kClustersAt || g.statistic == Statistic::kLargestAt;
    if (g.statistic == Statistic::kRatio) {
      refuse("setting", "a ratio has a numerator and a denominator instead");
      if (!numerator && !t.contains("numerator")) need("numerator", "its numerator = { controller = ..., robots = ... }");
      if (!denominator && !t.contains("denominator"))
        need("denominator", "its denominator = { controller = ..., robots = ... }");
      if (numerator) g.setting = read_setting(*numerator, tkey + ".numerator");
      if (denominator) g.denominator = read_setting(*denominator, tkey + ".denominator");
      if (g.setting >= 0 && g.setting == g.denominator)
        problems_.add(tkey + ".denominator", c_.settings[g.setting].label,
                      "is the numerator's setting: the ratio would always be 1" + line_of(*t.get("denominator")));
    } else {
      refuse("numerator", "only a ratio has a numerator");
      refuse("denominator", "only a ratio has a denominator");
      if (!setting && !t.contains("setting")) need("setting", "its setting = { controller = ..., robots = ... }");
      if (setting) g.setting = read_setting(*setting, tkey + ".setting");
    }
    if (by_minute) {
      const int cap = g.setting >= 0 ? c_.settings[g.setting].max_minutes : c_.scenario.measure.max_minutes;
      if (!t.contains("minute")) need("minute", "the minute of the median curve it reads");
      else if (!problems_.has_key(tkey + ".minute") && (g.minute < 0 || g.minute > cap))
        problems_.add(tkey + ".minute", fmt::format("{}", g.minute),
                      fmt::format("must be a minute in [0, {}] (the cap, max_minutes)", cap) + line_of(*t.get("minute")));
    } else {
      refuse("minute", "only clusters_at and largest_at read a minute");
    }
  }

  void check_observed(const CalibrationTarget& g, const std::string& tkey, int cap, const std::string& line) {
    const std::string key = tkey + ".observed", value = fmt::format("{}", g.observed);
    const int pucks = c_.scenario.pucks.count;
    switch (g.statistic) {
      case Statistic::kMedianMinutes:
        if (!(g.observed > 0.0 && g.observed <= cap))
          problems_.add(key, value,
                        fmt::format("must be in (0, {}] minutes: a simulated median beyond the cap counts as the cap "
                                    "(max_minutes)", cap) + line);
        break;
      case Statistic::kRatio:
        if (!(g.observed > 0.0))
          problems_.add(key, value, "must be above 0 (a ratio of two medians)" + line);
        break;
      case Statistic::kClustersAt:
      case Statistic::kLargestAt:
        if (!(g.observed >= 1.0 && g.observed <= pucks))
          problems_.add(key, value, fmt::format("must be in [1, {}] (the scenario's pucks.count)", pucks) + line);
        break;
      case Statistic::kShareCompleted:
        if (!(g.observed >= 0.0 && g.observed <= 1.0)) problems_.add(key, value, "must be a share in [0, 1]" + line);
        break;
    }
  }

  // A parameter is what the calibration varies; a setting fixes keys for its target. One key cannot be both.
  void check_parameters_against_settings() {
    for (std::size_t k = 0; k < c_.parameters.size(); ++k) {
      const CalibrationParameter& p = c_.parameters[k];
      for (std::size_t s = 0; s < c_.settings.size(); ++s)
        for (const KeyOverride& o : c_.settings[s].values)
          if (o.key == p.key) {
            problems_.add(fmt::format("parameter[{}].key", k + 1), fmt::format("\"{}\"", p.key),
                          fmt::format("is also set by {}: a key is either varied (a parameter) or fixed by the "
                                      "settings",
                                      setting_sources_[s]) +
                              (p.line > 0 ? fmt::format(" (line {})", p.line) : std::string()));
            s = c_.settings.size() - 1;
            break;
          }
    }
  }

  const toml::table& root_;
  std::string base_dir_;
  ProblemList problems_;
  Calibration c_;
  std::string scenario_file_;
  std::uint64_t seed_ = 1;
  std::optional<int> max_minutes_;
  const toml::array* parameters_ = nullptr;
  const toml::array* targets_ = nullptr;
  std::vector<std::string> setting_sources_;  // by setting: the first target key that named it, with its line
};

}  // namespace

const char* to_string(Statistic s) {
  switch (s) {
    case Statistic::kMedianMinutes: return "median_minutes";
    case Statistic::kRatio: return "ratio";
    case Statistic::kClustersAt: return "clusters_at";
    case Statistic::kLargestAt: return "largest_at";
    case Statistic::kShareCompleted: return "share_completed";
  }
  return "?";
}

Calibration parse_calibration_table(const toml::table& root, const std::string& source, const std::string& base_dir) {
  return Reader(root, source, base_dir).read();
}

Calibration parse_calibration(const std::string& text, const std::string& path) {
  return parse_calibration_table(parse_toml_text(text, path), path, std::filesystem::path(path).parent_path().string());
}

Calibration load_calibration(const std::string& path) { return parse_calibration(read_text_file(path), path); }

KeyValue parameter_value(const CalibrationParameter& p, double theta) {
  if (p.integer) return KeyValue{static_cast<std::int64_t>(std::llround(theta))};
  return KeyValue{theta};
}

Scenario calibration_scenario(const Calibration& c, int setting, const std::vector<double>& theta) {
  std::vector<KeyOverride> overrides = c.settings.at(static_cast<std::size_t>(setting)).values;
  for (std::size_t k = 0; k < c.parameters.size(); ++k)
    overrides.push_back({c.parameters[k].key, parameter_value(c.parameters[k], theta.at(k)), c.parameters[k].line});
  return override_scenario(c.scenario, overrides, c.source);
}

}  // namespace stigmergy
