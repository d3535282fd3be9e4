// quadcheck core: the batch model (batch.hpp), SIMD with runtime dispatch.
//
// Highway compiles the part between HWY_BEFORE_NAMESPACE and
// HWY_AFTER_NAMESPACE once per target (foreach_target.h re-includes this
// file); the HWY_ONCE part, compiled once, prepares the lanes and calls the
// best target through HWY_DYNAMIC_DISPATCH.
//
// The lanes are kernel calls. Lane l runs the listing's first loop for its
// own call: quadric x = 0, 1, ... with the operations of core::quadratic and
// core::quad_candidate in their order, then the scan's update
// `t < best && t != 0`, so each lane sees its t_finals in the scalar order
// and the first of equal t wins, as in core::nearest. Inside that loop the
// NaN encoding cannot reach the output (kernel.hpp says why; the scalar model
// uses the host's encoding there too), so the SIMD code computes IEEE values
// and, under FTZ, flushes every operand and result exactly as
// ArithPolicy::flush does. The winner's hit point, normal and index words,
// where the profile's NaN rule matters, come from core::evaluate itself run
// on the winning quadric alone (it is selected there too: its t is below the
// initial t_final and not 0), so that code exists once.
//
// Skipping (core/skip.hpp): with C hoisted, each quadric's SkipBound is
// computed once per call; each vector of rays runs the bound's test for
// every quadric first (a mask, no branch), then the quadric loop visits only
// the quadrics some lane may not miss, in ascending order. A skipped
// quadric's t_finals[x] is certainly 0, which the scan never takes, so each
// lane still meets its nonzero candidates in the scalar order.
// Then, for each quadric computed, once its A, B and disc are known, the
// roots (a sqrt and two divisions) are left out when no lane can win with
// them: each lane continues, has a NaN disc, or cannot beat its current best
// (core/skip.hpp's cannot_beat). The best so far is the scalar scan's, so
// the lanes' remaining candidates still come in the scalar order.
//
// The epsilon compares. float(0.0008) = 0x3A51B717 lies below the double
// 0.0008 and the next float 0x3A51B718 above it, so for a float t
//   (double)t < 0.0008  <=>  t < 0x3A51B718      (eps=double)
//   (double)t > 0.0008  <=>  t > 0x3A51B717      (eps=double and eps=float)
// and eps=float's `t < 0x3A51B717` is a float compare already; NaN compares
// false in all of them (static_asserts below).
#include <algorithm>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <thread>

#include "quadcheck/core/batch.hpp"
#include "quadcheck/core/skip.hpp"

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "batch.cpp"
#include "hwy/foreach_target.h"  // IWYU pragma: keep
#include "hwy/highway.h"
#if HWY_ARCH_X86
#include <xmmintrin.h>  // _mm_getcsr, _mm_setcsr
#endif

