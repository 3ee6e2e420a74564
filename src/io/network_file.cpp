// Network files (TOML): the immune network's constants and its antibody table, so that a user can design
// another network without recompiling.
#include <fmt/format.h>

#include "io/scenario_reader.hpp"
#include "io/toml_reader.hpp"
#include "stigmergy/network.hpp"

namespace stigmergy {

namespace {

bool parse_action(const std::string& s, Action& a) {
  for (Action x : {Action::kFront, Action::kLeftSmall, Action::kLeftMedium, Action::kRightSmall,
                   Action::kRightMedium, Action::kTurnBack}) {
    if (s == to_string(x)) {
      a = x;
      return true;
    }
  }
  return false;
}

bool parse_type(const std::string& s, AntigenType& t) {
  for (AntigenType x : {AntigenType::kObstacle, AntigenType::kGoal, AntigenType::kNone}) {
    if (s == to_string(x)) {
      t = x;
      return true;
    }
  }
  return false;
}

}  // namespace

void read_network_constants(TomlReader& top, Network& n) {
  top.read("alpha", n.alpha);
  top.read("beta", n.beta);
  top.read("euler_step", n.euler_step);
  top.read("sub_iterations", n.sub_iterations);
  top.read("level_min", n.level_min);
  top.read("level_max", n.level_max);
  top.read("squash_offset", n.squash_offset);
  top.read("selection_threshold", n.selection_threshold);
}

Network load_network(const std::string& path) { return parse_network(read_text_file(path), path); }

Network parse_network(const std::string& text, const std::string& path) {
  const toml::table root = parse_toml_text(text, path);
  Network n;
  n.source = path;
  n.antibodies.clear();
  ProblemList problems(path);
  TomlReader top(root, "", problems);
  top.read("name", n.name);
  read_network_constants(top, n);
  const toml::array* list = top.array("antibody");
  top.reject_unknown();
  if (!list) problems.add("antibody", "missing", "a network file lists its antibodies as [[antibody]] tables");
  for (std::size_t i = 0; list && i < list->size(); ++i) {
    const std::string key = fmt::format("antibody[{}]", i + 1);
    const toml::table* t = (*list)[i].as_table();
    if (!t) {
      problems.add(key, show((*list)[i]), "must be a table");
      continue;
    }
    TomlReader r(*t, key, problems);
    Antibody a;
    std::string paratope_type = "?", action = "?", idiotope_type = "none";
    r.read("paratope_type", paratope_type);
    r.read("paratope", a.paratope);
    r.read("action", action);
    r.read("idiotope_type", idiotope_type);
    r.read("idiotope", a.idiotope);
    r.read("natural_death", a.natural_death);
    r.reject_unknown();
    if (!parse_type(paratope_type, a.paratope_type) || a.paratope_type == AntigenType::kNone)
      problems.add(key + ".paratope_type", fmt::format("\"{}\"", paratope_type), "one of obstacle, goal");
    if (!parse_action(action, a.action))
      problems.add(key + ".action", fmt::format("\"{}\"", action), "one of Front, LS, LM, RS, RM, TurnBack");
    if (!parse_type(idiotope_type, a.idiotope_type))
      problems.add(key + ".idiotope_type", fmt::format("\"{}\"", idiotope_type), "one of obstacle, goal, none");
    n.antibodies.push_back(a);
  }
  // Validation works on the Network, which has no lines: they are added from the file.
  try {
    problems.throw_if_any();
    validate(n);
  } catch (const InputError& e) {
    rethrow_with_lines(e, key_lines(root, 1), path);  // antibodies are counted from 1, as in the paper
  }
  return n;
}

}  // namespace stigmergy
