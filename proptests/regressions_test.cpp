// Regression vectors: the minimal counterexamples of the kernel-invariance
// searches (QUADCHECK_PROP_UNGUARDED=1, docs/properties.md), each with what
// the kernel does and the oracle class the judge gives it.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "quadcheck/core/kernel.hpp"
#include "quadcheck/oracle/oracle.hpp"
#include "quadcheck/vectors/io.hpp"

namespace qv = quadcheck::vectors;
namespace qo = quadcheck::oracle;
namespace core = quadcheck::core;

namespace {

qv::Vector parse(const std::string& line) {
  qv::Vector v;
  qv::parse_vector_line(line, v);
  return v;
}
qv::Result model(const qv::Vector& v) {
  return qv::core_result(v.id, core::evaluate(v.input()));
}
qo::Class cls(const qv::Vector& v) { return qo::judge(v, model(v)).cls; }
std::string name(const qv::Vector& v) {
  const auto j = qo::judge(v, model(v));
  return std::string(qo::class_name(j.cls)) + " (" + j.explanation + ")";
}

// Found by KernelModel.InvariantUnderPositivePowerOfTwoScaling (seed 0):
// gen --family sphere --rays grazing, vector 0, and the same with every
// coefficient times 2^-100.
const char* kGrazing =
    R"({"id":"grazing/00000/angle=1e-07","num_quads":1,"ray":["0xBF075676","0xBFA923B0","0xC13535F2","0x3DC7B046","0x3E2F878A","0x3F7AF901"],"quads":[["0x3E8BEF27","0x00000000","0x00000000","0x3E3D49E3","0x3E8BEF27","0x00000000","0x3E659250","0x3E8BEF27","0x3B6AA953","0xBF30E73C"]]})";

}  // namespace

TEST(Regressions, PowerOfTwoScalingUnderflowChangesTheKernel) {
  const qv::Vector v = parse(kGrazing);
  qv::Vector w = v;
  for (auto& x : w.quads[0]) x = static_cast<float>(std::ldexp(static_cast<double>(x), -100));
  const auto a = core::evaluate(v.input()), b = core::evaluate(w.input());
  EXPECT_NE(core::bits(a.words[0]), core::bits(b.words[0]));  // t 0x4132827F vs 0x41329732
  EXPECT_EQ(core::bits(a.words[0]), 0x4132827Fu);
  EXPECT_EQ(core::bits(b.words[0]), 0x41329732u);
  // The truth is the same for both (scaling invariance of (b)).
  EXPECT_EQ(core::bits(qo::reference(v, qo::Which::kGeometric).words[0]),
            core::bits(qo::reference(w, qo::Which::kGeometric).words[0]));
  std::printf("original: %s\nscaled 2^-100: %s\n", name(v).c_str(), name(w).c_str());
  // A near-tangent ray (angle 1e-7) whose exact disc is < 0: the truth
  // misses; the kernel hits by rounding in both (disc 2^-17, and 0 after
  // underflow when scaled), at different t.
  EXPECT_LT(qo::reference(v, qo::Which::kGeometric).index, 0);
  EXPECT_EQ(cls(v), qo::Class::kFlipDiscSign);
  EXPECT_EQ(cls(w), qo::Class::kFlipDiscSign);
}

TEST(Regressions, DirectionScalingChangesARoundedDecision) {
  // Found by KernelModel.DirectionScalingAwayFromThresholds (unguarded): the
  // same vector with the direction times 2^-30. The kernel's rounded tangent
  // hit (flip_disc_sign) becomes a miss, which is the truth for both.
  const qv::Vector v = parse(kGrazing);
  qv::Vector w = v;
  for (auto& x : w.ray.direction) x = static_cast<float>(std::ldexp(static_cast<double>(x), -30));
  EXPECT_TRUE(core::evaluate(v.input()).hit());
  EXPECT_FALSE(core::evaluate(w.input()).hit());
  EXPECT_LT(qo::reference(w, qo::Which::kGeometric).index, 0);
  EXPECT_EQ(cls(v), qo::Class::kFlipDiscSign);
  EXPECT_EQ(cls(w), qo::Class::kAgreesExactly) << name(w);
}