HWY_BEFORE_NAMESPACE();
namespace quadcheck::core::batch_simd {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

using DF = hn::ScalableTag<float>;
using DI = hn::RebindToSigned<DF>;
using VF = hn::Vec<DF>;
using VI = hn::Vec<DI>;
using MF = hn::Mask<DF>;

// The arithmetic of ArithPolicy<S, kHost> on vectors: IEEE result, then
// flushed under FTZ. Never MulAdd: one rounding per operation.
template <bool kFtz>
struct VOps {
  static HWY_INLINE VF flush(VF x) {
    if constexpr (kFtz) {
      const DF d;
      const MF tiny = hn::Lt(hn::Abs(x), hn::Set(d, std::numeric_limits<float>::min()));
      return hn::IfThenElse(tiny, hn::And(x, hn::SignBit(d)), x);
    } else {
      return x;
    }
  }
  static HWY_INLINE VF add(VF a, VF b) { return flush(hn::Add(a, b)); }
  static HWY_INLINE VF sub(VF a, VF b) { return flush(hn::Sub(a, b)); }
  static HWY_INLINE VF mul(VF a, VF b) { return flush(hn::Mul(a, b)); }
  static HWY_INLINE VF div(VF a, VF b) { return flush(hn::Div(a, b)); }
  static HWY_INLINE VF sqrt(VF a) { return flush(hn::Sqrt(a)); }
  static HWY_INLINE VF neg(VF a) { return hn::Neg(a); }
  // the listing's literals and converted ints (normal: nothing to flush)
  static HWY_INLINE VF constant(float c) { return hn::Set(DF(), c); }
  static HWY_INLINE VF from_int(int v) { return hn::Set(DF(), static_cast<float>(v)); }
};

// core/skip.hpp's tests on lanes: skip_tests.inc, compiled for this target
// (the one spelling of skip_products, skip_form and cannot_beat), over plain
// IEEE lane operations: the bounds cover their rounding and underflow,
// flushed or not.
#include "quadcheck/core/skip_tests.inc"
struct LaneOps : VOps<false> {  // mul, add, sub, neg: IEEE, unflushed
  static HWY_INLINE VF abs(VF x) { return hn::Abs(x); }
  static HWY_INLINE VF flip_sign(VF x, VF s) { return hn::Xor(x, hn::And(s, hn::SignBit(DF()))); }
  static HWY_INLINE VF next_up(VF x) { return step(x, 1u); }
  static HWY_INLINE VF next_down(VF x) { return step(x, ~0u); }
  static HWY_INLINE MF le(VF x, VF y) { return hn::Le(x, y); }
  static HWY_INLINE MF gt_zero(VF x) { return hn::Gt(x, hn::Zero(DF())); }
  static HWY_INLINE MF lt_inf(VF x) { return hn::Lt(x, hn::Inf(DF())); }
  static HWY_INLINE MF both(MF x, MF y) { return hn::And(x, y); }
  // the bits plus k modulo 2^32, as SkipScalarOps' unsigned arithmetic
  static HWY_INLINE VF step(VF x, std::uint32_t k) {
    const DF d;
    const hn::RebindToUnsigned<DF> du;
    return hn::BitCast(d, hn::Add(hn::BitCast(du, x), hn::Set(du, k)));
  }
};
using SkipDir = std::array<VF, 6>;

// kernel.hpp's A, B, C and disc, compiled for this target (core/quadratic.inc).
#include "quadcheck/core/quadratic.inc"

// One quadric's terms (core::QuadTerms: the ten coefficients, already
// loaded, i.e. flushed under FTZ, and the doubled ones) and one ray per lane
// (core::RayTerms: loaded, with its three cross sums of B), for
// core::quadratic_a, _b and _c on lanes.
using Quad = QuadTerms<VF>;
using RayV = RayTerms<VF>;

template <bool kFtz>
HWY_INLINE RayV MakeRay(VF px, VF py, VF pz, VF dx, VF dy, VF dz) {
  return ray_terms<VOps<kFtz>>(std::array<VF, 3>{px, py, pz}, std::array<VF, 3>{dx, dy, dz});
}

// A quadric's A, B and disc for each lane (core::quadratic, then
// core::discriminant), and whether the lane takes a `continue` branch
// (A == 0 or disc < 0). kHoistC: C is given (computed once for the shared
// origin by core::quadratic).
struct Abc {
  VF two_a, B, disc;
  MF skip;  // A == 0 or disc < 0: t_finals[x] = 0
};
template <bool kFtz, bool kHoistC>
HWY_INLINE Abc AbcOf(const Quad& q, const RayV& r, VF c_given) {
  using O = VOps<kFtz>;
  const DF d;
  const Quadratic<VF> abc{quadratic_a<O>(q, r.d), quadratic_b<O>(q, r), kHoistC ? c_given : quadratic_c<O>(q, r.p)};
  const VF disc = discriminant<O>(abc);
  const MF a_zero = hn::Eq(abc.A, hn::Zero(d));
  // 2*A is 0 only where A == 0, a lane skipped anyway: divide by 1 there, so
  // that no lane divides by zero (the scalar targets divide with C's `/`,
  // which the sanitizer build traps on zero).
  const VF two_a = hn::IfThenElse(a_zero, hn::Set(d, 1.0F), hn::Mul(hn::Set(d, 2.0F), abc.A));
  return Abc{two_a, abc.B, disc, hn::Or(a_zero, hn::Lt(disc, hn::Zero(d)))};
}

// t_finals[x] for each lane from its A, B and disc: core::roots and the
// rest of core::quad_candidate, with the `continue` branches giving 0.
template <bool kFtz>
HWY_INLINE VF Roots(const Abc& s, VF below, VF above) {
  using O = VOps<kFtz>;
  const DF d;
  const VF ds = hn::Sqrt(s.disc);
  const VF minus_b = hn::Xor(s.B, hn::SignBit(d));
  const VF t0 = O::div(O::sub(minus_b, ds), s.two_a);
  const VF t1 = O::div(O::add(minus_b, ds), s.two_a);
  const MF skip = hn::Or(s.skip, hn::Lt(t1, below));
  const VF tf = hn::IfThenElse(hn::Gt(t0, above), t0, t1);
  return hn::IfThenZeroElse(skip, tf);
}

// Whether no lane of a quadric's A, B, disc can change the lanes' scan:
// each lane continues (A == 0, disc < 0), has a NaN disc (its roots are NaN,
// which `t < best` never takes), or cannot beat its best (core/skip.hpp).
// Lanes outside `valid` do not count.
HWY_INLINE bool NoneCanWin(const Abc& s, VF best, MF valid) {
  const DF d;
  const MF beaten = cannot_beat<LaneOps>(s.two_a, s.B, s.disc, best);
  return hn::AllTrue(d, hn::Or(hn::Not(valid), hn::Or(s.skip, hn::Or(hn::IsNaN(s.disc), beaten))));
}

// The scan's update, `t_finals[x] < t_final && t_finals[x] != 0`.
HWY_INLINE void Scan(VF t, MF valid, int x, VF& best, VI& index) {
  const DF d;
  const DI di;
  const MF take = hn::And(valid, hn::And(hn::Lt(t, best), hn::Ne(t, hn::Zero(d))));
  best = hn::IfThenElse(take, t, best);
  index = hn::IfThenElse(hn::RebindMask(di, take), hn::Set(di, x), index);
}

// The listing after the loops, for each lane's winner (w: its ten loaded
// coefficients; t: t_final): the hit point, the half gradient by the rows of
// kGradientRows, calcInvSqRoot under the profile's read, the normal; words
// 0-6 to out[w * stride] (word 7, the index, is the caller's). Values only:
// a lane with any NaN among these words had a NaN somewhere on the way
// (every intermediate reaches a word through operations that keep a NaN),
// and only then can the profile's NaN encoding matter: the caller redoes
// such lanes with core::evaluate.
template <bool kFtz>
HWY_INLINE void Hit(VF t, const RayV& r, const VF* w, int lp64, std::uint32_t beyond, float* out,
                    std::size_t stride) {
  using O = VOps<kFtz>;
  const DF d;
  const hn::RebindToUnsigned<DF> du;
  const VF pox = O::add(r.p[0], O::mul(t, r.d[0]));
  const VF poy = O::add(r.p[1], O::mul(t, r.d[1]));
  const VF poz = O::add(r.p[2], O::mul(t, r.d[2]));
  VF n[3];
  for (std::size_t row = 0; row < 3; ++row) {
    const auto& m = layout::kGradientRows[row];
    n[row] = O::add(O::add(O::add(O::mul(w[m[0]], pox), O::mul(w[m[1]], poy)), O::mul(w[m[2]], poz)), w[m[3]]);
  }
  const VF norm2 = O::add(O::add(O::mul(n[0], n[0]), O::mul(n[1], n[1])), O::mul(n[2], n[2]));
  // invsqrt_estimate_bits: magic - ((F >> 1) | top), top = F's sign bit (int32) or beyond's bit 0 (lp64)
  const auto f = hn::BitCast(du, norm2);
  const auto top = lp64 ? hn::Set(du, (beyond & 1u) << 31) : hn::And(f, hn::Set(du, kSignBit));
  const VF y0 = hn::BitCast(d, hn::Sub(hn::Set(du, kInvSqrtMagic), hn::Or(hn::ShiftRight<1>(f), top)));
  const VF t1 = O::mul(O::mul(norm2, hn::Set(d, 0.5F)), y0);
  const VF t2 = O::mul(t1, y0);
  const VF mod = O::mul(y0, O::sub(hn::Set(d, 1.5F), t2));
  hn::StoreU(t, d, out);
  hn::StoreU(pox, d, out + stride);
  hn::StoreU(poy, d, out + 2 * stride);
  hn::StoreU(poz, d, out + 3 * stride);
  hn::StoreU(O::mul(n[0], mod), d, out + 4 * stride);
  hn::StoreU(O::mul(n[1], mod), d, out + 5 * stride);
  hn::StoreU(O::mul(n[2], mod), d, out + 6 * stride);
}

// Shared scene. `scene`: per quadric 16 floats (the 10 loaded coefficients,
// then 2b 2c 2d 2f 2g 2i); `chost`: C per quadric for the shared origin, or
// null. `skip`: per quadric the SkipBound of core/skip.hpp as 8 floats (form,
// neg_tau, dsafe), or null (needs chost). `ray`: six arrays (px py pz dx dy
// dz, loaded), `count` a multiple of the lane count, of which the first
// `live` are rays of the call (the rest padding). Ray r's index to
// idx_out[r], its hit words 0-6 to words_out[k * stride + r]. Counts the
// live ray-quadric tests left out: counts[0] those a quadric was left out
// for because the skip test proves, for every lane, that the kernel's disc
// < 0 (t_finals[x] = 0, which the scan never takes); with `beat`,
// counts[1] those whose roots were not computed because no lane could win
// with them (NoneCanWin).
template <bool kFtz, bool kHoistC>
HWY_INLINE void SharedImpl(const float* scene, const float* chost, const float* skip, int beat, int n,
                           const float* const* ray, std::size_t count, std::size_t live, float below_f,
                           float above_f, int lp64, std::uint32_t beyond, std::int32_t* idx_out,
                           float* words_out, std::size_t stride, std::uint64_t* counts) {
  const DF d;
  const DI di;
  const std::size_t L = hn::Lanes(d);
  const VF below = hn::Set(d, below_f), above = hn::Set(d, above_f);
  const MF all = hn::FirstN(d, L);
  std::uint64_t skipped = 0, beaten = 0;
  for (std::size_t r0 = 0; r0 < count; r0 += L) {
    const RayV r = MakeRay<kFtz>(hn::LoadU(d, ray[0] + r0), hn::LoadU(d, ray[1] + r0),
                                 hn::LoadU(d, ray[2] + r0), hn::LoadU(d, ray[3] + r0),
                                 hn::LoadU(d, ray[4] + r0), hn::LoadU(d, ray[5] + r0));
    VF best = hn::Set(d, kInitialTFinal);
    VI index = hn::Set(di, -1);
    // Whether every lane has a hit already: only then is cannot_beat tried
    // (against the initial t_final it is hardly ever true, and it costs);
    // asked after every 4th quadric computed (asking costs too: 5% on a
    // sparse scene after each one).
    bool all_hit = false;
    unsigned computed = 0;
    // The skip test's products, and the largest |d_k| of the vector (+inf
    // if a lane has a NaN: then no quadric's dsafe admits the vector).
    float dmax = std::numeric_limits<float>::infinity();
    SkipDir dd{};
    if (kHoistC && skip) {
      const VF dx = r.d[0], dy = r.d[1], dz = r.d[2];
      dd = skip_products<LaneOps>(dx, dy, dz);
      const MF num = hn::And(hn::Eq(dx, dx), hn::And(hn::Eq(dy, dy), hn::Eq(dz, dz)));
      if (hn::AllTrue(d, num))
        dmax = hn::GetLane(hn::MaxOfLanes(d, hn::Max(hn::Abs(dx), hn::Max(hn::Abs(dy), hn::Abs(dz)))));
    }
    const std::uint64_t lanes_live = r0 < live ? std::min(L, live - r0) : 0;
    // First the test for every quadric, without a branch (n <= 50 < 64
    // bits), then the quadrics left in ascending x: the scan's order.
    std::uint64_t todo = n >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << n) - 1;
    if (kHoistC && skip) {
      std::uint64_t out = 0;
      for (int x = 0; x < n; ++x) {
        const float* k = skip + static_cast<std::size_t>(x) * 8;
        const SkipDir form{hn::Set(d, k[0]), hn::Set(d, k[1]), hn::Set(d, k[2]),
                           hn::Set(d, k[3]), hn::Set(d, k[4]), hn::Set(d, k[5])};
        const bool certain = hn::AllTrue(d, hn::Lt(skip_form<LaneOps>(form, dd), hn::Set(d, k[6])));
        out |= static_cast<std::uint64_t>(certain & (dmax <= k[7])) << x;
      }
      todo &= ~out;
      skipped += lanes_live * static_cast<std::uint64_t>(hwy::PopCount(out));
    }
    for (; todo != 0; todo &= todo - 1) {
      const int x = static_cast<int>(hwy::Num0BitsBelowLS1Bit_Nonzero64(todo));
      const float* s = scene + static_cast<std::size_t>(x) * 16;
      Quad q;
      for (std::size_t k = 0; k < layout::kCoeffsPerQuad; ++k) q.k[k] = q.twice[k] = hn::Set(d, s[k]);
      std::size_t slot = layout::kCoeffsPerQuad;  // s[10..15]: 2b 2c 2d 2f 2g 2i
      for (std::size_t k : {layout::kB, layout::kC, layout::kD, layout::kF, layout::kG, layout::kI})
        q.twice[k] = hn::Set(d, s[slot++]);
      const VF c = kHoistC ? hn::Set(d, chost[x]) : hn::Zero(d);
      const Abc abc = AbcOf<kFtz, kHoistC>(q, r, c);
      if (all_hit && NoneCanWin(abc, best, all)) {
        beaten += lanes_live;
        continue;
      }
      Scan(Roots<kFtz>(abc, below, above), all, x, best, index);
      if (beat && !all_hit && (++computed & 3) == 1)
        all_hit = hn::AllTrue(d, hn::Lt(best, hn::Set(d, kInitialTFinal)));
    }
    hn::StoreU(index, di, idx_out + r0);
    if (hn::AllTrue(di, hn::Lt(index, hn::Zero(di)))) continue;
    const VI at = hn::ShiftLeft<4>(hn::Max(index, hn::Zero(di)));  // 16 floats per quadric
    VF w[10];
    for (int k = 0; k < 10; ++k) w[k] = hn::GatherIndex(d, scene + k, at);
    Hit<kFtz>(best, r, w, lp64, beyond, words_out + r0, stride);
  }
  counts[0] = skipped;
  counts[1] = beaten;
}

