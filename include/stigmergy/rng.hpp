// Randomness: every draw comes from a run's own seeded generator (habit 10).
#pragma once

#include <cstdint>
#include <random>
#include <string>
#include <string_view>

namespace stigmergy {

// splitmix64 (Steele, Lea and Flood 2014): mixes a seed and stream numbers into a generator seed, so that
// the streams of (seed, run, robot) are unrelated.
std::uint64_t mix_seed(std::uint64_t seed, std::uint64_t stream_a, std::uint64_t stream_b = 0);

// std::mt19937_64 is specified bit for bit by the standard; the standard's distributions are not (libstdc++
// and libc++ differ), so the conversions below are ours and are part of the reproducibility contract.
class Rng {
 public:
  explicit Rng(std::uint64_t seed = 0) : engine_(seed) {}
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }  // [0, 1)
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  bool coin() { return (engine_() >> 63) != 0; }
  // Uniform integer in [0, n), by rejection (no modulo bias).
  std::uint64_t below(std::uint64_t n);
  bool operator==(const Rng&) const = default;  // the same state: the same draws from here on

  // The engine's whole state in the standard's text form (the 312 words and the position), so that a saved
  // world (Python's pickle) continues with the same draws; set_state() is false, leaving the generator as it
  // was, when the text is not such a state.
  std::string state() const;
  bool set_state(std::string_view text);

 private:
  std::mt19937_64 engine_;
};

}  // namespace stigmergy
