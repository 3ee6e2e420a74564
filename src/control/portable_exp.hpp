// exp(x) with the same bits on every machine: the immune network's squashing (SPEC 4) calls it hundreds of
// times a decision, and the pinned hashes must not depend on which libm build a processor gets.
//
// glibc (2.28 and later) picks its exp by processor: on x86-64 with FMA and AVX2 (or FMA4) a build whose
// compiler fused the algorithm's multiply-adds, on other x86-64 one that rounds each product and sum apart, and
// the two differ in the last bit for some arguments; other architectures, C libraries and compilers fuse as
// they do. This is that algorithm (ARM's optimized-routines, Szabolcs Nagy; glibc's
// sysdeps/ieee754/dbl-64/e_exp.c) with every multiply-add that glibc 2.36's FMA build fuses written as
// std::fma, in the same order, so that it gives exactly that build's bits, the ones our hashes were pinned
// with, wherever std::fma is correctly rounded as the C standard requires (in hardware or not). Equal to
// glibc's exp over 2,000,000,000 arguments here (docs/model.md, PortableExp).
//
// exp(x) = 2^(k/N) e^r with k = round(x N / ln 2), N = 128, r = x - k ln 2 / N in [-ln 2 / 2N, ln 2 / 2N]:
// 2^(k/N) from the table (its head with the exponent k / N added to the bits, and a tail that corrects the
// head's rounding), e^r - 1 by a degree-5 polynomial.
#pragma once

#include <bit>
#include <cmath>
#include <cfloat>
#include <cstdint>
#include <limits>

namespace stigmergy {

// Each operation rounded once to double, as the transcription assumes (not x87's extended precision).
static_assert(FLT_EVAL_METHOD == 0, "portable_exp needs double arithmetic evaluated in double");

namespace exp_detail {

inline constexpr int kTableBits = 7;
inline constexpr std::uint64_t kTable[2 << kTableBits] = {
#include "control/exp_table.inc"
};
// The constants of glibc's __exp_data (e_exp_data.c): N / ln 2, -ln 2 / N in two parts (the high part with
// trailing zero bits, so that k times it is exact), 1.5 * 2^52 (adding it rounds to an integer in the low
// bits), and the minimax coefficients C2..C5 of e^r - 1 - r.
inline constexpr double kInvLn2N = std::bit_cast<double>(std::uint64_t{0x40671547652b82fe});
inline constexpr double kNegLn2HiN = std::bit_cast<double>(std::uint64_t{0xbf762e42fefa0000});
inline constexpr double kNegLn2LoN = std::bit_cast<double>(std::uint64_t{0xbd0cf79abc9e3b3a});
inline constexpr double kShift = std::bit_cast<double>(std::uint64_t{0x4338000000000000});
inline constexpr double kC2 = std::bit_cast<double>(std::uint64_t{0x3fdffffffffffdbd});
inline constexpr double kC3 = std::bit_cast<double>(std::uint64_t{0x3fc555555555543c});
inline constexpr double kC4 = std::bit_cast<double>(std::uint64_t{0x3fa55555cf172b91});
inline constexpr double kC5 = std::bit_cast<double>(std::uint64_t{0x3f81111167a4d017});

// glibc's special case for 512 <= |x| < 1024 (its specialcase()), where 2^(k/N) itself may overflow or
// fall into the subnormals: the scale is built 2^1009 lower (k > 0) or 2^1022 higher (k < 0) and corrected
// after, the result near the subnormals rounded once, as glibc's FMA build computes them.
[[gnu::noinline]] inline double exp_special_case(double tmp, std::uint64_t sbits, std::uint64_t ki) {
  if ((ki & 0x80000000u) == 0) {
    const double scale = std::bit_cast<double>(sbits - (std::uint64_t{1009} << 52));
    return 0x1p1009 * std::fma(scale, tmp, scale);
  }
  const double scale = std::bit_cast<double>(sbits + (std::uint64_t{1022} << 52));
  const double st = scale * tmp;
  double y = scale + st;
  if (y < 1.0) {
    double lo = scale - y + st;
    const double hi = 1.0 + y;
    lo = 1.0 - hi + y + lo;
    y = (hi + lo) - 1.0;
    if (y == 0.0) y = 0.0;  // never -0
  }
  return 0x1p-1022 * y;
}

}  // namespace exp_detail

// For 2^-54 <= |x| < 1024 the algorithm above (from 512 with glibc's special case); below, 1 + x; beyond, 0
// or infinity, and 1 + x for infinity and NaN, as glibc returns them (without setting errno).
[[gnu::always_inline]] inline double portable_exp(double x) {
  using namespace exp_detail;
  const std::uint64_t ix = std::bit_cast<std::uint64_t>(x);
  const unsigned abstop = static_cast<unsigned>(ix >> 52) & 0x7ffu;
  bool large = false;
  if (abstop - 0x3c9u >= 0x3fu) [[unlikely]] {
    if (abstop < 0x3c9u) return 1.0 + x;
    if (abstop >= 0x409u) {  // |x| >= 1024
      if (ix == 0xfff0000000000000u) return 0.0;
      if (abstop == 0x7ffu) return 1.0 + x;
      return ix >> 63 ? 0.0 : std::numeric_limits<double>::infinity();
    }
    large = true;
  }
  const double shifted = std::fma(x, kInvLn2N, kShift);  // k in the low bits
  const std::uint64_t ki = std::bit_cast<std::uint64_t>(shifted);
  const double kd = shifted - kShift;
  double r = std::fma(kd, kNegLn2HiN, x);
  r = std::fma(kd, kNegLn2LoN, r);
  const std::uint64_t idx = 2 * (ki % (1u << kTableBits));
  const std::uint64_t top = ki << (52 - kTableBits);
  const double tail = std::bit_cast<double>(kTable[idx]);
  const std::uint64_t sbits = kTable[idx + 1] + top;  // 2^(k/N) without its tail
  const double r2 = r * r;
  const double low = std::fma(std::fma(r, kC3, kC2), r2, tail + r);
  const double tmp = std::fma(r2 * r2, std::fma(r, kC5, kC4), low);  // ~ tail + e^r - 1
  if (large) [[unlikely]] return exp_special_case(tmp, sbits, ki);
  const double scale = std::bit_cast<double>(sbits);
  return std::fma(scale, tmp, scale);
}

}  // namespace stigmergy