void Shared(const float* scene, const float* chost, const float* skip, int beat, int n, const float* const* ray,
            std::size_t count, std::size_t live, int ftz, float below, float above, int lp64, std::uint32_t beyond,
            std::int32_t* idx_out, float* words_out, std::size_t stride, std::uint64_t* counts) {
  auto run = [&]<bool kFtz, bool kHoistC>() {
    SharedImpl<kFtz, kHoistC>(scene, chost, kHoistC ? skip : nullptr, beat, n, ray, count, live, below, above, lp64,
                              beyond, idx_out, words_out, stride, counts);
  };
  if (ftz) {
    if (chost) return run.template operator()<true, true>();
    return run.template operator()<true, false>();
  }
  if (chost) return run.template operator()<false, true>();
  return run.template operator()<false, false>();
}

// Calls with quadrics of their own. `stage`: for quadric x and coefficient k
// the lanes' values at stage[(x * 10 + k) * L + l] (loaded; 0 beyond a
// lane's count), `ray`: six arrays of L, `nq`: each lane's num_quads, `n`
// the largest. Writes L entries of idx_out and words 0-6 to words_out[k * L + l].
// With `beat`, a quadric's roots are not computed where no lane can win with
// them (NoneCanWin); returns the lane-quadric tests so left out.
template <bool kFtz>
HWY_INLINE std::uint64_t StagedImpl(const float* stage, const float* ray, const std::int32_t* nq, int n, int beat,
                                    float below_f, float above_f, int lp64, std::uint32_t beyond,
                                    std::int32_t* idx_out, float* words_out) {
  const DF d;
  const DI di;
  const std::size_t L = hn::Lanes(d);
  const VF below = hn::Set(d, below_f), above = hn::Set(d, above_f);
  const RayV r = MakeRay<kFtz>(hn::LoadU(d, ray), hn::LoadU(d, ray + L), hn::LoadU(d, ray + 2 * L),
                               hn::LoadU(d, ray + 3 * L), hn::LoadU(d, ray + 4 * L),
                               hn::LoadU(d, ray + 5 * L));
  const VI counts = hn::LoadU(di, nq);
  VF best = hn::Set(d, kInitialTFinal);
  VI index = hn::Set(di, -1);
  // As in SharedImpl; a lane whose quadrics are all done counts as hit.
  bool all_hit = false;
  unsigned computed = 0;
  std::uint64_t beaten = 0;
  for (int x = 0; x < n; ++x) {
    const float* s = stage + static_cast<std::size_t>(x) * 10 * L;
    std::array<VF, layout::kCoeffsPerQuad> k;
    for (std::size_t j = 0; j < layout::kCoeffsPerQuad; ++j) k[j] = hn::LoadU(d, s + j * L);
    const Quad q = quad_terms<VOps<kFtz>>(k);
    const MF valid = hn::RebindMask(d, hn::Lt(hn::Set(di, x), counts));
    const Abc abc = AbcOf<kFtz, false>(q, r, hn::Zero(d));
    if (all_hit && NoneCanWin(abc, best, valid)) {
      beaten += hn::CountTrue(d, valid);
      continue;
    }
    Scan(Roots<kFtz>(abc, below, above), valid, x, best, index);
    if (beat && !all_hit && (++computed & 3) == 1) {
      const MF done = hn::RebindMask(d, hn::Lt(counts, hn::Set(di, x + 2)));  // no quadric after x
      all_hit = hn::AllTrue(d, hn::Or(done, hn::Lt(best, hn::Set(d, kInitialTFinal))));
    }
  }
  hn::StoreU(index, di, idx_out);
  if (hn::AllTrue(di, hn::Lt(index, hn::Zero(di)))) return beaten;
  // stage[(x * 10 + k) * L + l]
  const VI at = hn::Add(hn::Mul(hn::Max(index, hn::Zero(di)), hn::Set(di, static_cast<int>(10 * L))),
                        hn::Iota(di, 0));
  VF w[10];
  for (std::size_t k = 0; k < 10; ++k) w[k] = hn::GatherIndex(d, stage + k * L, at);
  Hit<kFtz>(best, r, w, lp64, beyond, words_out, L);
  return beaten;
}

