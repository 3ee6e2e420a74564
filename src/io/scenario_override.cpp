// Overrides: keys set one by one over a scenario, read by the same code as a scenario file, so that an
// experiment's factor, `stigmergy run --set` and Python's Scenario.override accept exactly the keys, types
// and values a file does, with the same messages.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>

#include <fmt/format.h>

#include "io/scenario_reader.hpp"
#include "stigmergy/outputs.hpp"
#include "stigmergy/scenario.hpp"
#include "stigmergy/sweep.hpp"

namespace stigmergy {

namespace {

constexpr const char* kNetworkPrefix = "network.";
constexpr const char* kNaturalDeathScale = "natural_death_scale";

void insert_value(toml::table& table, const std::string& key, const KeyValue& value) {
  std::visit([&](const auto& v) { table.insert_or_assign(key, v); }, value);
}

// Sets `root[a][b]... = value` for the dotted key "a.b...", making the tables on the way; false when a part
// of the path is already a value, or the key has an empty part or an index.
bool insert_dotted(toml::table& root, const std::string& key, const KeyValue& value) {
  if (key.empty() || key.find_first_of("[]\"' ") != std::string::npos) return false;
  // No scenario key has more than a few parts; a key of thousands would nest as many tables (toml_reader.hpp).
  if (std::count(key.begin(), key.end(), '.') >= kMaxTomlDepth) return false;
  toml::table* t = &root;
  std::size_t begin = 0;
  for (;;) {
    const std::size_t dot = key.find('.', begin);
    const std::string part = key.substr(begin, dot == std::string::npos ? std::string::npos : dot - begin);
    if (part.empty()) return false;
    if (dot == std::string::npos) {
      if (t->contains(part) && t->get(part)->is_table()) return false;
      insert_value(*t, part, value);
      return true;
    }
    toml::node* next = t->get(part);
    if (!next) next = &t->insert_or_assign(part, toml::table{}).first->second;
    t = next->as_table();
    if (!t) return false;
    begin = dot + 1;
  }
}

std::string show(const KeyValue& value) {
  if (const auto* s = std::get_if<std::string>(&value)) return fmt::format("\"{}\"", *s);
  return to_string(value);
}

}  // namespace

const std::vector<std::string>& network_constant_keys() {
  static const std::vector<std::string> keys{"alpha",         "beta",          "euler_step",
                                             "sub_iterations", "level_min",     "level_max",
                                             "squash_offset", "selection_threshold", kNaturalDeathScale};
  return keys;
}

std::string to_string(const KeyValue& value) {
  struct Show {
    std::string operator()(bool b) const { return b ? "true" : "false"; }
    std::string operator()(std::int64_t i) const { return fmt::format("{}", i); }
    std::string operator()(double d) const { return fmt::format("{}", d); }  // shortest round trip
    std::string operator()(const std::string& s) const { return s; }
  };
  return std::visit(Show{}, value);
}

KeyValue parse_key_value(const std::string& text) {
  try {
    const toml::table t = toml::parse("value = " + text);
    const toml::node* v = t.get("value");
    if (auto b = v->as_boolean()) return b->get();
    if (auto i = v->as_integer()) return i->get();
    if (auto d = v->as_floating_point()) return d->get();
    if (auto str = v->as_string()) return str->get();
  } catch (const toml::parse_error&) {
  }
  return text;
}

KeyValue scenario_value(const Scenario& s, const std::string& key) {
  if (key == "controller") return s.controller;
  if (key == "network") return s.network.source;
  if (key == "motion.gains") {
    const TrackingGains g = s.motion.gains;
    if (g.k_x == 10.0 && g.k_y == 64.0 && g.k_theta == 16.0) return std::string("classic");
    return std::string(g.k_x == 10.0 && g.k_y == 400.0 && g.k_theta == 40.0 ? "critical" : "custom");
  }
  nlohmann::ordered_json j;
  std::string path = key;
  if (key.rfind(kNetworkPrefix, 0) == 0) {
    path = key.substr(std::char_traits<char>::length(kNetworkPrefix));
    if (path == kNaturalDeathScale) return 1.0;
    j = to_json(s.network);
  } else {
    j = to_json(s);
  }
  const nlohmann::ordered_json* node = &j;
  std::size_t begin = 0;
  for (;;) {
    const std::size_t dot = path.find('.', begin);
    const std::string part = path.substr(begin, dot == std::string::npos ? std::string::npos : dot - begin);
    if (!node->is_object() || !node->contains(part)) return std::string();
    node = &(*node)[part];
    if (dot == std::string::npos) break;
    begin = dot + 1;
  }
  if (node->is_boolean()) return node->get<bool>();
  if (node->is_number_integer()) return node->get<std::int64_t>();
  if (node->is_number_float()) return node->get<double>();
  if (node->is_string()) return node->get<std::string>();
  return std::string();
}

Scenario override_scenario(const Scenario& base, const std::vector<KeyOverride>& overrides,
                           const std::string& source) {
  Scenario s = base;
  ProblemList problems(source);
  std::set<std::string> keys;
  toml::table root, network_root;
  const KeyOverride* network_file = nullptr;
  const KeyOverride* death_scale = nullptr;
  for (const KeyOverride& o : overrides) {
    keys.insert(o.key);
    if (o.key == "network") {
      network_file = &o;
    } else if (o.key.rfind(kNetworkPrefix, 0) == 0) {
      const std::string constant = o.key.substr(std::char_traits<char>::length(kNetworkPrefix));
      if (constant == kNaturalDeathScale) death_scale = &o;
      else if (!insert_dotted(network_root, constant, o.value))
        problems.add(o.key, show(o.value), "unknown key");
    } else if (o.key == "name" || o.key == "source") {
      problems.add(o.key, show(o.value), "not a model parameter: an override sets what a run simulates");
    } else if (!insert_dotted(root, o.key, o.value)) {
      problems.add(o.key, show(o.value), "unknown key, or not a single value (arrays and poses are set in a scenario file)");
    }
  }
  try {
    std::string unused_network_file;
    read_scenario_keys(root, s, problems, unused_network_file);
    // The network file first, so that constants set beside it apply to it.
    if (network_file) {
      const auto* path = std::get_if<std::string>(&network_file->value);
      if (!path) {
        problems.add("network", show(network_file->value), "must be a string: a network file");
      } else {
        std::filesystem::path p(*path);
        if (p.is_relative()) p = std::filesystem::path(source).parent_path() / p;
        s.network = load_network(p.string());
      }
    }
    TomlReader network_reader(network_root, "network", problems);
    read_network_constants(network_reader, s.network);
    network_reader.reject_unknown();
    if (death_scale) {
      const KeyValue& v = death_scale->value;
      const double* d = std::get_if<double>(&v);
      const std::int64_t* i = std::get_if<std::int64_t>(&v);
      const double scale = d ? *d : i ? static_cast<double>(*i) : std::nan("");
      if (!(scale > 0.0) || !std::isfinite(scale))
        problems.add(death_scale->key, show(v), "must be a positive number (a factor on every k_i)");
      else
        for (Antibody& a : s.network.antibodies) a.natural_death *= scale;
    }
    problems.throw_if_any();
    validate(s);
  } catch (const InputError& e) {
    // Problems that validation found in the scenario or its network name the override's source when an
    // override set their key (network constants by their dotted key), so that the message points at it.
    std::vector<Problem> named = e.problems();
    for (Problem& p : named) {
      if (p.where == s.network.source && keys.count(kNetworkPrefix + p.key) != 0) {
        p.key = kNetworkPrefix + p.key;
        p.where = source;
      } else if (p.where != source && keys.count(p.key) != 0 && p.where == s.source) {
        p.where = source;
      }
    }
    // A key under an unknown table is reported by its table ("robot = a table"): name the override instead.
    for (Problem& p : named) {
      if (p.where != source) continue;
      for (const KeyOverride& o : overrides) {
        if (p.value == "a table" && o.key.rfind(p.key + ".", 0) == 0) {
          p.key = o.key;
          p.value = show(o.value);
        }
        if (o.key == p.key && o.line > 0 && p.allowed.find("(line ") == std::string::npos)
          p.allowed += fmt::format(" (line {})", o.line);
      }
    }
    throw InputError(named);
  }
  return s;
}

}  // namespace stigmergy
