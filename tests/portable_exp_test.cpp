// portable_exp (control/portable_exp.hpp): glibc's FMA build's bits, computed the same way on every machine.
#include "control/portable_exp.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <utility>

namespace stigmergy {
namespace {

std::uint64_t bits(double x) { return std::bit_cast<std::uint64_t>(x); }

// Values that do not depend on any libm: e^0 = 1, and e^1, e^-1, e^0.5 correctly rounded (their bits from the
// digits of e: 2.718281828459045 235..., 0.367879441171442 321..., 1.648721270700128 146...).
TEST(PortableExp, KnownValues) {
  EXPECT_EQ(bits(portable_exp(0.0)), bits(1.0));
  EXPECT_EQ(bits(portable_exp(1.0)), 0x4005bf0a8b145769u);
  EXPECT_EQ(bits(portable_exp(-1.0)), 0x3fd78b56362cef38u);
  EXPECT_EQ(bits(portable_exp(0.5)), 0x3ffa61298e1e069cu);
  // Below 2^-54, 1 + x; beyond 1024, infinity or 0.
  EXPECT_EQ(portable_exp(1e-17), 1.0);
  EXPECT_EQ(portable_exp(-1e-300), 1.0);
  EXPECT_EQ(portable_exp(2000.0), std::numeric_limits<double>::infinity());
  EXPECT_EQ(portable_exp(-2000.0), 0.0);
  // Between 512 and 1024 glibc's special case: overflow past about 709.78, subnormals below about -708.4.
  EXPECT_EQ(portable_exp(710.0), std::numeric_limits<double>::infinity());
  EXPECT_EQ(bits(portable_exp(-745.0)), 1u);  // e^-745 rounds to the smallest subnormal
  EXPECT_EQ(portable_exp(-746.0), 0.0);
  EXPECT_EQ(portable_exp(-std::numeric_limits<double>::infinity()), 0.0);
  EXPECT_TRUE(std::isnan(portable_exp(std::numeric_limits<double>::quiet_NaN())));
}

// Within one unit in the last place of exp computed in long double, over the algorithm's whole range: a
// gross error (a wrong table entry or coefficient beyond its last bits, a lost term) fails this anywhere.
TEST(PortableExp, WithinOneUlpOfLongDoubleExp) {
  std::mt19937_64 gen(7);
  std::uniform_real_distribution<double> arg(-1000.0, 700.0);
  for (int i = 0; i < 200000; ++i) {
    const double x = i % 2 == 0 ? arg(gen) : arg(gen) / 256.0;
    const double got = portable_exp(x);
    const long double want = std::exp(static_cast<long double>(x));
    if (got == 0.0 || !std::isnormal(got)) continue;  // the subnormals round to fewer bits
    const double ulp = std::nextafter(got, std::numeric_limits<double>::infinity()) - got;
    ASSERT_LE(std::abs(static_cast<long double>(got) - want), static_cast<long double>(ulp)) << "x = " << x;
  }
}

// The bits on any machine, pinned: glibc's FMA build's values (equal on the machine that pinned them). First
// arguments where rounding a fused multiply-add apart changes the result (found by search: the polynomial's
// low part, the final scaling) or where C2's last bit does; then a hash of a million arguments over the whole
// range, from the standard's exactly specified generator. The other fusions, and the last bits of C5 or of a
// table tail, changed no result in 300,000,000 arguments each: only the transcription and the comparison with
// glibc (below) stand for them.
TEST(PortableExp, PinnedBits) {
  const std::pair<std::uint64_t, std::uint64_t> cases[] = {
      {0x3fe43c4d9d60b538u, 0x3ffe1cdfb603d41fu}, {0xc008cf674261f3f8u, 0x3fa709301e1ffc41u},
      {0xbfe67895f1e032f8u, 0x3fdfb6031aaadf61u}, {0x4007e59dffe57ed6u, 0x4033d41549c31094u},
      {0x3fe3fe4e6b03afc0u, 0x3ffde2c0e562e059u}, {0xc00070a39352f6a8u, 0x3fc06559209c8d69u},
      {0x3f686916557eae72u, 0x3ff00c393418a81au}, {0xbff99b2e48ae5ec4u, 0x3fc9d5313ceabf10u},
      {0xbfd9c46dccd8fbc0u, 0x3fe564ed0ffd0a96u}};
  for (const auto& [x, want] : cases) EXPECT_EQ(bits(portable_exp(std::bit_cast<double>(x))), want) << std::hex << x;
  std::mt19937_64 gen(2026);
  std::uint64_t hash = 0xcbf29ce484222325u;  // FNV-1a over the results' bytes
  for (int i = 0; i < 1000000; ++i) {
    const std::uint64_t r = gen();
    double x;
    if (i % 2 == 0) {
      x = -3.0 + 6.0 * (static_cast<double>(r >> 11) * 0x1p-53);
    } else {  // exponents 2^-60 .. 2^12, either sign, any mantissa
      const std::uint64_t exponent = 0x3c3 + gen() % (0x40c - 0x3c3);
      x = std::bit_cast<double>((r & 0x800fffffffffffffu) | exponent << 52);
    }
    const std::uint64_t v = bits(portable_exp(x));
    for (int k = 0; k < 8; ++k) {
      hash ^= (v >> (8 * k)) & 0xffu;
      hash *= 0x100000001b3u;
    }
  }
  EXPECT_EQ(hash, 0x9bd72512d00f351cu);
}

// Where glibc (2.28 and later, x86-64) runs a build that fuses the multiply-adds (FMA with AVX2, or FMA4), as
// on the machine that pinned our hashes, every argument gives glibc's bits exactly: uniformly over the immune
// network's range, and over random bit patterns of the whole range (|x| up to 4096, glibc's special case from
// 512). Which build runs is asked of glibc itself, at an argument where the two differ; where it rounds each
// product apart there is nothing to compare with (that is why portable_exp exists).
TEST(PortableExp, SameBitsAsGlibcFmaBuild) {
#if defined(__x86_64__) && defined(__GLIBC__) && (__GLIBC__ > 2 || __GLIBC_MINOR__ >= 28)
  // volatile: a constant argument would be folded by the compiler (correctly rounded, by MPFR), not glibc's.
  volatile double probe = std::bit_cast<double>(std::uint64_t{0x3fe43c4d9d60b538u});
  const std::uint64_t fused = 0x3ffe1cdfb603d41fu, apart = 0x3ffe1cdfb603d41eu;
  const std::uint64_t libm = bits(std::exp(probe));
  if (libm == apart) GTEST_SKIP() << "glibc's exp here is the build that rounds each product apart";
  ASSERT_EQ(libm, fused) << "glibc's exp is neither of its x86-64 builds";
  std::mt19937_64 gen(11);
  std::uniform_real_distribution<double> network(-3.0, 3.0);
  for (int i = 0; i < 4000000; ++i) {
    const double x = network(gen);
    ASSERT_EQ(bits(portable_exp(x)), bits(std::exp(x))) << "x = " << x;
  }
  for (int i = 0; i < 4000000; ++i) {
    const std::uint64_t r = gen();
    const std::uint64_t exponent = 0x3c3 + gen() % (0x40c - 0x3c3);
    const double x = std::bit_cast<double>((r & 0x800fffffffffffffu) | exponent << 52);
    ASSERT_EQ(bits(portable_exp(x)), bits(std::exp(x))) << "x = " << x;
  }
#else
  GTEST_SKIP() << "not glibc 2.28 or later on x86-64";
#endif
}

}  // namespace
}  // namespace stigmergy
