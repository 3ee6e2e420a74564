// The default immune network (SPEC.md section 4, after Tsankova and Topalov 1999, Fig. 4 of the paper)
// and the validation of any network.
#include <cmath>

#include <fmt/format.h>

#include "stigmergy/error.hpp"
#include "stigmergy/network.hpp"

namespace stigmergy {

const char* to_string(Action action) {
  switch (action) {
    case Action::kFront: return "Front";
    case Action::kLeftSmall: return "LS";
    case Action::kLeftMedium: return "LM";
    case Action::kRightSmall: return "RS";
    case Action::kRightMedium: return "RM";
    case Action::kTurnBack: return "TurnBack";
  }
  return "?";
}

const char* to_string(AntigenType type) {
  switch (type) {
    case AntigenType::kObstacle: return "obstacle";
    case AntigenType::kGoal: return "goal";
    case AntigenType::kNone: return "none";
  }
  return "?";
}

Network default_network() {
  using enum Action;
  constexpr auto O = AntigenType::kObstacle, G = AntigenType::kGoal, X = AntigenType::kNone;
  Network n;
  n.antibodies = {
      {O, "#000#", kFront, G, "11011", 4.5},        // 1: front arc free
      {O, "01100", kRightSmall, X, "", 4.0},        // 2
      {O, "11100", kRightMedium, X, "", 4.0},       // 3
      {O, "00110", kLeftSmall, X, "", 4.0},         // 4
      {O, "00111", kLeftMedium, X, "", 4.0},        // 5
      {O, "11111", kTurnBack, X, "", 4.0},          // 6
      {G, "10000", kLeftMedium, O, "1####", 4.5},   // 7: goal in S1
      {G, "01000", kLeftSmall, O, "#1###", 4.5},    // 8
      {G, "00100", kFront, O, "##1##", 4.5},        // 9: the paper's example
      {G, "00010", kRightSmall, O, "###1#", 4.5},   // 10
      {G, "00001", kRightMedium, O, "####1", 4.5},  // 11
      {G, "00000", kTurnBack, X, "", 4.5},          // 12: goal behind
  };
  return n;
}

void validate(const Network& n) {
  ProblemList problems(n.source);
  auto number = [&](const std::string& key, double v, double lo, double hi, bool lo_open) {
    if (!(std::isfinite(v) && (lo_open ? v > lo : v >= lo) && v <= hi))
      problems.add(key, fmt::format("{}", v), fmt::format("must be a finite number in {}{}, {}]", lo_open ? "(" : "[", lo, hi));
  };
  number("alpha", n.alpha, 0, 1e6, true);
  number("beta", n.beta, 0, 1e6, true);
  number("euler_step", n.euler_step, 0, 100, true);
  if (n.sub_iterations < 1 || n.sub_iterations > 100000)
    problems.add("sub_iterations", fmt::format("{}", n.sub_iterations), "must be an integer in [1, 100000]");
  number("level_min", n.level_min, -1e6, 1e6, false);
  number("level_max", n.level_max, -1e6, 1e6, false);
  if (std::isfinite(n.level_min) && std::isfinite(n.level_max) && n.level_min >= n.level_max)
    problems.add("level_max", fmt::format("{}", n.level_max), fmt::format("must exceed level_min = {}", n.level_min));
  number("squash_offset", n.squash_offset, -1e6, 1e6, false);
  number("selection_threshold", n.selection_threshold, 0, 1, false);
  if (n.antibodies.empty() || n.antibodies.size() > 64)
    problems.add("antibody", fmt::format("{} antibodies", n.antibodies.size()), "a network needs 1 to 64 antibodies");
  auto pattern = [&](const std::string& key, const std::string& p) {
    if (p.size() != 5 || p.find_first_not_of("01#") != std::string::npos)
      problems.add(key, fmt::format("\"{}\"", p), "must be 5 characters of '0', '1' or '#' (sectors S1..S5)");
  };
  for (std::size_t i = 0; i < n.antibodies.size(); ++i) {
    const Antibody& a = n.antibodies[i];
    const std::string key = fmt::format("antibody[{}]", i + 1);
    if (a.paratope_type == AntigenType::kNone)
      problems.add(key + ".paratope_type", "none", "must be \"obstacle\" or \"goal\"");
    pattern(key + ".paratope", a.paratope);
    if (a.idiotope_type != AntigenType::kNone) pattern(key + ".idiotope", a.idiotope);
    number(key + ".natural_death", a.natural_death, -1e6, 1e6, false);
  }
  problems.throw_if_any();
}

}  // namespace stigmergy
