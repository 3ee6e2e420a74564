// The artificial goal of Rules 3/4 and of the immune navigator's goal-oriented antigen (paper sections 2
// and 3; SPEC 2): the sector of maximum concentration when holding a puck, of minimum non-zero
// concentration when not.
#pragma once

#include <array>

#include "stigmergy/rng.hpp"
#include "stigmergy/scenario.hpp"

namespace stigmergy {

inline constexpr int kNoGoal = -1;  // every D_i = 0: all pucks are behind the robot

// The goal sector, 0-based (S1 = 0 ... S5 = 4), or kNoGoal. Ties [SPEC 2, choice]: keep `previous` when it
// is among the tied sectors, else draw uniformly among them from the robot's generator; a unique extreme
// draws nothing, so the generator's stream moves only on real ties.
int goal_sector(const std::array<double, kSectors>& concentration, bool holding, int previous, Rng& rng);

// The goal as the one-hot 5-bit epitope of the goal-oriented antigen (paper section 3: "G in S1" is 10000,
// "G in none" is 00000); bit 4 is S1, bit 0 is S5, the order in which patterns are written.
inline unsigned goal_epitope(int goal) { return goal == kNoGoal ? 0u : 1u << (kSectors - 1 - goal); }

}  // namespace stigmergy
