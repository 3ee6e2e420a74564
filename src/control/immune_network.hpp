// The artificial immune network of the immune navigator (paper section 3, eqs. 2-4; Ishiguro et al. 1995;
// SPEC 4), compiled once from a Network (the data) into constant affinities, like MuJoCo's mjModel; the
// per-robot concentrations live apart in ImmuneState, like mjData.
#pragma once

#include <array>
#include <cstdint>
#include <string_view>
#include <vector>

#include "stigmergy/network.hpp"

namespace stigmergy {

inline constexpr int kMaxAntibodies = 64;  // validate(Network) allows 1 to 64

// Per-bit affinity of eqs. 3 and 4 summed over the 5 bits: 1 where the bits are equal, 0 where they
// differ, 0.25 where either is '#' (paper section 3).
double pattern_affinity(std::string_view a, std::string_view b);

// A 5-bit pattern as two masks: `care` has a 1 where the character is '0' or '1', `bits` the value there.
// Bit 4 is the first character (S1), bit 0 the last (S5).
struct Pattern {
  unsigned care = 0, bits = 0;
};
Pattern parse_pattern(std::string_view p);
// pattern_affinity of an epitope (no '#') with a pattern.
double epitope_affinity(unsigned epitope, Pattern p);

// One robot's network state: raw levels A_i and concentrations a_i = sigma(A_i). Fixed size, so a
// decision never allocates.
struct ImmuneState {
  std::array<double, kMaxAntibodies> level{};          // A_i, 0 at the start of a run (SPEC 4)
  std::array<double, kMaxAntibodies> concentration{};  // a_i after the last update
};

class ImmuneNetwork {
 public:
  explicit ImmuneNetwork(const Network& network);  // the network must be valid

  int size() const { return n_; }
  const Antibody& antibody(int i) const { return antibodies_[i]; }

  // M_ji of eq. 3: antibody j's idiotope against antibody i's paratope, alpha * affinity when the types
  // agree, else 0; 0 when j has no idiotope (SPEC 4). j stimulates i and i suppresses j.
  double affinity(int j, int i) const { return affinity_[j * n_ + i]; }
  // m_i of eq. 4: beta * affinity of the epitope of i's paratope type with paratope_i.
  double antigen_affinity(int i, unsigned obstacle_epitope, unsigned goal_epitope) const;

  // A state at rest: A_i = 0, a_i = sigma(0).
  ImmuneState rest() const;

  // One decision (eq. 2) with the antigen held: sub_iterations synchronous explicit Euler steps, each
  // a = sigma(A) for all, then every A_i from that same a, then A_i clipped to [level_min, level_max].
  // Leaves a_i = sigma(A_i) of the final levels in state.concentration.
  void update(unsigned obstacle_epitope, unsigned goal_epitope, ImmuneState& state) const;

  // argmax a_i (ties: the lowest index) when above the selection threshold, else -1 (keep the previous).
  int winner(const ImmuneState& state) const;

 private:
  // Defined (inline, always inlined) in immune_network.cpp, their only user.
  inline double squash(double level) const;
  inline double sigma(double level) const;
  // update() compiled for any x86-64 and for processors with FMA (portable_exp's fused multiply-adds as
  // instructions rather than calls): the same bits either way.
  void update_generic(unsigned obstacle_epitope, unsigned goal_epitope, ImmuneState& state) const;
  void update_fma(unsigned obstacle_epitope, unsigned goal_epitope, ImmuneState& state) const;
  inline void update_body(unsigned obstacle_epitope, unsigned goal_epitope, ImmuneState& state) const;

  int n_ = 0;
  std::vector<Antibody> antibodies_;
  std::vector<double> affinity_;  // n x n, M_ji at [j * n + i]
  // eq. 4 for every 5-bit epitope: [e * n + i] is m_i when the antigen of i's type has epitope e, and 0
  // for the antibodies of the other type, so that m = obstacle part + goal part.
  std::vector<double> obstacle_m_, goal_m_;
  std::vector<double> natural_death_;  // k_i
  // Eq. 2's network terms, sum_j M_ji a_j / N - sum_k M_ik a_k / N = sum_j C_ij a_j with
  // C_ij = (M_ji - M_ij) / N, kept sparse (most pairs have no idiotope link): row i is
  // coupling_index_/coupling_weight_[row_begin_[i] .. row_begin_[i + 1]).
  std::vector<int> row_begin_;
  std::vector<int> coupling_index_;
  std::vector<double> coupling_weight_;
  std::vector<std::uint64_t> coupled_;  // per row i: bit j set when C_ij != 0
  // Bounds on row i's network term whatever the concentrations (each a_j lies in [0, 1]): the same sum in
  // the same order with every term at its extreme, so that, rounding being monotone, the computed term
  // always lies within them. They let update() skip the levels provably held at a clip bound.
  std::vector<double> network_low_, network_high_;
  double step_ = 0.5, level_min_ = -1.0, level_max_ = 1.5, offset_ = 0.5, threshold_ = 0.0;
  int sub_iterations_ = 20;
  double sigma_min_ = 0.0, sigma_max_ = 0.0;  // sigma at the clip bounds, where levels often rest
};

}  // namespace stigmergy
