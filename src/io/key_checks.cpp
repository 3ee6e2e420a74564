#include "io/key_checks.hpp"

#include <filesystem>

#include <fmt/format.h>

namespace stigmergy {

std::string line_of(const toml::node& n) {
  const auto line = n.source().begin.line;
  return line > 0 ? fmt::format(" (line {})", line) : std::string();
}

std::optional<KeyValue> to_key_value(const toml::node& n) {
  if (auto b = n.as_boolean()) return KeyValue{b->get()};
  if (auto i = n.as_integer()) return KeyValue{i->get()};
  if (auto d = n.as_floating_point()) return KeyValue{d->get()};
  if (auto s = n.as_string()) return KeyValue{s->get()};
  return std::nullopt;
}

bool check_key_value(const Scenario& base, const std::string& source, const std::string& key, const KeyValue& value,
                     int line, ProblemList& problems) {
  try {
    (void)override_scenario(base, {{key, value, line}}, source);
    return true;
  } catch (const InputError& error) {
    for (const Problem& p : error.problems()) {
      // A count of the problems past the first 20 ("... and N more problems") stays a count.
      if (p.more > 0 || problems.has_key(p.key)) {
        if (p.more > 0) problems.add(p);
        continue;
      }
      // A problem with another key (pucks that no longer fit a narrower arena) says which value caused it.
      // A value from a table built in memory (line 0: a Python dict) has no line to tell the problems apart.
      const bool own = line > 0 ? p.allowed.find("(line ") != std::string::npos : p.key == key;
      problems.add(p.key, p.value,
                   own ? p.allowed
                       : fmt::format("{} (with {} = {}{})", p.allowed, key, to_string(value),
                                     line > 0 ? fmt::format(", line {}", line) : std::string()));
    }
    return false;
  }
}

Scenario load_named_scenario(const std::string& scenario_file, const std::string& base_dir, const std::string& source,
                             const std::string& where) {
  std::filesystem::path p(scenario_file);
  if (p.is_relative()) p = std::filesystem::path(base_dir) / p;
  try {
    return load_scenario(p.string());
  } catch (const InputError& error) {
    std::vector<Problem> named = error.problems();
    // A missing or unreadable scenario file: say which key named it.
    if (named.size() == 1 && named[0].where == p.string() && named[0].key.empty())
      named[0] = Problem{source, "scenario", fmt::format("\"{}\"", scenario_file),
                         fmt::format("{}: {}", p.string(), named[0].allowed) + where};
    throw InputError(named);
  }
}

}  // namespace stigmergy
