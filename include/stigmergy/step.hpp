// One physics step of the world, its stages in the paper's order.
#pragma once

#include "stigmergy/world.hpp"

namespace stigmergy {

// The stages of step(), in order (written once, like Box2D's solver stages).
enum class Stage {
  kSense,     // at decisions: IR sectors and concentration detectors
  kDecide,    // at decisions: each controller sets its robot's command
  kTrack,     // Kanayama law: reference -> (v, omega), wheel saturation
  kMove,      // exact unicycle arcs over dt
  kContacts,  // remove robot-wall and robot-robot penetration
  kGripper,   // Rule 1 (scoop) and Rule 2 (microswitch: drop and back up)
};

// Advances the world by one physics step dt. No allocation, no exceptions, no I/O.
void step(const Scenario& s, World& w);

}  // namespace stigmergy
