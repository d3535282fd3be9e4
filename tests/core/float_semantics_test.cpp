// The float-semantics guard (guards.hpp), built three ways (CMakeLists.txt):
//  CoreFloatSemantics        the normal build, with quadcheck::core's flags;
//  CoreFloatSemanticsNative  -O2 -march=native added: -ffp-contract=off still
//                            comes from quadcheck::core and must hold;
//  CoreFloatSemanticsFma     NOT linked to quadcheck::core, -O2 -march=native
//                            -ffp-contract=fast: the probe must detect the fused
//                            multiply-add (QUADCHECK_EXPECT_CONTRACTION), so the
//                            guard is shown able to fail.
#include <gtest/gtest.h>

#include <cstdio>

#include "quadcheck/core/float_bits.hpp"
#include "quadcheck/core/guards.hpp"

#ifndef QUADCHECK_GUARD_SUITE
#define QUADCHECK_GUARD_SUITE CoreFloatSemantics
#endif

namespace {

namespace core = quadcheck::core;

float probe() {
  // 1 + 2^-12 squared is 1 + 2^-11 + 2^-24, a tie between 1 + 2^-11 and
  // 1 + 2^-11 + 2^-23 that rounds to even: 1 + 2^-11. Unfused: 0; fused: 2^-24.
  volatile float a = 1.0F + 0x1p-12F, b = 1.0F + 0x1p-12F, c = -(1.0F + 0x1p-11F);
  return core::contraction_probe(a, b, c);
}

#ifndef QUADCHECK_EXPECT_CONTRACTION
TEST(QUADCHECK_GUARD_SUITE, ProbeGivesTheUnfusedResult) {
  const float r = probe();
  EXPECT_EQ(core::bits(r), 0x00000000u) << std::hexfloat << r;
  EXPECT_TRUE(core::float_semantics_ok());
}
#else
TEST(QUADCHECK_GUARD_SUITE, ProbeDetectsContraction) {
#if !defined(__FMA__)
  GTEST_SKIP() << "this CPU has no FMA: -march=native cannot contract";
#else
  const float r = probe();
  // fma(a, b, c) = 2^-24 = 0x33800000 exactly
  EXPECT_EQ(core::bits(r), 0x33800000u) << std::hexfloat << r;
  EXPECT_FALSE(core::float_semantics_ok());
#endif
}
#endif

}  // namespace
