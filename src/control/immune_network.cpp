#include "control/immune_network.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>

#include "control/portable_exp.hpp"
#include "cpu_features.hpp"

namespace stigmergy {

namespace {
constexpr unsigned kEpitopes = 32;  // every 5-bit string
constexpr unsigned kAllBits = kEpitopes - 1;
}  // namespace

double pattern_affinity(std::string_view a, std::string_view b) {
  double sum = 0.0;
  for (std::size_t k = 0; k < a.size() && k < b.size(); ++k)
    sum += (a[k] == '#' || b[k] == '#') ? 0.25 : a[k] == b[k] ? 1.0 : 0.0;
  return sum;
}

Pattern parse_pattern(std::string_view p) {
  Pattern out;
  for (std::size_t k = 0; k < p.size(); ++k) {
    const unsigned bit = 1u << (p.size() - 1 - k);
    if (p[k] == '#') continue;
    out.care |= bit;
    if (p[k] == '1') out.bits |= bit;
  }
  return out;
}

double epitope_affinity(unsigned epitope, Pattern p) {
  const int equal = std::popcount(~(epitope ^ p.bits) & p.care & kAllBits);
  const int wild = std::popcount(~p.care & kAllBits);
  return equal + 0.25 * wild;
}

ImmuneNetwork::ImmuneNetwork(const Network& net)
    : n_(static_cast<int>(net.antibodies.size())),
      antibodies_(net.antibodies),
      step_(net.euler_step),
      level_min_(net.level_min),
      level_max_(net.level_max),
      offset_(net.squash_offset),
      threshold_(net.selection_threshold),
      sub_iterations_(net.sub_iterations) {
  const int n = n_;
  affinity_.assign(static_cast<std::size_t>(n) * n, 0.0);
  for (int j = 0; j < n; ++j) {
    const Antibody& aj = antibodies_[j];
    if (aj.idiotope_type == AntigenType::kNone) continue;
    for (int i = 0; i < n; ++i)
      if (aj.idiotope_type == antibodies_[i].paratope_type)
        affinity_[j * n + i] = net.alpha * pattern_affinity(aj.idiotope, antibodies_[i].paratope);  // eq. 3
  }

  obstacle_m_.assign(kEpitopes * n, 0.0);
  goal_m_.assign(kEpitopes * n, 0.0);
  for (int i = 0; i < n; ++i) {
    const Pattern p = parse_pattern(antibodies_[i].paratope);
    std::vector<double>& table = antibodies_[i].paratope_type == AntigenType::kObstacle ? obstacle_m_ : goal_m_;
    for (unsigned e = 0; e < kEpitopes; ++e) table[e * n + i] = net.beta * epitope_affinity(e, p);  // eq. 4
    natural_death_.push_back(antibodies_[i].natural_death);
  }

  row_begin_.push_back(0);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const double c = (affinity(j, i) - affinity(i, j)) / n;
      if (c == 0.0) continue;
      coupling_index_.push_back(j);
      coupling_weight_.push_back(c);
    }
    row_begin_.push_back(static_cast<int>(coupling_index_.size()));
  }
  for (int i = 0; i < n; ++i) {
    double low = 0.0, high = 0.0;
    std::uint64_t coupled = 0;
    for (int c = row_begin_[i]; c < row_begin_[i + 1]; ++c) {
      const double w = coupling_weight_[c];
      low += w < 0.0 ? w * 1.0 : w * 0.0;
      high += w > 0.0 ? w * 1.0 : w * 0.0;
      coupled |= std::uint64_t{1} << coupling_index_[c];
    }
    network_low_.push_back(low);
    network_high_.push_back(high);
    coupled_.push_back(coupled);
  }
  sigma_min_ = squash(level_min_);
  sigma_max_ = squash(level_max_);
}

double ImmuneNetwork::antigen_affinity(int i, unsigned obstacle_epitope, unsigned goal_epitope) const {
  return obstacle_m_[(obstacle_epitope & kAllBits) * n_ + i] + goal_m_[(goal_epitope & kAllBits) * n_ + i];
}

// Ishiguro's squashing of the raw level (SPEC 4), with the exp that gives the same bits on every machine.
// Both always inlined, so that update_fma has its own.
[[gnu::always_inline]] inline double ImmuneNetwork::squash(double level) const {
  return 1.0 / (1.0 + portable_exp(offset_ - level));
}

[[gnu::always_inline]] inline double ImmuneNetwork::sigma(double level) const {
  // Levels rest on the clip bounds much of the time: their squashing is computed once (the same bits).
  if (level == level_min_) return sigma_min_;
  if (level == level_max_) return sigma_max_;
  return squash(level);
}

ImmuneState ImmuneNetwork::rest() const {
  ImmuneState s;
  for (int i = 0; i < n_; ++i) s.concentration[i] = sigma(0.0);
  return s;
}

