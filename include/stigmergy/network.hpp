// The artificial immune network of the immune navigator (paper section 3; Ishiguro et al. 1995).
// The network is data: the antibody table and every constant come from a file such as
// data/networks/tsankova-topalov-1999.toml, whose defaults are SPEC.md section 4.
#pragma once

#include <string>
#include <vector>

namespace stigmergy {

// The competence modules' actions (paper section 3): target heading offsets from the heading at anchoring.
enum class Action { kFront, kLeftSmall, kLeftMedium, kRightSmall, kRightMedium, kTurnBack };

// The two antigen types: obstacle-oriented (IR bits) and goal-oriented (one-hot goal sector).
enum class AntigenType { kObstacle, kGoal, kNone };

struct Antibody {
  AntigenType paratope_type = AntigenType::kObstacle;
  std::string paratope;  // 5 characters of '0', '1', '#' (S1..S5)
  Action action = Action::kFront;
  AntigenType idiotope_type = AntigenType::kNone;  // kNone: the antibody disallows nobody
  std::string idiotope;  // 5 characters, empty when idiotope_type is kNone
  double natural_death = 4.5;  // k_i of eq. 2
  bool operator==(const Antibody&) const = default;
};

struct Network {
  std::string name = "tsankova-topalov-1999";
  std::string source = "<built-in>";
  double alpha = 2.0;             // eq. 3
  double beta = 1.0;              // eq. 4
  double euler_step = 0.5;        // explicit Euler step of eq. 2
  int sub_iterations = 20;        // per decision, antigen held
  double level_min = -1.0;        // clip of the raw level A_i
  double level_max = 1.5;
  double squash_offset = 0.5;     // a_i = 1 / (1 + exp(offset - A_i)) (Ishiguro's squashing)
  double selection_threshold = 0.19242552380635635;  // sigma(level_min) + 0.01
  std::vector<Antibody> antibodies;
  bool operator==(const Network&) const = default;
};

// SPEC.md section 4's table (12 antibodies), the paper's default network.
Network default_network();

// Reads a network file; throws InputError naming the file, key and value of every problem.
Network load_network(const std::string& path);
Network parse_network(const std::string& text, const std::string& path);

void validate(const Network& network);

const char* to_string(Action action);
const char* to_string(AntigenType type);

}  // namespace stigmergy
