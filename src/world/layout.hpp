// Initial layouts: pucks on a grid or at random, robots at random poses that overlap nothing.
#pragma once

#include <vector>

#include "stigmergy/rng.hpp"
#include "stigmergy/scenario.hpp"

namespace stigmergy {

// The grid has ceil(sqrt(n)) columns and equal margins: for 49 pucks in 0.9 m, the paper's 7 x 7 grid at
// pitch 0.1125 m (SPEC 1). The random layout places non-overlapping pucks uniformly; throws InputError when
// they do not fit.
void lay_out_pucks(const Scenario& s, Rng& rng, std::vector<double>& x, std::vector<double>& y);

// Uniform centres clear of the walls (distance >= R) and of each other (>= 2R), uniform headings.
std::vector<Pose> random_robot_poses(const Scenario& s, Rng& rng);

// Grid shape for n pucks: columns and rows.
void grid_shape(int n, int& cols, int& rows);

}  // namespace stigmergy
