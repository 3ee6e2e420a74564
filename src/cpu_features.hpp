// Code compiled a second time for an extension of the instruction set and chosen at run time by the
// processor (issue 11: the concentration detectors' AVX2 loops, the immune network's FMA update). Each such
// build does the same IEEE operations as the generic one, so the choice changes no bit.
#pragma once

// GCC and Clang compile a function for another instruction set by an attribute, on x86-64; elsewhere the
// attribute is empty (the second build is the generic one again) and no extension is reported.
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define STIGMERGY_TARGET(isa) [[gnu::target(isa)]]
#define STIGMERGY_X86_TARGETS 1
#else
#define STIGMERGY_TARGET(isa)
#define STIGMERGY_X86_TARGETS 0
#endif

namespace stigmergy {

// Whether this processor has AVX2, and FMA, asked once.
inline bool cpu_has_avx2() {
#if STIGMERGY_X86_TARGETS
  static const bool has = (__builtin_cpu_init(), __builtin_cpu_supports("avx2"));
  return has;
#else
  return false;
#endif
}

inline bool cpu_has_fma() {
#if STIGMERGY_X86_TARGETS
  static const bool has = (__builtin_cpu_init(), __builtin_cpu_supports("fma"));
  return has;
#else
  return false;
#endif
}

}  // namespace stigmergy
