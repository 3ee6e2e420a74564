#include "control/goal_sector.hpp"

namespace stigmergy {

int goal_sector(const std::array<double, kSectors>& D, bool holding, int previous, Rng& rng) {
  // The extreme: D_max when holding (Rule 4), the smallest non-zero D_i when not (Rule 3). D_i = N_i / n, so
  // equal counts give equal doubles and ties are exact.
  double best = 0.0;
  bool found = false;
  for (int k = 0; k < kSectors; ++k) {
    if (D[k] <= 0.0) continue;
    if (!found || (holding ? D[k] > best : D[k] < best)) best = D[k];
    found = true;
  }
  if (!found) return kNoGoal;

  std::array<int, kSectors> tied{};
  int n = 0;
  for (int k = 0; k < kSectors; ++k)
    if (D[k] == best) tied[n++] = k;
  if (n == 1) return tied[0];
  for (int t = 0; t < n; ++t)
    if (tied[t] == previous) return previous;
  return tied[rng.below(static_cast<std::uint64_t>(n))];
}

}  // namespace stigmergy