std::uint64_t Staged(const float* stage, const float* ray, const std::int32_t* nq, int n, int beat, int ftz,
                     float below, float above, int lp64, std::uint32_t beyond, std::int32_t* idx_out,
                     float* words_out) {
  if (ftz) return StagedImpl<true>(stage, ray, nq, n, beat, below, above, lp64, beyond, idx_out, words_out);
  return StagedImpl<false>(stage, ray, nq, n, beat, below, above, lp64, beyond, idx_out, words_out);
}

static_assert(hn::MaxLanes(DF()) <= 16, "batch.cpp pads to 16 lanes");
std::size_t LaneCount() { return hn::Lanes(DF()); }
std::int64_t Target() { return HWY_TARGET; }

}  // namespace HWY_NAMESPACE
}  // namespace quadcheck::core::batch_simd
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace quadcheck::core {
namespace batch_simd {
HWY_EXPORT(Shared);
HWY_EXPORT(Staged);
HWY_EXPORT(LaneCount);
HWY_EXPORT(Target);
}  // namespace batch_simd

namespace {

constexpr float kEpsNext = from_bits(bits(kEpsilonAsFloat) + 1);
static_assert(static_cast<double>(kEpsilonAsFloat) < kEpsilon && static_cast<double>(kEpsNext) > kEpsilon,
              "float(0.0008) and the next float bracket the double 0.0008");
// Rays are padded to a multiple of the widest target's lanes (AVX-512: 16 floats).
constexpr std::size_t kMaxLanes = 16;
constexpr std::size_t kSceneStride = 16;

// `t < 0.0008` and `t > 0.0008` as float compares (see the file comment).
float below_threshold(EpsCompare e) { return e == EpsCompare::kDouble ? kEpsNext : kEpsilonAsFloat; }

bool status_ok(std::int32_t num_quads, std::size_t coeffs) {
  return num_quads >= 0 && num_quads <= static_cast<std::int32_t>(layout::kMaxQuads) &&
         coeffs >= static_cast<std::size_t>(num_quads) * layout::kCoeffsPerQuad;
}

// The words of a call whose first loop left `index`; `w(k)` is the SIMD
// code's word k (0-6) of the hit. Without a NaN among them they are the
// words (values do not depend on the NaN encoding); with one, the scalar
// model, run on the winner alone, gives the words with the profile's NaN
// encoding; it must select the winner with the same t: anything else is a
// fault of the SIMD code, never hidden.
template <typename W>
Output finish(const KernelInput& in, std::int32_t index, const W& w, const Profile& prof) {
  if (index < 0) {
    Output o{in.out_init, Status::kOk};
    o.words[layout::kOutT] = -1.0F;  // buff[0] = -1
    return o;
  }
  Output o{{}, Status::kOk};
  bool nan = false;
  for (std::size_t k = 0; k < layout::kOutIndex; ++k) {
    o.words[k] = w(k);
    nan |= is_nan(o.words[k]);
  }
  o.words[layout::kOutIndex] = static_cast<float>(index);  // A::from_int(success_index)
  if (!nan) return o;
  const float t = o.words[layout::kOutT];
  KernelInput one = in;
  one.num_quads = 1;
  one.coeffs = in.coeffs.subspan(static_cast<std::size_t>(index) * layout::kCoeffsPerQuad,
                                 layout::kCoeffsPerQuad);
  o = evaluate(one, prof);
  if (!o.hit() || bits(o.words[layout::kOutT]) != bits(t))
    throw std::logic_error("quadcheck batch core: a SIMD lane disagrees with the scalar model");
  o.words[layout::kOutIndex] = static_cast<float>(index);  // A::from_int(success_index)
  return o;
}

struct Scratch {
  std::vector<float> ray[6];
  std::vector<float> scene, chost, skip, words, stage, lane_ray;
  std::vector<std::int32_t> index, nq;
};
Scratch& scratch() {
  thread_local Scratch s;
  return s;
}

// Under FTZ: `run(0)` runs the SIMD code without flushing, with the CPU's
// denormal-operand and underflow flags cleared; if it raised neither, and
// `final_subnormal()` (the hit words: results that are stored, never an
// operand) is false, no operand or result was subnormal, so flushing would
// have changed nothing and the words are the FTZ words. Otherwise, or where
// the flags cannot be read, `run(1)` redoes it flushing every operation.
// The SIMD code runs behind an indirect call (the dispatch), so no float
// operation of it can move across the flag reads. Returns whether run(1) ran.
template <typename Run, typename Final>
bool ftz_checked(bool ftz, bool use_flags, const Run& run, const Final& final_subnormal) {
  if (!ftz) {
    run(0);
    return false;
  }
#if HWY_ARCH_X86
  constexpr unsigned kFlags = 0x3F, kDenormal = 0x02, kUnderflow = 0x10, kDazFtz = 0x8040;
  const unsigned saved = _mm_getcsr();
  if (use_flags && (saved & kDazFtz) == 0) {
    _mm_setcsr(saved & ~kFlags);
    run(0);
    const unsigned raised = _mm_getcsr() & (kDenormal | kUnderflow);
    _mm_setcsr(saved);
    if (!raised && !final_subnormal()) return false;
  }
#endif
  run(1);
  return true;
}

// Whether a hit lane's words 4-6 (the normal: products stored, never used
// again) hold a subnormal; words 0-3 are operands of later operations.
bool any_subnormal_word(const float* words, std::size_t stride, const std::int32_t* index, std::size_t m) {
  for (std::size_t i = 0; i < m; ++i) {
    if (index[i] < 0) continue;
    for (std::size_t k = 4; k < 7; ++k)
      if (is_subnormal(words[k * stride + i])) return true;
  }
  return false;
}

bool same_origin(const Ray& a, const Ray& b) {
  return std::memcmp(a.origin.data(), b.origin.data(), sizeof a.origin) == 0;
}

void rays_impl(const Words8& out_init, std::int32_t num_quads, std::span<const float> coeffs,
               std::span<const Ray> rays, const Profile& prof, std::span<Output> out,
               const BatchOptions& opt, BatchStats* stats) {
  const std::size_t count = rays.size();
  if (!status_ok(num_quads, coeffs.size()) || count == 0) {
    for (std::size_t i = 0; i < count; ++i)
      out[i] = evaluate(KernelInput{out_init, rays[i], num_quads, coeffs}, prof);
    return;
  }
  Scratch& sc = scratch();
  const auto n = static_cast<std::size_t>(num_quads);
  const std::size_t padded = (count + kMaxLanes - 1) / kMaxLanes * kMaxLanes;
  bool hoist = opt.hoist;
  for (std::size_t i = 1; hoist && i < count; ++i) hoist = same_origin(rays[i], rays[0]);
  const bool skip = hoist && opt.skip;
  sc.scene.resize(n * kSceneStride);
  sc.chost.resize(n);
  sc.skip.resize(n * 8);
  with_arith(prof, [&]<typename A0>() {
    using A = typename A0::ValueOnly;  // the loop's policy in core::evaluate
    for (std::size_t k = 0; k < 6; ++k) {
      sc.ray[k].resize(padded);
      for (std::size_t i = 0; i < padded; ++i) {
        const Ray& r = rays[i < count ? i : 0];
        sc.ray[k][i] = A::load(k < 3 ? r.origin[k] : r.direction[k - 3]);
      }
    }
    for (std::size_t x = 0; x < n; ++x) {
      const float* q = coeffs.data() + x * layout::kCoeffsPerQuad;
      float* s = sc.scene.data() + x * kSceneStride;
      std::array<float, layout::kCoeffsPerQuad> loaded;
      for (std::size_t k = 0; k < layout::kCoeffsPerQuad; ++k) s[k] = loaded[k] = A::load(q[k]);
      const QuadTerms<float> t = quad_terms<A>(loaded);
      float* doubled = s + layout::kCoeffsPerQuad;  // s[10..15]
      for (std::size_t k : {layout::kB, layout::kC, layout::kD, layout::kF, layout::kG, layout::kI})
        *doubled++ = t.twice[k];
      if (hoist) sc.chost[x] = quadratic<A>(q, rays[0]).C;
      if (skip) {
        const SkipBound b = skip_bound(s, {sc.ray[0][0], sc.ray[1][0], sc.ray[2][0]}, sc.chost[x]);
        float* k = sc.skip.data() + x * 8;
        std::copy(b.form.begin(), b.form.end(), k);
        k[6] = b.neg_tau;
        k[7] = b.dsafe;
      }
    }
  });
  sc.words.resize(layout::kOutIndex * padded);
  sc.index.resize(padded);
  const float* ray_ptr[6];
  for (std::size_t k = 0; k < 6; ++k) ray_ptr[k] = sc.ray[k].data();
  const float* chost = hoist ? sc.chost.data() : nullptr;
  const float* skipdata = skip ? sc.skip.data() : nullptr;
  const bool ftz = prof.sub == Subnormals::kFlushToZero;
  if (stats) {
    stats->tests += count * n;
    if (hoist) stats->hoisted += count * n;
  }
  // Chunks of 64 rays, so that a subnormal sends only its chunk to the flushing code.
  constexpr std::size_t kChunk = 64;
  for (std::size_t r0 = 0; r0 < padded; r0 += kChunk) {
    const std::size_t m = std::min(kChunk, padded - r0);
    const float* rp[6];
    for (std::size_t k = 0; k < 6; ++k) rp[k] = ray_ptr[k] + r0;
    float* words = sc.words.data() + r0;
    const std::size_t live = r0 < count ? std::min(m, count - r0) : 0;
    std::uint64_t counts[2] = {0, 0};  // of the run that stands (the flushing one if it ran)
    const bool flushed = ftz_checked(ftz, opt.ftz_flags, [&](int flush) {
      HWY_DYNAMIC_DISPATCH(batch_simd::Shared)
      (sc.scene.data(), chost, skipdata, opt.beat ? 1 : 0, static_cast<int>(n), rp, m, live, flush,
       below_threshold(prof.eps), kEpsilonAsFloat, prof.read == InvSqrtRead::kLp64 ? 1 : 0, prof.beyond,
       sc.index.data() + r0, words, padded, counts);
    }, [&] { return any_subnormal_word(words, padded, sc.index.data() + r0, m); });
    if (stats && flushed) stats->flushed += m;
    if (stats) {
      stats->skipped += counts[0];
      stats->beaten += counts[1];
    }
  }
  for (std::size_t i = 0; i < count; ++i)
    out[i] = finish(KernelInput{out_init, rays[i], num_quads, coeffs}, sc.index[i],
                    [&](std::size_t k) { return sc.words[k * padded + i]; }, prof);
}

// Calls with quadrics of their own (every one status_ok), lane by lane.
void staged_impl(std::span<const KernelInput* const> in, const Profile& prof, Output* const* out, bool beat,
                 BatchStats* stats) {
  Scratch& sc = scratch();
  const std::size_t L = HWY_DYNAMIC_DISPATCH(batch_simd::LaneCount)();
  sc.stage.resize(layout::kMaxQuads * layout::kCoeffsPerQuad * L);
  sc.lane_ray.resize(6 * L);
  sc.nq.resize(L);
  sc.words.resize(layout::kOutIndex * L);
  sc.index.resize(L);
  with_arith(prof, [&]<typename A0>() {
    using A = typename A0::ValueOnly;
    for (std::size_t c0 = 0; c0 < in.size(); c0 += L) {
      int n = 0;
      for (std::size_t l = 0; l < L; ++l) {
        const bool live = c0 + l < in.size();
        const KernelInput& k = *in[live ? c0 + l : c0];
        const std::int32_t nl = live ? k.num_quads : 0;
        sc.nq[l] = nl;
        n = std::max(n, static_cast<int>(nl));
        for (std::size_t j = 0; j < 3; ++j) {
          sc.lane_ray[j * L + l] = A::load(k.ray.origin[j]);
          sc.lane_ray[(3 + j) * L + l] = A::load(k.ray.direction[j]);
        }
      }
      for (std::size_t l = 0; l < L; ++l) {
        const KernelInput& k = *in[c0 + l < in.size() ? c0 + l : c0];
        for (int x = 0; x < n; ++x)
          for (std::size_t j = 0; j < layout::kCoeffsPerQuad; ++j)
            sc.stage[(static_cast<std::size_t>(x) * layout::kCoeffsPerQuad + j) * L + l] =
                x < sc.nq[l] ? A::load(k.coeffs[static_cast<std::size_t>(x) * layout::kCoeffsPerQuad + j]) : 0.0F;
      }
      std::uint64_t beaten = 0;  // of the run that stands
      const bool flushed = ftz_checked(prof.sub == Subnormals::kFlushToZero, true, [&](int flush) {
        beaten = HWY_DYNAMIC_DISPATCH(batch_simd::Staged)(
            sc.stage.data(), sc.lane_ray.data(), sc.nq.data(), n, beat ? 1 : 0, flush, below_threshold(prof.eps),
            kEpsilonAsFloat, prof.read == InvSqrtRead::kLp64 ? 1 : 0, prof.beyond, sc.index.data(), sc.words.data());
      }, [&] { return any_subnormal_word(sc.words.data(), L, sc.index.data(), L); });
      if (stats) {
        const std::size_t live = std::min(L, in.size() - c0);
        for (std::size_t l = 0; l < live; ++l) stats->tests += static_cast<std::uint64_t>(sc.nq[l]);
        if (flushed) stats->flushed += live;
        stats->beaten += beaten;
      }
      for (std::size_t l = 0; l < L && c0 + l < in.size(); ++l)
        *out[c0 + l] = finish(*in[c0 + l], sc.index[l], [&](std::size_t k) { return sc.words[k * L + l]; }, prof);
    }
  });
}

bool same_scene(const KernelInput& a, const KernelInput& b) {
  if (a.num_quads != b.num_quads || a.coeffs.size() != b.coeffs.size()) return false;
  if (std::memcmp(a.out_init.data(), b.out_init.data(), sizeof a.out_init) != 0) return false;
  if (a.num_quads <= 0) return true;
  const std::size_t used = static_cast<std::size_t>(a.num_quads) * layout::kCoeffsPerQuad;
  return a.coeffs.data() == b.coeffs.data() ||
         std::memcmp(a.coeffs.data(), b.coeffs.data(), used * sizeof(float)) == 0;
}

// A run of calls sharing a scene this long goes through evaluate_rays.
constexpr std::size_t kMinSharedRun = 4;

void batch_impl(std::span<const KernelInput> in, const Profile& prof, std::span<Output> out,
                const BatchOptions& opt, BatchStats* stats) {
  std::vector<const KernelInput*> staged;
  std::vector<Output*> staged_out;
  std::vector<Ray> rays;
  for (std::size_t i = 0; i < in.size();) {
    std::size_t j = i + 1;
    while (j < in.size() && same_scene(in[i], in[j])) ++j;
    if (!status_ok(in[i].num_quads, in[i].coeffs.size())) {
      for (std::size_t k = i; k < j; ++k) out[k] = evaluate(in[k], prof);
    } else if (j - i >= kMinSharedRun) {
      rays.clear();
      for (std::size_t k = i; k < j; ++k) rays.push_back(in[k].ray);
      // The run's own coefficient span is the first call's; the others are equal.
      rays_impl(in[i].out_init, in[i].num_quads, in[i].coeffs, rays, prof, out.subspan(i, j - i), opt, stats);
    } else {
      for (std::size_t k = i; k < j; ++k) {
        staged.push_back(&in[k]);
        staged_out.push_back(&out[k]);
      }
    }
    i = j;
  }
  if (!staged.empty()) staged_impl(staged, prof, staged_out.data(), opt.beat, stats);
}

}  // namespace

void evaluate_rays(const Words8& out_init, std::int32_t num_quads, std::span<const float> coeffs,
                   std::span<const Ray> rays, const Profile& prof, std::span<Output> out,
                   const BatchOptions& opt, BatchStats* stats) {
  rays_impl(out_init, num_quads, coeffs, rays, prof, out.first(rays.size()), opt, stats);
}

void evaluate_batch(std::span<const KernelInput> in, const Profile& prof, std::span<Output> out) {
  batch_impl(in, prof, out.first(in.size()), {}, nullptr);
}

void evaluate_batch(std::span<const KernelInput> in, const Profile& prof, std::span<Output> out,
                    unsigned threads, const BatchOptions& opt, BatchStats* stats) {
  threads = std::max(1u, threads);
  const std::size_t share = (in.size() + threads - 1) / threads;
  if (threads == 1 || in.size() < 2 * kMaxLanes) return batch_impl(in, prof, out.first(in.size()), opt, stats);
  std::vector<std::thread> pool;
  std::vector<BatchStats> part(threads);
  std::size_t t = 0;
  for (std::size_t first = 0; first < in.size(); first += share, ++t) {
    const std::size_t n = std::min(share, in.size() - first);
    BatchStats* ps = stats ? &part[t] : nullptr;
    pool.emplace_back([=] { batch_impl(in.subspan(first, n), prof, out.subspan(first, n), opt, ps); });
  }
  for (auto& th : pool) th.join();
  if (stats)
    for (const BatchStats& p : part) {
      stats->tests += p.tests;
      stats->hoisted += p.hoisted;
      stats->flushed += p.flushed;
      stats->skipped += p.skipped;
      stats->beaten += p.beaten;
    }
}

const char* batch_target() { return hwy::TargetName(HWY_DYNAMIC_DISPATCH(batch_simd::Target)()); }

std::vector<std::int64_t> batch_targets() { return hwy::SupportedAndGeneratedTargets(); }
const char* batch_target_name(std::int64_t target) { return hwy::TargetName(target); }
void force_batch_target(std::int64_t target) { hwy::SetSupportedTargetsForTest(target); }

}  // namespace quadcheck::core
#endif  // HWY_ONCE
