// The immune network's math (paper eqs. 2-4) against hand counts, and SPEC 4's calibration criteria.
#include "control/immune_network.hpp"

#include <bit>
#include <cmath>
#include <iomanip>
#include <iostream>

#include <gtest/gtest.h>

namespace stigmergy {
namespace {

constexpr unsigned bits(const char* s) {  // "00110" -> 0b00110, S1 first
  unsigned b = 0;
  for (; *s; ++s) b = (b << 1) | (*s == '1' ? 1u : 0u);
  return b;
}

// 0-based antibody numbers of the default table (SPEC 4), for readable tests.
enum Ab { kFront1 = 0, kRS2, kRM3, kLS4, kLM5, kTurnBack6, kGoalS1, kGoalS2, kGoalS3, kGoalS4, kGoalS5, kGoalNone };

TEST(ImmuneNetwork, PatternAffinityPerBitIsEqualDifferentOrWildcard) {
  EXPECT_EQ(pattern_affinity("00100", "00100"), 5.0);
  EXPECT_EQ(pattern_affinity("11111", "00000"), 0.0);
  EXPECT_EQ(pattern_affinity("#####", "01010"), 1.25);
  EXPECT_EQ(pattern_affinity("1####", "#000#"), 1.25);   // '#' on either side: 0.25
  EXPECT_EQ(pattern_affinity("##1##", "01100"), 2.0);    // 4 wildcards + one equal bit
  EXPECT_EQ(pattern_affinity("11011", "00100"), 0.0);
  for (unsigned e = 0; e < 32; ++e) {
    std::string s;
    for (int k = 4; k >= 0; --k) s += (e >> k) & 1u ? '1' : '0';
    for (const char* p : {"#000#", "01100", "11111", "1####", "00000"})
      EXPECT_EQ(epitope_affinity(e, parse_pattern(p)), pattern_affinity(s, p)) << s << " vs " << p;
  }
}

// Eqs. 3-4 by hand on two pairs. Antibody 9 (idiotope ##1##, obstacle type) against antibody 3's paratope
// 11100: bits 1, 2, 4, 5 are '#' (4 x 0.25), bit 3 is 1 = 1 (1): 2, times alpha = 2: M_9,3 = 4.
// Antibody 1 (idiotope 11011, goal type) against antibody 7's paratope 10000: equal at bits 1 and 3: 2,
// so M_1,7 = 4; and the reverse pair M_3,9 = 0, since antibody 3 has no idiotope.
TEST(ImmuneNetwork, AffinitiesOfTwoPairsByHand) {
  const ImmuneNetwork net(default_network());
  EXPECT_EQ(net.affinity(kGoalS3, kRM3), 4.0);
  EXPECT_EQ(net.affinity(kRM3, kGoalS3), 0.0);
  EXPECT_EQ(net.affinity(kFront1, kGoalS1), 4.0);
  EXPECT_EQ(net.affinity(kGoalS1, kFront1), 2.5);  // 1#### vs #000#: five wildcards, 1.25 x 2
}

// The full 12 x 12 matrix M_ji (row j = idiotope, column i = paratope), counted by hand from SPEC 4's table:
// - row 1, idiotope 11011 (goal) against the goal paratopes 10000 01000 00100 00010 00001 00000: equal bits
//   2, 2, 0, 2, 2, 1, times alpha; 0 against the obstacle paratopes (other type).
// - rows 7-11, idiotope with one '1' at sector s and four '#' (obstacle): 4 x 0.25 = 1, plus 1 when the
//   paratope's bit s is 1, or 0.25 when it is '#' (paratope 1, #000#, at s = 1 or 5); times alpha.
// - rows 2-6 and 12: no idiotope, all 0.
TEST(ImmuneNetwork, FullAffinityMatrixOfTheDefaultTable) {
  const double M[12][12] = {
      //   1    2    3    4    5    6    7    8    9   10   11   12
      {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 4.0, 4.0, 0.0, 4.0, 4.0, 2.0},  // 1: 11011
      {0}, {0}, {0}, {0}, {0},                                        // 2-6: none
      {2.5, 2.0, 4.0, 2.0, 2.0, 4.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0},  // 7: 1####
      {2.0, 4.0, 4.0, 2.0, 2.0, 4.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0},  // 8: #1###
      {2.0, 4.0, 4.0, 4.0, 4.0, 4.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0},  // 9: ##1## (covers 2-6, paper)
      {2.0, 2.0, 2.0, 4.0, 4.0, 4.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0},  // 10: ###1#
      {2.5, 2.0, 2.0, 2.0, 4.0, 4.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0},  // 11: ####1
      {0},                                                            // 12: none
  };
  const ImmuneNetwork net(default_network());
  ASSERT_EQ(net.size(), 12);
  for (int j = 0; j < 12; ++j)
    for (int i = 0; i < 12; ++i) EXPECT_EQ(net.affinity(j, i), M[j][i]) << "M_" << j + 1 << "," << i + 1;
}

// m_i (eq. 4, beta = 1) for a few antigens, by hand: obstacle antibodies see the IR bits, goal antibodies
// the one-hot goal. Paratope 1 (#000#) scores 0.25 + 0.25 + one per equal middle bit.
TEST(ImmuneNetwork, AntigenAffinitiesForAFewAntigens) {
  const ImmuneNetwork net(default_network());
  struct Case {
    const char* obstacle;
    const char* goal;
    double m[12];
  };
  const Case cases[] = {
      // free space, goal ahead
      {"00000", "00100", {3.5, 3, 2, 3, 2, 0, 3, 3, 5, 3, 3, 4}},
      // S3 blocked, goal in S1
      {"00100", "10000", {2.5, 4, 3, 4, 3, 1, 5, 3, 3, 3, 3, 4}},
      // a wall ahead and right, goal none
      {"00111", "00000", {1.5, 2, 1, 4, 5, 3, 4, 4, 4, 4, 4, 5}},
      // all blocked, goal in S5
      {"11111", "00001", {0.5, 2, 3, 2, 3, 5, 3, 3, 3, 3, 5, 4}},
  };
  for (const Case& c : cases)
    for (int i = 0; i < 12; ++i)
      EXPECT_EQ(net.antigen_affinity(i, bits(c.obstacle), bits(c.goal)), c.m[i])
          << c.obstacle << "/" << c.goal << " m_" << i + 1;
}

// A literal transcription of SPEC 4's eq. 2, without precomputation, to check the optimised update.
struct Literal {
  const Network& net;
  const ImmuneNetwork& compiled;
  void update(unsigned o, unsigned g, std::array<double, kMaxAntibodies>& A) const {
    const int N = compiled.size();
    for (int it = 0; it < net.sub_iterations; ++it) {
      std::array<double, kMaxAntibodies> a{}, next{};
      for (int i = 0; i < N; ++i) a[i] = 1.0 / (1.0 + std::exp(net.squash_offset - A[i]));
      for (int i = 0; i < N; ++i) {
        double stimulation = 0.0, suppression = 0.0;
        for (int j = 0; j < N; ++j) stimulation += compiled.affinity(j, i) * a[j];
        for (int k = 0; k < N; ++k) suppression += compiled.affinity(i, k) * a[k];
        const double m = compiled.antigen_affinity(i, o, g);
        const double dA = (stimulation / N - suppression / N + m - net.antibodies[i].natural_death) * a[i];
        next[i] = std::clamp(A[i] + net.euler_step * dA, net.level_min, net.level_max);
      }
      A = next;
    }
  }
};

// SPEC 4's calibration set: priors of 10 decisions under each goal code and 8 obstacle patterns, then
// two decisions of each of the 32 x 6 antigens.
const char* const kPriorObstacles[] = {"00000", "00001", "00100", "00110", "01100", "01110", "10000", "11111"};
constexpr unsigned kGoalCodes[] = {0b10000, 0b01000, 0b00100, 0b00010, 0b00001, 0b00000};

// The sector an action heads into (S1 = bit 4 ... S5 = bit 0), 0 for TurnBack (behind).
unsigned heading_sector(Action a) {
  switch (a) {
    case Action::kLeftMedium: return 0b10000;
    case Action::kLeftSmall: return 0b01000;
    case Action::kFront: return 0b00100;
    case Action::kRightSmall: return 0b00010;
    case Action::kRightMedium: return 0b00001;
    case Action::kTurnBack: return 0;
  }
  return 0;
}

struct Decider {
  const ImmuneNetwork& net;
  ImmuneState state;
  int winner = -1;
  int decide(unsigned o, unsigned g) {
    net.update(o, g, state);
    const int w = net.winner(state);
    if (w >= 0) winner = w;  // below threshold: keep the previous action (SPEC 4)
    return winner;
  }
};

TEST(ImmuneNetwork, CalibrationCriteriaOfSpec4) {
  const Network def = default_network();
  const ImmuneNetwork net(def);
  const Literal literal{def, net};
  int free_cases = 0, own_antibody = 0;
  int s3_cases = 0, s3_front = 0;
  int all_cases = 0, into_blocked = 0;
  int literal_mismatch = 0;
  for (unsigned prior_goal : kGoalCodes) {
    for (const char* prior_obstacle : kPriorObstacles) {
      Decider prior{net, net.rest()};
      for (int k = 0; k < 10; ++k) prior.decide(bits(prior_obstacle), prior_goal);
      std::array<double, kMaxAntibodies> prior_literal{};
      for (int k = 0; k < 10; ++k) literal.update(bits(prior_obstacle), prior_goal, prior_literal);
      for (unsigned o = 0; o < 32; ++o) {
        for (unsigned g : kGoalCodes) {
          Decider d = prior;
          d.decide(o, g);
          const int w = d.decide(o, g);
          ASSERT_GE(w, 0);
          std::array<double, kMaxAntibodies> A = prior_literal;
          literal.update(o, g, A);
          literal.update(o, g, A);
          for (int i = 0; i < net.size(); ++i)
            if (std::abs(A[i] - d.state.level[i]) > 1e-12) ++literal_mismatch;
          const Action action = net.antibody(w).action;
          ++all_cases;
          if (o == 0) {
            ++free_cases;
            const int own = kGoalS1 + (g == 0 ? 5 : 4 - std::countr_zero(g));
            own_antibody += w == own;
            EXPECT_EQ(w, own) << "prior " << prior_obstacle << "/" << prior_goal << ", goal " << g;
          }
          if (o & 0b00100) {
            ++s3_cases;
            s3_front += action == Action::kFront;
          }
          into_blocked += (heading_sector(action) & o) != 0;
        }
      }
    }
  }
  EXPECT_EQ(literal_mismatch, 0);
  EXPECT_EQ(free_cases, 288);
  EXPECT_EQ(own_antibody, 288);  // (a)
  EXPECT_EQ(s3_cases, 4608);
  EXPECT_EQ(all_cases, 9216);
  std::cout << "SPEC 4 (b): Front wins with S3 blocked in " << s3_front << " of " << s3_cases << " ("
            << 100.0 * s3_front / s3_cases << "%; SPEC: 48, about 1%)\n"
            << "SPEC 4 (c): heads into a blocked sector in " << into_blocked << " of " << all_cases << " ("
            << 100.0 * into_blocked / all_cases << "%; SPEC: about 17%)\n";
  RecordProperty("b_front_with_s3_blocked", s3_front);
  RecordProperty("c_into_blocked_sector", into_blocked);
  // (b) about 1% (48 of 4,608), (c) about 17% of 9,216.
  EXPECT_GE(s3_front, 24);
  EXPECT_LE(s3_front, 96);
  EXPECT_GE(into_blocked, static_cast<int>(0.14 * all_cases));
  EXPECT_LE(into_blocked, static_cast<int>(0.20 * all_cases));
}

// SPEC 4's criterion (a), the network's own promise (paper section 3: "only one of all antibodies wins", the
// one whose paratope the antigen matches): in free space the goal code's antibody wins the second decision,
// from each of the 48 priors and for each of the 6 goal codes. The share of the 288 cases where it does, for
// the network with beta and every natural death k_i scaled (docs/model.md, "The immune network's band").
double own_antibody_share(double beta, double death_scale) {
  Network def = default_network();
  def.beta = beta;
  for (Antibody& a : def.antibodies) a.natural_death *= death_scale;
  const ImmuneNetwork net(def);
  int cases = 0, own = 0;
  for (unsigned prior_goal : kGoalCodes)
    for (const char* prior_obstacle : kPriorObstacles) {
      Decider prior{net, net.rest()};
      for (int k = 0; k < 10; ++k) prior.decide(bits(prior_obstacle), prior_goal);
      for (unsigned g : kGoalCodes) {
        Decider d = prior;
        d.decide(0, g);
        const int w = d.decide(0, g);
        ++cases;
        own += w == kGoalS1 + (g == 0 ? 5 : 4 - std::countr_zero(g));
      }
    }
  return static_cast<double>(own) / cases;
}

// The selection holds in a band of k / beta only: where no antibody's stimulation outgrows its natural death
// (beta small, k large) the goal's antibody never clears the threshold, and where several do (beta large, k
// small) their levels reach the clip level_max = 1.5 together and the tie goes to the lowest index. The map
// is printed for docs/model.md; the band's edges are pinned.
TEST(ImmuneNetwork, SelectionHoldsOnlyInABandOfBetaAndNaturalDeath) {
  const double betas[] = {0.8, 0.85, 0.9, 0.95, 1.0, 1.05, 1.1, 1.15, 1.2, 1.25, 1.3, 1.5, 2.0};
  const double scales[] = {0.8, 0.85, 0.9, 0.95, 1.0, 1.05, 1.1, 1.15, 1.2};
  std::cout << "criterion (a), % of 288 cases; rows: natural death scale, columns: beta\n      ";
  for (double b : betas) std::cout << std::setw(5) << b;
  std::cout << "\n";
  for (double k : scales) {
    std::cout << std::setw(6) << k;
    for (double b : betas) std::cout << std::setw(5) << std::lround(100 * own_antibody_share(b, k));
    std::cout << "\n";
  }
  EXPECT_EQ(own_antibody_share(1.0, 1.0), 1.0);   // SPEC 4's constants
  EXPECT_EQ(own_antibody_share(1.15, 1.0), 1.0);  // the band reaches 15% up in beta
  EXPECT_LT(own_antibody_share(1.25, 1.0), 0.5);  // but not 25%
  EXPECT_EQ(own_antibody_share(1.2, 1.2), 1.0);   // along its diagonal: k / beta is what counts
  EXPECT_EQ(own_antibody_share(1.0, 0.9), 1.0);   // and 10% down in k
  EXPECT_EQ(own_antibody_share(0.8, 1.0), 0.0);   // below it the goal's antibody never wins
  EXPECT_LT(own_antibody_share(2.0, 1.0), 0.5);   // far above it, the ties at the clip decide
  EXPECT_LT(own_antibody_share(1.0, 1.2), 0.5);
}

// Winners of the first decisions from rest with the goal ahead (SPEC 4).
TEST(ImmuneNetwork, WinnersFromRestWithTheGoalAhead) {
  const ImmuneNetwork net(default_network());
  constexpr unsigned ahead = 0b00100;
  struct Case {
    const char* obstacle;
    std::vector<int> winners;
  };
  const Case cases[] = {
      {"00100", {kRS2}},         {"01100", {kRS2}}, {"11100", {kRM3, kRS2}},
      {"00110", {kLS4}},         {"00111", {kLM5, kLS4}}, {"11111", {kTurnBack6}},
  };
  for (const Case& c : cases) {
    Decider d{net, net.rest()};
    for (std::size_t k = 0; k < c.winners.size(); ++k)
      EXPECT_EQ(d.decide(bits(c.obstacle), ahead), c.winners[k]) << c.obstacle << " decision " << k + 1;
  }
  // After three free decisions, an obstacle ahead: Front (antibody 9) at first, RS from the second.
  Decider d{net, net.rest()};
  for (int k = 0; k < 3; ++k) EXPECT_EQ(d.decide(0, ahead), kGoalS3);
  EXPECT_EQ(d.decide(bits("00100"), ahead), kGoalS3);
  for (int k = 0; k < 5; ++k) EXPECT_EQ(d.decide(bits("00100"), ahead), kRS2) << "decision " << k + 2;
}

TEST(ImmuneNetwork, RestIsZeroLevelsAndConcentrationsStayInTheirBounds) {
  const Network def = default_network();
  const ImmuneNetwork net(def);
  ImmuneState s = net.rest();
  for (int i = 0; i < 12; ++i) {
    EXPECT_EQ(s.level[i], 0.0);
    EXPECT_DOUBLE_EQ(s.concentration[i], 1.0 / (1.0 + std::exp(0.5)));
  }
  for (unsigned o = 0; o < 32; ++o) {
    net.update(o, 0b01000, s);
    for (int i = 0; i < 12; ++i) {
      EXPECT_GE(s.level[i], def.level_min);
      EXPECT_LE(s.level[i], def.level_max);
      EXPECT_EQ(s.concentration[i], 1.0 / (1.0 + std::exp(def.squash_offset - s.level[i])));
    }
  }
}

TEST(ImmuneNetwork, WinnerTiesGoToTheLowestIndexAndNoneBelowTheThreshold) {
  const ImmuneNetwork net(default_network());
  ImmuneState s = net.rest();
  EXPECT_EQ(net.winner(s), 0);  // all equal at rest
  for (int i = 0; i < 12; ++i) s.concentration[i] = 0.18;
  EXPECT_EQ(net.winner(s), -1);
  s.concentration[5] = 0.5;
  s.concentration[8] = 0.5;
  EXPECT_EQ(net.winner(s), 5);
}

}  // namespace
}  // namespace stigmergy
