// The two ways of counting eq. 1's N_i: every puck tested (the reference), or through the puck rows.
#pragma once

#include <array>

#include "stigmergy/world.hpp"

namespace stigmergy {

using SectorCounts = std::array<int, kSectors>;

// The instructions the counts run on: the widest vectors this processor has (kBest: AVX2 on an x86-64 that
// has it), or the build's default ones (kGeneric). The same counts either way; tests compare the two.
enum class Vectors { kBest, kGeneric };

// N_i by testing every puck: half-open sectors [lo, hi) counter-clockwise, floor pucks only (SPEC 2). The
// reference that the indexed count must equal exactly, in tests and benchmarks.
SectorCounts concentration_counts_brute_force(const World& w, int robot, Vectors v = Vectors::kBest);

// The same N_i through w.puck_rows: cells wholly inside a sector are counted at once, and only the pucks of
// the cells that a sector's edge crosses get the exact test. Its cost grows with the square root of the
// number of pucks (issue 11).
SectorCounts concentration_counts_indexed(const World& w, int robot, Vectors v = Vectors::kBest);

}  // namespace stigmergy
