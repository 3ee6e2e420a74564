// portable_exp (control/portable_exp.hpp): glibc's FMA build's bits, computed the same way on every machine.
#include "control/portable_exp.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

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
  // Below 2^-54, 1 + x; at 512 and beyond, the libm's exp, which overflows and underflows as exp must.
  EXPECT_EQ(portable_exp(1e-17), 1.0);
  EXPECT_EQ(portable_exp(-1e-300), 1.0);
  EXPECT_EQ(portable_exp(1000.0), std::numeric_limits<double>::infinity());
  EXPECT_EQ(portable_exp(-1000.0), 0.0);
  EXPECT_TRUE(std::isnan(portable_exp(std::numeric_limits<double>::quiet_NaN())));
}

// Within one unit in the last place of exp computed in long double, over the algorithm's whole range: a
// wrong table entry or coefficient fails this on any machine.
TEST(PortableExp, WithinOneUlpOfLongDoubleExp) {
  std::mt19937_64 gen(7);
  std::uniform_real_distribution<double> arg(-511.0, 511.0);
  for (int i = 0; i < 200000; ++i) {
    const double x = i % 2 == 0 ? arg(gen) : arg(gen) / 256.0;
    const double got = portable_exp(x);
    const long double want = std::exp(static_cast<long double>(x));
    const double ulp = std::nextafter(got, std::numeric_limits<double>::infinity()) - got;
    ASSERT_LE(std::abs(static_cast<long double>(got) - want), static_cast<long double>(ulp)) << "x = " << x;
  }
}

// Where glibc (2.28 and later) runs its FMA build, x86-64 with FMA and AVX2 as on the machine that pinned our
// hashes, every argument gives glibc's bits exactly: uniformly over the immune network's range, and over
// random bit patterns of the whole range the algorithm covers. Elsewhere glibc's exp is another build (that
// is why portable_exp exists) and there is nothing to compare with.
TEST(PortableExp, SameBitsAsGlibcFmaBuild) {
#if defined(__x86_64__) && defined(__GLIBC__) && (__GLIBC__ > 2 || __GLIBC_MINOR__ >= 28)
  __builtin_cpu_init();
  if (!__builtin_cpu_supports("fma") || !__builtin_cpu_supports("avx2"))
    GTEST_SKIP() << "glibc's exp here is not its FMA build";
  std::mt19937_64 gen(11);
  std::uniform_real_distribution<double> network(-3.0, 3.0);
  for (int i = 0; i < 4000000; ++i) {
    const double x = network(gen);
    ASSERT_EQ(bits(portable_exp(x)), bits(std::exp(x))) << "x = " << x;
  }
  for (int i = 0; i < 4000000; ++i) {
    // Exponents 2^-60 .. 2^9, either sign, any mantissa.
    const std::uint64_t r = gen();
    const std::uint64_t exponent = 0x3c3 + (r >> 58) % (0x408 - 0x3c3);
    const double x = std::bit_cast<double>((r & 0x800fffffffffffffu) | exponent << 52);
    ASSERT_EQ(bits(portable_exp(x)), bits(std::exp(x))) << "x = " << x;
  }
#else
  GTEST_SKIP() << "not glibc 2.28 or later on x86-64";
#endif
}

}  // namespace
}  // namespace stigmergy
