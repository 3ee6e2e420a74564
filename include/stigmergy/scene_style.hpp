// How a scene looks, defined once for both pictures of the arena: the Cairo snapshots (src/render/snapshot.cpp)
// and the GL viewer (apps/view). The palette, the sizes the drawing keeps, and the colouring of pucks by
// cluster and their stacks. The viewer adds only what is its own (the selection ring, the goal sector, trails'
// fading); a colour changed here changes both.
#pragma once

#include <cstdint>
#include <vector>

#include "stigmergy/world.hpp"

namespace stigmergy {

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
  bool operator==(const Rgb&) const = default;
};

// ---- The palette ----

inline constexpr Rgb kFloorColour{245, 244, 239};
inline constexpr Rgb kWallColour{47, 47, 47};
inline constexpr Rgb kInk{40, 44, 52};  // titles, labels, the scale bar, stack counts
inline constexpr Rgb kRobotColour{201, 211, 223};
inline constexpr Rgb kRobotOutline{43, 52, 64};  // the body's rim, its heading and number; a swarm's robots
inline constexpr Rgb kGripperColour{61, 70, 80};
inline constexpr Rgb kSingletonColour{176, 176, 176};  // a puck alone (held pucks too: SPEC 6)
inline constexpr Rgb kSingletonOutline{107, 107, 107};
// Clusters of two or more pucks by size, largest first (the largest cluster is always the first colour);
// the palette repeats beyond its end. Tableau 10 without its grey, which singletons use.
inline constexpr Rgb kClusterColours[] = {{31, 119, 180},  {255, 127, 14},  {44, 160, 44},
                                          {214, 39, 40},   {148, 103, 189}, {140, 86, 75},
                                          {227, 119, 194}, {188, 189, 34},  {23, 190, 207}};
// The sensors of a robot: its IR sectors idle or seeing a wall or robot, its concentration sectors.
inline constexpr Rgb kIrIdle{70, 130, 180};
inline constexpr Rgb kIrSeeing{214, 39, 40};
inline constexpr Rgb kConcentrationColour{120, 100, 60};
inline constexpr Rgb kConcentrationLabel{96, 80, 48};  // N_i: the sectors' colour, 0.8 as bright
// A swarm (robots a few pixels wide) colours its pucks by the size of their cluster instead: the classes'
// smallest sizes (a single puck: the singletons' grey) and colours.
inline constexpr int kSwarmClassLow[] = {2, 5, 10, 25, 100};
inline constexpr Rgb kSwarmClassColours[] = {
    {158, 202, 225}, {66, 146, 198}, {8, 81, 156}, {253, 141, 60}, {189, 0, 38}};

// ---- Sizes ----

// Each cluster's single-linkage reach (half the cluster distance around each puck) is a faint halo of its
// colour, at this opacity over the floor (a swarm's at the second).
inline constexpr double kHaloAlpha = 0.16;
inline constexpr double kSwarmHaloAlpha = 0.3;
// A cluster puck's outline is its colour this much darker.
inline constexpr double kPuckOutlineShade = 0.62;
// Pucks closer than this fraction of a radius would hide each other: a stack, drawn as coins lifted this many
// pixels each (up and to the right), with its count at this many puck radii up and right of the top coin.
inline constexpr double kStackFraction = 0.5;
inline constexpr double kStackLiftPx = 2.5;
inline constexpr double kStackLabelOffset = 1.05;
// The walls' width in pixels, drawn outside the floor so that the floor is exactly the arena.
inline constexpr double kWallPx = 4.0;
// A robot in its own frame: the heading from kHeadingFrom R to kHeadingTo R (off the centre, which keeps the
// body's colour), its number, and the U-shaped gripper around the scoop centre g, open to the front: arms
// kGripperArm r_p long at kGripperGapM beyond a puck's radius either side, joined by a half ring behind g.
inline constexpr double kHeadingFrom = 0.3, kHeadingTo = 0.92;
inline constexpr double kGripperArm = 0.8;
inline constexpr double kGripperGapM = 0.0025;
// Each concentration sector's N_i is written on its centre line this far beyond the IR reach.
inline constexpr double kConcentrationLabelBeyondM = 0.03;
// A robot's number is written upright this many radii behind its centre.
inline constexpr double kNumberBehind = 0.55;

// ---- Colouring pucks ----

// Per puck: its colour index into kClusterColours (clusters ranked by size, largest first), or -1 for a
// singleton (alone or held).
std::vector<int> cluster_colour_index(const Scenario& s, const World& w);
// The colour of an index of cluster_colour_index: the singletons' grey for -1, the palette repeating.
Rgb cluster_colour(int colour_index);
// A puck's outline: the singletons' own for their grey, else its fill kPuckOutlineShade darker.
Rgb puck_outline(Rgb fill);
Rgb darker(Rgb c, double f);
// A cluster's halo over the floor as one opaque colour (kHaloAlpha of the cluster's colour): the floor is one
// colour, so overlapping halos drawn opaque do not darken, as the snapshots' one path per colour.
Rgb halo_colour(int colour_index);

// Per puck: the smallest puck of its stack (floor pucks closer than kStackFraction radii, joined transitively;
// a puck alone is its own), or -1 for a held puck. `any`: some stack has two or more. The world's puck grid
// must be current.
struct PuckStacks {
  std::vector<int> root;
  bool any = false;
};
PuckStacks puck_stacks(const Scenario& s, const World& w);

}  // namespace stigmergy