[[gnu::always_inline]] inline void ImmuneNetwork::update_body(unsigned obstacle_epitope, unsigned goal_epitope,
                                                              ImmuneState& state) const {
  const int n = n_;
  std::array<double, kMaxAntibodies> drive;  // m_i - k_i: the antigen is held through the decision
  const double* mo = &obstacle_m_[(obstacle_epitope & kAllBits) * n];
  const double* mg = &goal_m_[(goal_epitope & kAllBits) * n];
  for (int i = 0; i < n; ++i) drive[i] = mo[i] + mg[i] - natural_death_[i];

  double* A = state.level.data();
  double* a = state.concentration.data();
  // A level on a clip bound whose rate cannot leave it (speed only, issue 11): at level_max, a rate that is
  // never negative, i.e. (network + drive) >= 0 even at the network term's lower bound, since a_i >= 0; at
  // level_min, never positive. Such a level computes A_i = its bound and a_i = sigma(bound) in every
  // sub-iteration, so it is held there without computing them; the others are updated as before.
  std::array<int, kMaxAntibodies> active;
  int active_count = 0;
  for (int i = 0; i < n; ++i) {
    a[i] = sigma(A[i]);
    const bool held = (A[i] == level_max_ && network_low_[i] + drive[i] >= 0.0) ||
                      (A[i] == level_min_ && network_high_[i] + drive[i] <= 0.0);
    if (!held) active[active_count++] = i;
  }
  const int* index = coupling_index_.data();
  const double* weight = coupling_weight_.data();
  std::uint64_t active_mask = 0;
  for (int k = 0; k < active_count; ++k) active_mask |= std::uint64_t{1} << active[k];
  // Row i's network term, and its sum up to its first term from an active level: that part is the same sum
  // of the same numbers in every sub-iteration, so it is added once.
  std::array<double, kMaxAntibodies> network, held_part;
  std::array<int, kMaxAntibodies> first_active;
  for (int k = 0; k < active_count; ++k) {
    const int i = active[k];
    double sum = 0.0;
    int c = row_begin_[i];
    for (; c < row_begin_[i + 1] && (active_mask >> index[c] & 1u) == 0; ++c) sum += weight[c] * a[index[c]];
    held_part[i] = sum;
    first_active[i] = c;
    for (; c < row_begin_[i + 1]; ++c) sum += weight[c] * a[index[c]];
    network[i] = sum;
  }
  std::uint64_t moved = 0;
  for (int it = 0; it < sub_iterations_; ++it) {
    // Synchronous: every A_i from the same a; then a = sigma(A) for the next sub-iteration, recomputed
    // only where A_i moved (a level held at a clip bound keeps its a). A network term whose a_j did not
    // change is the same sum of the same numbers, and is kept.
    const std::uint64_t changed = moved;
    moved = 0;
    for (int k = 0; k < active_count; ++k) {
      const int i = active[k];
      if ((changed & coupled_[i]) != 0) {
        double sum = held_part[i];
        for (int c = first_active[i]; c < row_begin_[i + 1]; ++c) sum += weight[c] * a[index[c]];
        network[i] = sum;
      }
      const double rate = (network[i] + drive[i]) * a[i];  // eq. 2
      const double next = std::clamp(A[i] + step_ * rate, level_min_, level_max_);
      if (next != A[i]) moved |= std::uint64_t{1} << i;
      A[i] = next;
    }
    // A fixed point (every level held, typically at its clip bound): each further sub-iteration would
    // repeat this one exactly, so stopping here changes no bit.
    if (moved == 0) break;
    for (std::uint64_t m = moved; m != 0; m &= m - 1) {
      const int i = std::countr_zero(m);
      a[i] = sigma(A[i]);
    }
  }
}

void ImmuneNetwork::update_generic(unsigned obstacle_epitope, unsigned goal_epitope, ImmuneState& state) const {
  update_body(obstacle_epitope, goal_epitope, state);
}

STIGMERGY_TARGET("fma") void ImmuneNetwork::update_fma(unsigned obstacle_epitope, unsigned goal_epitope,
                                                        ImmuneState& state) const {
  update_body(obstacle_epitope, goal_epitope, state);
}

void ImmuneNetwork::update(unsigned obstacle_epitope, unsigned goal_epitope, ImmuneState& state) const {
  if (cpu_has_fma()) return update_fma(obstacle_epitope, goal_epitope, state);
  update_generic(obstacle_epitope, goal_epitope, state);
}

int ImmuneNetwork::winner(const ImmuneState& state) const {
  int best = 0;
  for (int i = 1; i < n_; ++i)
    if (state.concentration[i] > state.concentration[best]) best = i;
  return state.concentration[best] > threshold_ ? best : -1;
}

}  // namespace stigmergy
