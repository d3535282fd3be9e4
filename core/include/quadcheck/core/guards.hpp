// quadcheck core: what bit-exactness needs from the build.
//
// The model is exact only if every float operation is one IEEE binary32
// operation: no excess precision (FLT_EVAL_METHOD 0), no contraction of a*b+c
// into a fused multiply-add, no value-changing optimisation. The CMake target
// quadcheck::core carries -ffp-contract=off to everything that links it; the
// checks below catch what can be caught at compile time, and
// contraction_probe() lets a test (and the quadcheck command at start-up)
// catch the rest at run time, compiled with the including file's own flags.
#pragma once

#include <cfloat>

#if defined(__FAST_MATH__)
#error "quadcheck core: -ffast-math changes float results; build without it"
#endif
#if defined(__FINITE_MATH_ONLY__) && __FINITE_MATH_ONLY__
#error "quadcheck core: -ffinite-math-only breaks NaN and infinity handling"
#endif
static_assert(FLT_EVAL_METHOD == 0, "quadcheck core: float expressions must evaluate in float");

#if defined(__clang__)
#pragma STDC FP_CONTRACT OFF
#endif

namespace quadcheck::core {

// a * b + c with two roundings, as the model needs it. A build that fuses it
// returns the singly-rounded fma instead. With a = b = 1 + 2^-12 and
// c = -(1 + 2^-11) the exact product 1 + 2^-11 + 2^-24 is a tie that rounds to
// even, 1 + 2^-11, so the unfused result is 0 and the fused one 2^-24.
inline float contraction_probe(float a, float b, float c) { return a * b + c; }

// True when `volatile` inputs through contraction_probe give the unfused
// answer, and a float sum is not carried in wider precision.
inline bool float_semantics_ok() {
  volatile float a = 1.0F + 0x1p-12F, b = 1.0F + 0x1p-12F, c = -(1.0F + 0x1p-11F);
  if (contraction_probe(a, b, c) != 0.0F) return false;
  // Excess precision: (big + 1) - big is 0 in binary32, 1 in wider formats.
  volatile float big = 0x1p24F, one = 1.0F;
  const float sum = big + one;
  return sum - big == 0.0F;
}

}  // namespace quadcheck::core