TEST(Regressions, DirectionScalingPastTheCap) {
  // Unit sphere at z = 1.5e6 from the origin: t = 1499999 > the cap, kernel
  // misses (the truth hits: geom_beyond_cap); direction times 2 brings t
  // under the cap and the kernel hits.
  const qv::Vector v =
      parse(R"({"id":"cap","num_quads":1,"ray":[0,0,0,0,0,1],"quads":[[1,0,0,0,1,0,0,1,-1500000,2249999900000]]})");
  qv::Vector w = v;
  w.ray.direction[2] = 2;
  EXPECT_FALSE(core::evaluate(v.input()).hit());
  EXPECT_TRUE(core::evaluate(w.input()).hit());
  EXPECT_EQ(cls(v), qo::Class::kGeomBeyondCap) << name(v);
}

TEST(Regressions, DirectionScalingAcrossTheEpsilon) {
  // Unit sphere from (0,0,-1.001) along +z: near root 0.001 > eps. Direction
  // times 2: the near root 0.0005 is below eps; kernel and truth both take
  // the far root (the epsilon is absolute, not scale-free).
  const qv::Vector v =
      parse(R"({"id":"eps","num_quads":1,"ray":[0,0,-1.001,0,0,1],"quads":[[1,0,0,0,1,0,0,1,0,-1]]})");
  qv::Vector w = v;
  w.ray.direction[2] = 2;
  const float t = core::evaluate(v.input()).words[0], t2 = core::evaluate(w.input()).words[0];
  EXPECT_LT(t, 0.0011F);
  EXPECT_GT(t2, 1.0F);  // far root (2.001 / 2), not 0.001 / 2
  EXPECT_GT(qo::reference(w, qo::Which::kGeometric).t, 1.0);
  EXPECT_EQ(cls(w), qo::Class::kRoundingOnly) << name(w);
}

TEST(Regressions, NegativeFactorSwapsTheRoots) {
  // Unit sphere times -1 from (-3,0,0): A < 0, so t0 is the larger root; the
  // kernel takes t = 4, the truth t = 2 (scaling by -1 is invariant for (b)).
  const qv::Vector v =
      parse(R"({"id":"neg","num_quads":1,"ray":[-3,0,0,1,0,0],"quads":[[-1,0,0,0,-1,0,0,-1,0,1]]})");
  EXPECT_EQ(core::bits(core::evaluate(v.input()).words[0]), core::bits(4.0F));
  EXPECT_EQ(core::bits(qo::reference(v, qo::Which::kGeometric).words[0]), core::bits(2.0F));
  EXPECT_EQ(cls(v), qo::Class::kGeomNegativeAFarRoot);
}

TEST(Regressions, ReorderingAFloatTie) {
  // x^2 - (1 - 2^-24) and x^2 - 1 from (-3,0,0): both float candidates are
  // t = 2 (a float tie; first wins), exactly the first is farther. Swapping
  // the order changes the kernel's index and keeps its t; the truth's index
  // follows the quadric.
  const char* line =
      R"({"id":"tie","num_quads":2,"ray":[-3,0,0,1,0,0],"quads":[[1,0,0,0,0,0,0,0,0,"0xBF7FFFFF"],[1,0,0,0,0,0,0,0,0,-1]]})";
  const qv::Vector v = parse(line);
  qv::Vector w = v;
  std::swap(w.quads[0], w.quads[1]);
  const auto a = core::evaluate(v.input()), b = core::evaluate(w.input());
  EXPECT_EQ(core::bits(a.words[0]), core::bits(b.words[0]));
  EXPECT_EQ(a.words[7], 0.0F);
  EXPECT_EQ(b.words[7], 0.0F);  // index 0 in both orders: a different quadric
  EXPECT_EQ(qo::reference(v, qo::Which::kGeometric).index, 1);
  EXPECT_EQ(qo::reference(w, qo::Which::kGeometric).index, 0);
  EXPECT_EQ(cls(v), qo::Class::kFlipNearest) << name(v);
  EXPECT_EQ(cls(w), qo::Class::kAgreesExactly) << name(w);
}

