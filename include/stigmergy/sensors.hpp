// Sensors: pure functions of the world (paper section 2, SPEC 2).
#pragma once

#include <array>

#include "stigmergy/world.hpp"

namespace stigmergy {

// IR obstacle detectors: O_i = 1 when a wall or another robot lies inside sector i within the IR reach
// (R + one robot diameter from the centre). Pucks are not obstacles.
std::array<bool, kSectors> obstacle_detectors(const Scenario& s, const World& w, int robot);

// Puck-concentration detectors, eq. 1: D_i = N_i / n, N_i the floor pucks whose centre's bearing lies in
// sector i at any distance; carried pucks do not count.
std::array<double, kSectors> concentration_detectors(const Scenario& s, const World& w, int robot);

// The floor puck that fits neatly in the robot's gripper (|p - g| <= tolerance), nearest first, or -1.
int puck_in_scoop(const Scenario& s, const World& w, int robot);

// The microswitch: holding one puck, another floor puck touches it and lies ahead of the robot's centre.
bool microswitch(const Scenario& s, const World& w, int robot);

// Everything a controller reads, in one record.
Readings read_sensors(const Scenario& s, const World& w, int robot, bool with_concentration);

}  // namespace stigmergy
