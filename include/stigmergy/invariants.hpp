// The world's invariants, checked after every step with --check-invariants (on in Debug builds and tests).
#pragma once

#include <stdexcept>
#include <string>

#include "stigmergy/world.hpp"

namespace stigmergy {

// A broken invariant: a bug in the simulator, never bad input (exit status 1).
class InvariantViolation : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

// Empty when all hold; otherwise the first violation with the step, robot or puck, and the values:
// pucks conserved and each held by at most one robot, consistent holder records, robots inside the arena and
// apart (to 1e-9 m), every pose, command and puck coordinate finite.
std::string check_invariants(const Scenario& s, const World& w);

inline constexpr bool kInvariantsByDefault =
#ifdef NDEBUG
    false;
#else
    true;
#endif

}  // namespace stigmergy