TEST(Regressions, PowerOfTwoScalingHiddenUnderflow) {
  // Found by KernelModel.InvariantUnderPositivePowerOfTwoScaling before its
  // guard covered untraced products: coefficients times 2^-62. Every traced
  // value stays normal, but B*B (~2^-124) inside disc leaves the normal
  // range, and t moves by one ulp.
  const qv::Vector v = parse(
      R"({"id":"secondary/00000/off=8.34e-07/entering","num_quads":1,"ray":["0x3F8D8A3F","0x3FD23E88","0xBFC033E6","0x3E9E263E","0xBF6E9D65","0x3E41BFAA"],"quads":[["0x40098036","0xBFB183BA","0x3F07D545","0x3F9FA5F1","0x402587CE","0x3F1E530E","0xBF92A3AE","0x3FACAAE5","0x3F317CD8","0x3E951452"]]})");
  qv::Vector w = v;
  for (auto& x : w.quads[0]) x = static_cast<float>(std::ldexp(static_cast<double>(x), -62));
  EXPECT_EQ(core::bits(core::evaluate(v.input()).words[0]), 0x3E7550DCu);
  EXPECT_EQ(core::bits(core::evaluate(w.input()).words[0]), 0x3E7550DBu);
  std::printf("original: %s\nscaled: %s\n", name(v).c_str(), name(w).c_str());
  EXPECT_EQ(cls(w), qo::Class::kRoundingOnly);
}

TEST(Regressions, FilteredReferencePointDoubleUnderCancellation) {
  // Found by Bounds.HitPointOnSurfaceWithinBound (proptests/bounds_test.cpp):
  // p_x = o_x + t d_x = -2^-21 + 524286.4375... * 2^-40 cancels 19 bits. On
  // the filtered path Reference::point[0] is the midpoint of an interval that
  // rounds to one float (the word is right) but is -0x1.9p-40, 2^-37.5
  // relative from the exact -0x1.8ffffffff7748p-40: within one float ulp,
  // as oracle.hpp now states, and no closer. The exact path's double is
  // the nearest one. Asserted: the words of both paths are identical and
  // correct; the exact path's double is the nearest; the filtered double is
  // within one float ulp (all the filtered path guarantees).
  const qv::Vector v = parse(
      R"({"id":"p","num_quads":1,"ray":["0xB5000000","0xB5000000","0xB5000000","0x2B800000","0xAC800000","0xAC800000"],"quads":[["0x8E800000","0x8E800000","0x8E800000","0x8E800000","0x8D800000","0x8D800000","0x00000000","0x0D800000","0x00000000","0x00000000"]]})");
  qo::Options exact;
  exact.force_exact = true;
  const qo::Reference fast = qo::reference(v, qo::Which::kExactKernel);
  const qo::Reference slow = qo::reference(v, qo::Which::kExactKernel, exact);
  ASSERT_EQ(fast.index, 0);
  ASSERT_EQ(slow.index, 0);
  for (std::size_t k = 0; k < core::layout::kOutWords; ++k)
    EXPECT_EQ(core::bits(fast.words[k]), core::bits(slow.words[k])) << "word " << k;
  EXPECT_EQ(core::bits(slow.words[1]), 0xABC80000u);  // float(-0x1.8ffffffff7748p-40) = -0x1.9p-40
  EXPECT_EQ(slow.point[0], -0x1.8ffffffff7748p-40);
  const double rel = std::fabs(fast.point[0] - slow.point[0]) / std::fabs(slow.point[0]);
  std::printf("filtered point[0] %a, exact %a, relative difference %.3g (2^%.1f)\n", fast.point[0], slow.point[0],
              rel, std::log2(rel));
  EXPECT_LE(rel, 0x1p-23);
}
