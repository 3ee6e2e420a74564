// What the tests of whole sweeps share: a small grid experiment, and the result files that a sweep and reproduce
// write (not the journal, which holds each run's wall and CPU time: no two sweeps share those).
#pragma once

#include <string>
#include <vector>

namespace stigmergy::testing {

inline const std::vector<std::string> kSweepFiles{"design.csv",   "runs.csv",         "points.csv",     "effects.csv",
                                                  "response.csv", "main_effects.csv", "interaction.csv"};
inline const std::vector<std::string> kReproduceFiles{"runs.csv",     "curves.csv", "summary.csv",    "comparisons.csv",
                                                      "summary.json", "claims.md",  "sample_runs.csv"};

// 6 points x 2 replicates = 12 short runs; shard k/3 holds the runs k-1, k+2, k+5, k+8 of the sweep's order.
inline constexpr const char* kGrid =
    "name = \"grid\"\nreplicates = 2\nmax_minutes = 12\n"
    "[[factor]]\nkey = \"controller\"\nvalues = [\"rules\", \"immune\"]\n"
    "[[factor]]\nkey = \"robots.speed_mps\"\nrange = { from = 0.04, to = 0.08, levels = 3 }\n";

}  // namespace stigmergy::testing
