// quadcheck oracle: exhaustive check of calcInvSqRoot (see invsqrt_check.hpp).
//
// Error of the double computation of e = y*sqrt(x) - 1 (x a positive finite
// float, y a non-NaN float; u = 2^-53 the unit roundoff of double):
//  - (double)x and (double)y are exact.
//  - s = fl(sqrt(x)) = sqrt(x)(1 + d1), |d1| <= u (IEEE sqrt is correctly
//    rounded). x in [2^-149, 2^128) puts sqrt(x) well inside double's normal
//    range.
//  - p = fl(y*s) = y*s(1 + d2), |d2| <= u: |y*s| lies in [2^-149 * 2^-75,
//    2^128 * 2^64], no overflow or underflow in double.
//    So p = (1 + e)(1 + d1)(1 + d2) and |p - (1 + e)| <= (1 + |e|)(2u + u^2).
//  - r = fl(p - 1). If p is in [1/2, 2] (|e| below about 1/2, the case of
//    every positive normal input with an error of ~1e-3) the subtraction is
//    exact (Sterbenz). Otherwise it adds at most u|p - 1|.
//  Hence |r - e| <= (1 + |e|)(2u + u^2) + u(|e| + (1 + |e|)(2u + u^2))
//               <= (1 + |e|) 2^-51 (using 2u + u^2 + u + 3u^2 < 2^-51 ... since
//                  3u < 2^-51.4). Against errors of 1.75e-3 ~ 2^-9.2, that is a
//  relative uncertainty below 2^-41.
// The sweep keeps every input whose r is within 2^-47 (1 + |r_best|) of the best
// r seen (more than twice the bound, so the true extreme and every input tying
// with it are kept, whatever the rounding did to the order), and the extremes
// are decided on exact values: (1 + e)^2 = y^2 x is a product of 24-bit
// significands, exact in 160 bits, and comparing y*sqrt(y^2 x)... i.e. signed
// sqrt(y^2 x) = y*sqrt(x) in 160-bit arithmetic orders distinct products
// correctly (they differ by at least 2^-72 relatively, far above 2^-160) and
// gives equal values exactly for equal products.
#include "quadcheck/oracle/invsqrt_check.hpp"

#include <boost/multiprecision/cpp_bin_float.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "quadcheck/core/arith.hpp"
#include "quadcheck/core/float_bits.hpp"
#include "quadcheck/core/invsqrt.hpp"

// ------------------------------------------------------------ SIMD kernels --
// The row passes of the sweep, written once with Highway and compiled for
// every x86 target it has (AVX-512, AVX2, SSE4, and EMU128, its portable
// fallback); HWY_DYNAMIC_DISPATCH picks the best one the CPU runs. Every
// kernel computes exactly what its scalar definition says (noted at each):
// IEEE mul and sub round the same in every lane, -ffp-contract=off keeps them
// separate, and the lanes whose result is a NaN are recomputed by the scalar
// model (core::Arith decides NaN encodings). The sweep's output is the same
// on every target (tests/invsqrt: InvSqrtSimd).
// This file includes itself once per target (Highway's foreach_target.h);
// everything outside HWY_NAMESPACE is compiled once (HWY_ONCE).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "src/invsqrt_check.cpp"
#include <hwy/foreach_target.h>  // must come before highway.h
#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace quadcheck::oracle::invsqrt::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

using hn::ScalableTag;
using U32 = ScalableTag<std::uint32_t>;
using F32 = ScalableTag<float>;
using F64 = ScalableTag<double>;
constexpr std::size_t kMaxU32Lanes = HWY_MAX_BYTES / sizeof(std::uint32_t);

// ys_ieee[i] / ys_ftz[i] = bits(core::inv_sqrt<Arith<ieee|ftz, x86>>(x, lp64, 0))
// for x = from_bits(u0 + i), i < n, wherever that is not a NaN; where it is,
// the lane holds some NaN and the function returns true (the caller then
// recomputes the NaN lanes with the scalar model). Lanes past n are computed
// on the inputs that follow and not stored. ftz_is_ieee: the caller knows
// that no operand or result of the row is subnormal (Worker::row says when),
// so flushing changes nothing and ys_ftz gets the ieee results.
bool EvalEven(std::uint32_t u0, std::uint32_t n, std::uint32_t* HWY_RESTRICT ys_ieee,
              std::uint32_t* HWY_RESTRICT ys_ftz, bool ftz_is_ieee) {
  const F32 df;
  const U32 du;
  const std::uint32_t L = static_cast<std::uint32_t>(hn::Lanes(df));
  const auto magic = hn::Set(du, core::kInvSqrtMagic);
  const auto half = hn::Set(df, 0.5F), three_halves = hn::Set(df, 1.5F);
  const auto fmin = hn::Set(df, std::numeric_limits<float>::min());
  const auto sign = hn::BitCast(df, hn::Set(du, core::kSignBit));
  const auto iota = hn::Iota(du, 0);
  auto nan_any = hn::Zero(du);
  HWY_ALIGN std::uint32_t ti[kMaxU32Lanes], tf[kMaxU32Lanes];
  for (std::uint32_t i = 0; i < n; i += L) {
    const auto u = hn::Add(hn::Set(du, u0 + i), iota);
    const auto x = hn::BitCast(df, u);
    const auto y0 = hn::BitCast(df, hn::Sub(magic, hn::ShiftRight<1>(u)));
    // ieee: y0 * (1.5 - ((x * 0.5) * y0) * y0), each operation rounded once.
    const auto yi = hn::Mul(y0, hn::Sub(three_halves, hn::Mul(hn::Mul(hn::Mul(x, half), y0), y0)));
    const auto bi = hn::BitCast(du, yi);
    if (ftz_is_ieee) {
      nan_any = hn::Or(nan_any, hn::VecFromMask(du, hn::RebindMask(du, hn::IsNaN(yi))));
      if (i + L <= n) {
        hn::StoreU(bi, du, ys_ieee + i);
        hn::StoreU(bi, du, ys_ftz + i);
      } else {
        hn::Store(bi, du, ti);
        for (std::uint32_t j = 0; i + j < n; ++j) ys_ieee[i + j] = ys_ftz[i + j] = ti[j];
      }
      continue;
    }
    // ftz: the load of x and every result flushed (core::ArithPolicy::flush:
    // |v| < FLT_MIN becomes a zero of v's sign; NaN and zero pass unchanged).
    auto fl = [&](decltype(half) v) HWY_ATTR {
      return hn::IfThenElse(hn::Lt(hn::Abs(v), fmin), hn::And(v, sign), v);
    };
    const auto hf = fl(hn::Mul(fl(x), half));
    const auto t2 = fl(hn::Mul(fl(hn::Mul(hf, y0)), y0));
    const auto yf = fl(hn::Mul(y0, fl(hn::Sub(three_halves, t2))));
    const auto bf = hn::BitCast(du, yf);
    nan_any = hn::Or(nan_any, hn::VecFromMask(du, hn::RebindMask(du, hn::Or(hn::IsNaN(yi), hn::IsNaN(yf)))));
    if (i + L <= n) {
      hn::StoreU(bi, du, ys_ieee + i);
      hn::StoreU(bf, du, ys_ftz + i);
    } else {
      hn::Store(bi, du, ti);
      hn::Store(bf, du, tf);
      for (std::uint32_t j = 0; i + j < n; ++j) {
        ys_ieee[i + j] = ti[j];
        ys_ftz[i + j] = tf[j];
      }
    }
  }
  return !hn::AllFalse(du, hn::Ne(nan_any, hn::Zero(du)));
}

// od[i] = ev[i] ^ sign bit for i < n; true when some ev[i] is a NaN encoding.
bool NegateRow(const std::uint32_t* HWY_RESTRICT ev, std::uint32_t* HWY_RESTRICT od, std::uint32_t n) {
  const U32 du;
  const std::uint32_t L = static_cast<std::uint32_t>(hn::Lanes(du));
  const auto sign = hn::Set(du, core::kSignBit), abs_mask = hn::Set(du, ~core::kSignBit);
  const auto exp = hn::Set(du, core::kExpMask);
  auto nan = hn::Zero(du);
  std::uint32_t i = 0;
  for (; i + L <= n; i += L) {
    const auto v = hn::LoadU(du, ev + i);
    hn::StoreU(hn::Xor(v, sign), du, od + i);
    nan = hn::Or(nan, hn::VecFromMask(du, hn::Gt(hn::And(v, abs_mask), exp)));
  }
  bool any = !hn::AllFalse(du, hn::Ne(nan, hn::Zero(du)));
  for (; i < n; ++i) {
    od[i] = ev[i] ^ core::kSignBit;
    any |= (ev[i] & ~core::kSignBit) > core::kExpMask;
  }
  return any;
}

// True when odd[i] == even[i] ^ sign bit and even[i] is not a NaN, for all i < n.
bool IsNegatedRow(const std::uint32_t* HWY_RESTRICT even, const std::uint32_t* HWY_RESTRICT odd,
                  std::uint32_t n) {
  const U32 du;
  const std::uint32_t L = static_cast<std::uint32_t>(hn::Lanes(du));
  const auto sign = hn::Set(du, core::kSignBit), abs_mask = hn::Set(du, ~core::kSignBit);
  const auto exp = hn::Set(du, core::kExpMask);
  auto bad = hn::Zero(du);
  std::uint32_t i = 0;
  for (; i + L <= n; i += L) {
    const auto e = hn::LoadU(du, even + i), o = hn::LoadU(du, odd + i);
    bad = hn::Or(bad, hn::Xor(hn::Xor(e, o), sign));
    bad = hn::Or(bad, hn::VecFromMask(du, hn::Gt(hn::And(e, abs_mask), exp)));
  }
  bool ok = hn::AllFalse(du, hn::Ne(bad, hn::Zero(du)));
  for (; i < n; ++i)
    ok &= ((even[i] ^ odd[i]) == core::kSignBit) && (even[i] & ~core::kSignBit) <= core::kExpMask;
  return ok;
}

// Bit 0: some y[i] (i < n) has biased exponent 0 or 255; bit 1: the y[i] do
// not all have the same sign bit. lo / hi = min / max of the y[i] (as
// unsigned), n >= 1.
std::uint32_t RowShape(const std::uint32_t* HWY_RESTRICT y, std::uint32_t n, std::uint32_t* lo_out,
                       std::uint32_t* hi_out) {
  const U32 du;
  const std::uint32_t L = static_cast<std::uint32_t>(hn::Lanes(du));
  const auto emask = hn::Set(du, core::kExpMask), zero = hn::Zero(du);
  auto bad = zero, vor = zero, vand = hn::Set(du, 0xFFFFFFFFu);
  auto vmin = hn::Set(du, y[0]), vmax = vmin;
  std::uint32_t i = 0;
  for (; i + L <= n; i += L) {
    const auto v = hn::LoadU(du, y + i);
    const auto e = hn::And(v, emask);
    bad = hn::Or(bad, hn::VecFromMask(du, hn::Or(hn::Eq(e, zero), hn::Eq(e, emask))));
    vor = hn::Or(vor, v);
    vand = hn::And(vand, v);
    vmin = hn::Min(vmin, v);
    vmax = hn::Max(vmax, v);
  }
  std::uint32_t mn = hn::GetLane(hn::MinOfLanes(du, vmin)), mx = hn::GetLane(hn::MaxOfLanes(du, vmax));
  HWY_ALIGN std::uint32_t lo[kMaxU32Lanes], la[kMaxU32Lanes], lb[kMaxU32Lanes];
  hn::Store(vor, du, lo);
  hn::Store(vand, du, la);
  hn::Store(bad, du, lb);
  std::uint32_t all_or = 0, all_and = 0xFFFFFFFFu, any_bad = 0;
  for (std::uint32_t j = 0; j < L; ++j) {
    all_or |= lo[j];
    all_and &= la[j];
    any_bad |= lb[j];
  }
  for (; i < n; ++i) {
    const std::uint32_t e = (y[i] >> 23) & 0xFFu;
    any_bad |= static_cast<std::uint32_t>(e == 0) | static_cast<std::uint32_t>(e == 255);
    all_or |= y[i];
    all_and &= y[i];
    mn = y[i] < mn ? y[i] : mn;
    mx = y[i] > mx ? y[i] : mx;
  }
  *lo_out = mn;
  *hi_out = mx;
  return (any_bad ? 1u : 0u) | ((((all_or ^ all_and) & core::kSignBit) != 0 ? 1u : 0u) << 1);
}

// r[i] = double(from_bits(y[i])) * (sq[i] * scale) - 1 (sqrt(x) = sq[i] * scale,
// exact: scale is a power of 2; then two roundings in double) for i < n,
// n >= 1, and rmin / rmax = their min / max. The y[i] and sq[i] are finite,
// so no r[i] is a NaN.
void RelErrRow(const std::uint32_t* HWY_RESTRICT y, const double* HWY_RESTRICT sq, double scale,
               double* HWY_RESTRICT r, std::uint32_t n, double* rmin, double* rmax) {
  const F64 dd;
  const hn::Rebind<float, F64> dfh;
  const hn::Rebind<std::uint32_t, F64> duh;
  const std::uint32_t L = static_cast<std::uint32_t>(hn::Lanes(dd));
  const auto one = hn::Set(dd, 1.0), vscale = hn::Set(dd, scale);
  std::uint32_t i = 0;
  double l = std::numeric_limits<double>::infinity(), h = -l;
  if (n >= L) {
    auto vl = hn::Set(dd, l), vh = hn::Set(dd, h);
    for (; i + L <= n; i += L) {
      const auto yd = hn::PromoteTo(dd, hn::BitCast(dfh, hn::LoadU(duh, y + i)));
      const auto v = hn::Sub(hn::Mul(yd, hn::Mul(hn::LoadU(dd, sq + i), vscale)), one);
      hn::StoreU(v, dd, r + i);
      vl = hn::Min(vl, v);
      vh = hn::Max(vh, v);
    }
    l = hn::GetLane(hn::MinOfLanes(dd, vl));
    h = hn::GetLane(hn::MaxOfLanes(dd, vh));
  }
  for (; i < n; ++i) {
    r[i] = static_cast<double>(std::bit_cast<float>(y[i])) * (sq[i] * scale) - 1.0;
    l = r[i] < l ? r[i] : l;
    h = r[i] > h ? r[i] : h;
  }
  *rmin = l;
  *rmax = h;
}

// The number of i < n with y[i] != rf[i] - shift (modulo 2^32).
std::uint32_t ScaleMismatches(const std::uint32_t* HWY_RESTRICT y, const std::uint32_t* HWY_RESTRICT rf,
                              std::uint32_t shift, std::uint32_t n) {
  const U32 du;
  const std::uint32_t L = static_cast<std::uint32_t>(hn::Lanes(du));
  const auto vs = hn::Set(du, shift);
  std::uint32_t i = 0, count = 0;
  for (; i + L <= n; i += L)
    count += static_cast<std::uint32_t>(
        hn::CountTrue(du, hn::Ne(hn::LoadU(du, y + i), hn::Sub(hn::LoadU(du, rf + i), vs))));
  for (; i < n; ++i) count += static_cast<std::uint32_t>(y[i] != rf[i] - shift);
  return count;
}

// The number of u in [u0, u0 + n) with invsqrt_estimate_bits(u, int32, 0) !=
// invsqrt_estimate_bits(u, lp64, u >> 31) (the int32 read identity).
std::uint32_t Int32IdentityMismatches(std::uint32_t u0, std::uint32_t n) {
  const U32 du;
  const std::uint32_t L = static_cast<std::uint32_t>(hn::Lanes(du));
  const auto magic = hn::Set(du, core::kInvSqrtMagic), sign = hn::Set(du, core::kSignBit);
  const auto iota = hn::Iota(du, 0);
  std::uint32_t i = 0, count = 0;
  for (; i + L <= n; i += L) {
    const auto u = hn::Add(hn::Set(du, u0 + i), iota);
    const auto half = hn::ShiftRight<1>(u);
    const auto e32 = hn::Sub(magic, hn::Or(half, hn::And(u, sign)));                       // int32
    const auto e64 = hn::Sub(magic, hn::Or(half, hn::ShiftLeft<31>(hn::ShiftRight<31>(u))));  // lp64
    count += static_cast<std::uint32_t>(hn::CountTrue(du, hn::Ne(e32, e64)));
  }
  for (; i < n; ++i) {
    const std::uint32_t u = u0 + i;
    count += static_cast<std::uint32_t>(core::invsqrt_estimate_bits(u, core::InvSqrtRead::kInt32, 0) !=
                                        core::invsqrt_estimate_bits(u, core::InvSqrtRead::kLp64, u >> 31));
  }
  return count;
}

// The target these kernels were compiled for (what the dispatch chose).
const char* KernelTarget() { return hwy::TargetName(HWY_TARGET); }

}  // namespace quadcheck::oracle::invsqrt::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace quadcheck::oracle::invsqrt {

HWY_EXPORT(EvalEven);
HWY_EXPORT(NegateRow);
HWY_EXPORT(IsNegatedRow);
HWY_EXPORT(RowShape);
HWY_EXPORT(RelErrRow);
HWY_EXPORT(ScaleMismatches);
HWY_EXPORT(KernelTarget);
HWY_EXPORT(Int32IdentityMismatches);


namespace mp = boost::multiprecision;
using Big = mp::number<mp::cpp_bin_float<160, mp::digit_base_2>, mp::et_off>;

using core::Arith;
using core::NanMode;
using core::Subnormals;

// ------------------------------------------------------------------ names --

std::string_view in_class_name(InClass c) {
  static constexpr std::array<std::string_view, kInClasses> k{
      "+0", "-0", "+subnormal", "-subnormal", "+normal", "-normal",
      "+inf", "-inf", "+qnan", "+snan", "-qnan", "-snan"};
  return k[static_cast<int>(c)];
}
std::string_view out_class_name(OutClass c) {
  static constexpr std::array<std::string_view, kOutClasses> k{
      "+0", "-0", "+subnormal", "-subnormal", "+normal", "-normal", "+inf", "-inf", "nan"};
  return k[static_cast<int>(c)];
}
std::string_view nan_rel_name(NanRel r) {
  static constexpr std::array<std::string_view, kNanRels> k{
      "quiet(input)", "quiet(estimate)", "0xFFC00000 (x86 default)",
      "0x7FC00000 (canonical)", "other"};
  return k[static_cast<int>(r)];
}

std::string profile_label(ProfileId p) {
  std::string s = p.read == Read::kInt32      ? "read=int32"
                  : p.read == Read::kLp64Even ? "read=lp64,beyond=even"
                                              : "read=lp64,beyond=odd";
  s += p.sub == Subnormals::kIeee ? ",sub=ieee" : ",sub=ftz";
  return s;
}

core::Profile to_core_profile(ProfileId p, NanMode nan) {
  core::Profile c;
  c.read = p.read == Read::kInt32 ? core::InvSqrtRead::kInt32 : core::InvSqrtRead::kLp64;
  c.beyond = p.read == Read::kLp64Odd ? 1u : 0u;
  c.sub = p.sub;
  c.nan = nan;
  return c;
}

float eval(ProfileId p, NanMode nan, float x) {
  const core::Profile c = to_core_profile(p, nan);
  return core::with_arith(c, [&]<typename A>() { return core::inv_sqrt<A>(x, c.read, c.beyond); });
}

// ------------------------------------------------------------ exact error --

namespace {

// Signed y*sqrt(x) = sign(y) sqrt(y^2 x) in 160 bits; y^2 x is exact there.
Big exact_scaled(float x, float y) {
  const Big bx = x, by = y;
  const Big q = by * by * bx;
  Big s = mp::sqrt(q);
  if (std::signbit(y)) s = -s;
  return s;
}

}  // namespace

ExactErr exact_rel_err(float x, float y, int digits) {
  if (!(x > 0) || std::isinf(x) || std::isnan(y))
    throw std::invalid_argument("exact_rel_err: x must be positive finite and y not NaN");
  if (std::isinf(y)) return {y > 0 ? std::numeric_limits<double>::infinity() : -std::numeric_limits<double>::infinity(),
                             y > 0 ? "inf" : "-inf"};
  const Big e = exact_scaled(x, y) - 1;
  return {static_cast<double>(e), e.str(digits, std::ios_base::scientific)};
}

namespace {

// ------------------------------------------------------------ accumulators --

constexpr std::uint32_t kQuiet = core::kQuietBit;

// Order key of an output: unsigned order of keys is value order for non-NaN
// encodings (-0 before +0); NaNs are keyed by their encoding.
constexpr std::uint32_t out_key(std::uint32_t u, bool nan) {
  if (nan) return u;
  return (u & core::kSignBit) ? ~u : (u | core::kSignBit);
}

struct Candidate {
  std::uint32_t input;
  std::uint32_t output;
  double r;
};

// Running extreme of r with the candidate list described above.
struct ExtremeAcc {
  bool is_max;
  double best;
  double thr;
  std::vector<Candidate> cands;

  explicit ExtremeAcc(bool mx)
      : is_max(mx),
        best(mx ? -std::numeric_limits<double>::infinity() : std::numeric_limits<double>::infinity()),
        thr(best) {}

  static double tol(double b) { return std::isinf(b) ? 0.0 : 0x1p-47 * (1.0 + std::fabs(b)); }

  void set_best(double b) {
    best = b;
    thr = is_max ? b - tol(b) : b + tol(b);
  }
  bool near(double r) const { return is_max ? r >= thr : r <= thr; }

  void prune() {
    std::erase_if(cands, [&](const Candidate& c) { return !near(c.r); });
  }

  void offer(std::uint32_t in, std::uint32_t out, double r) {
    if (!near(r)) return;
    if (is_max ? r > best : r < best) set_best(r);
    cands.push_back({in, out, r});
    if (cands.size() > 4096) prune();
  }

  void merge(const ExtremeAcc& o) {
    if (is_max ? o.best > best : o.best < best) set_best(o.best);
    cands.insert(cands.end(), o.cands.begin(), o.cands.end());
    prune();
  }
};

struct ErrAcc {
  std::uint64_t count = 0;
  ExtremeAcc mn{false}, mx{true};
  void merge(const ErrAcc& o) {
    count += o.count;
    mn.merge(o.mn);
    mx.merge(o.mx);
  }
};

struct VariantAcc {
  std::array<std::array<Cell, kOutClasses>, kInClasses> cells{};
  std::array<std::array<std::uint32_t, kOutClasses>, kInClasses> min_key{}, max_key{};
  ErrAcc normal, subnormal;
  std::array<Binade, 256> binades{};
  std::array<std::array<std::array<NanCell, kNanRels>, kInClasses>, 2> nan{};

  VariantAcc() {
    for (auto& row : min_key) row.fill(0xFFFFFFFFu);
    for (auto& row : max_key) row.fill(0u);
    for (auto& b : binades) {
      b.min_rel_err = std::numeric_limits<double>::infinity();
      b.max_rel_err = -std::numeric_limits<double>::infinity();
    }
  }
};

void merge_cell(Cell& a, std::uint32_t& amin, std::uint32_t& amax, const Cell& b,
                std::uint32_t bmin, std::uint32_t bmax) {
  if (b.count == 0) return;
  if (a.count == 0) {
    a = b;
    amin = bmin;
    amax = bmax;
    return;
  }
  a.count += b.count;
  a.first_input = std::min(a.first_input, b.first_input);
  a.last_input = std::max(a.last_input, b.last_input);
  if (bmin < amin || (bmin == amin && b.min_output_input < a.min_output_input)) {
    amin = bmin;
    a.min_output = b.min_output;
    a.min_output_input = b.min_output_input;
  }
  if (bmax > amax || (bmax == amax && b.max_output_input < a.max_output_input)) {
    amax = bmax;
    a.max_output = b.max_output;
    a.max_output_input = b.max_output_input;
  }
}

void merge_nan(NanCell& a, const NanCell& b) {
  if (b.count == 0) return;
  if (a.count == 0 || b.example_input < a.example_input) {
    a.example_input = b.example_input;
    a.example_output = b.example_output;
  }
  a.count += b.count;
}

void merge_binade(Binade& a, const Binade& b) {
  a.inputs += b.inputs;
  if (b.scale_mismatches) {
    a.scale_mismatches += b.scale_mismatches;
    a.first_mismatch = std::min(a.first_mismatch, b.first_mismatch);
  }
  if (b.min_rel_err < a.min_rel_err || (b.min_rel_err == a.min_rel_err && b.min_input < a.min_input)) {
    a.min_rel_err = b.min_rel_err;
    a.min_input = b.min_input;
  }
  if (b.max_rel_err > a.max_rel_err || (b.max_rel_err == a.max_rel_err && b.max_input < a.max_input)) {
    a.max_rel_err = b.max_rel_err;
    a.max_input = b.max_input;
  }
}

void merge_variant(VariantAcc& a, const VariantAcc& b) {
  for (int c = 0; c < kInClasses; ++c)
    for (int o = 0; o < kOutClasses; ++o)
      merge_cell(a.cells[c][o], a.min_key[c][o], a.max_key[c][o], b.cells[c][o], b.min_key[c][o],
                 b.max_key[c][o]);
  a.normal.merge(b.normal);
  a.subnormal.merge(b.subnormal);
  for (int e = 0; e < 256; ++e) merge_binade(a.binades[e], b.binades[e]);
  for (int m = 0; m < 2; ++m)
    for (int c = 0; c < kInClasses; ++c)
      for (int r = 0; r < kNanRels; ++r) merge_nan(a.nan[m][c][r], b.nan[m][c][r]);
}

NanRel nan_relation(std::uint32_t in, std::uint32_t estimate, std::uint32_t out) {
  if (core::is_nan_bits(in) && out == (in | kQuiet)) return NanRel::kQuietInput;
  if (core::is_nan_bits(estimate) && out == (estimate | kQuiet)) return NanRel::kQuietEstimate;
  if (out == core::kX86DefaultNan) return NanRel::kX86Default;
  if (out == core::kCanonicalNan) return NanRel::kCanonical;
  return NanRel::kOther;
}

// `count` inputs from `in` up (ascending), the first giving `out`.
void note_nan_run(NanCell& n, std::uint32_t in, std::uint32_t out, std::uint64_t count) {
  if (n.count == 0 || in < n.example_input) {
    n.example_input = in;
    n.example_output = out;
  }
  n.count += count;
}
void note_nan(NanCell& n, std::uint32_t in, std::uint32_t out) { note_nan_run(n, in, out, 1); }

// Variant v: sub = v >> 1 (0 ieee, 1 ftz), top = v & 1 (the lp64 beyond word).
template <int V>
using VarArith = Arith<(V >> 1) ? Subnormals::kFlushToZero : Subnormals::kIeee, NanMode::kX86>;
template <int V>
using VarArithCanon = Arith<(V >> 1) ? Subnormals::kFlushToZero : Subnormals::kIeee, NanMode::kCanonical>;
template <int V>
inline constexpr std::uint32_t kTop = V & 1;

template <int V>
inline std::uint32_t result_bits(float x) {
  return core::bits(core::inv_sqrt<VarArith<V>>(x, core::InvSqrtRead::kLp64, kTop<V>));
}

constexpr std::uint32_t kBlock = 1u << 11;  // mantissas per work item (one row at most)

// One worker thread's state. A row is one sign and biased exponent and a run
// of consecutive mantissas within a block: the model is evaluated over the
// row variant by variant, then the row is accounted for in a few passes that
// the compiler can vectorise. Rows whose outputs are not all normal of one sign
// (and the one input of a row that is 0 or inf) go through note(), the
// input-by-input path.
// First index in [i, n) with a[i] == v (v is known to occur there); scans in
// chunks of 16 so that the compiler can vectorise the test.
template <typename T>
std::uint32_t find_first(const T* a, std::uint32_t i, std::uint32_t n, T v) {
  while (i + 16 <= n) {
    bool any = false;
    for (std::uint32_t j = 0; j < 16; ++j) any |= a[i + j] == v;
    if (any) break;
    i += 16;
  }
  while (a[i] != v) ++i;
  return i;
}

// min and max of a[i0, n), with 8 independent accumulators (vectorisable,
// no serial dependency chain).
template <typename T>
void min_max(const T* a, std::uint32_t i0, std::uint32_t n, T& lo, T& hi) {
  T l[8], h[8];
  for (int j = 0; j < 8; ++j) l[j] = h[j] = a[i0];
  std::uint32_t i = i0;
  for (; i + 8 <= n; i += 8)
    for (std::uint32_t j = 0; j < 8; ++j) {
      l[j] = a[i + j] < l[j] ? a[i + j] : l[j];
      h[j] = a[i + j] > h[j] ? a[i + j] : h[j];
    }
  for (; i < n; ++i) {
    l[0] = a[i] < l[0] ? a[i] : l[0];
    h[0] = a[i] > h[0] ? a[i] : h[0];
  }
  lo = l[0];
  hi = h[0];
  for (int j = 1; j < 8; ++j) {
    lo = l[j] < lo ? l[j] : lo;
    hi = h[j] > hi ? h[j] : hi;
  }
}

// Output yb (order key k) of input u offered to cell (c, o)'s extremes: the
// lowest and the highest key, a tie going to the smaller input.
void offer_extremes(VariantAcc& a, int c, int o, std::uint32_t k, std::uint32_t yb, std::uint32_t u) {
  Cell& cell = a.cells[c][o];
  if (k < a.min_key[c][o] || (k == a.min_key[c][o] && u < cell.min_output_input)) {
    a.min_key[c][o] = k;
    cell.min_output = yb;
    cell.min_output_input = u;
  }
  if (k > a.max_key[c][o] || (k == a.max_key[c][o] && u < cell.max_output_input)) {
    a.max_key[c][o] = k;
    cell.max_output = yb;
    cell.max_output_input = u;
  }
}

struct Worker {
  bool odd_by_negation = true;
  bool simd = true;  // the Highway kernels (above) for the row passes; false: the scalar loops
  std::array<VariantAcc, 4> var;
  std::array<std::uint64_t, kInClasses> inputs{};
  std::array<NegationCheck, 2> neg{};
  std::uint64_t ident_mismatch = 0;
  std::uint32_t first_ident = kNoInput;
  std::uint32_t block_m0 = 0;
  // Reference binades (biased exponents 126 / 127) of the current block:
  // results per variant and sqrt(x) in double.
  std::array<std::array<std::array<std::uint32_t, kBlock>, 4>, 2> ref{};
  std::array<std::array<double, kBlock>, 2> ref_sqrt{};
  std::array<bool, 2> ref_ok{};
  // The current row: inputs row_base | (row_m_lo + i).
  std::uint32_t row_base = 0, row_m_lo = 0;
  std::array<std::array<std::uint32_t, kBlock>, 4> ys{};
  std::array<double, kBlock> sq{}, rs{};
  // sqrt(x) of the row's input i: sqp[i] * sqs (the reference binade's
  // sqrt and 2^k for normal rows, no copy; sq and 1 otherwise).
  const double* sqp = sq.data();
  double sqs = 1.0;
  double sq_at(std::uint32_t i) const { return sqp[i] * sqs; }

  ErrAcc& err_of(int v, bool normal) { return normal ? var[v].normal : var[v].subnormal; }
  float x_at(std::uint32_t i) const { return core::from_bits(row_base | (row_m_lo + i)); }

  template <int V>
  void eval_row(std::uint32_t n) {
    for (std::uint32_t i = 0; i < n; ++i)
      ys[V][i] = core::bits(core::inv_sqrt<VarArith<V>>(x_at(i), core::InvSqrtRead::kLp64, kTop<V>));
  }

  // The odd variant V from the even one, V - 1: the negation where the even
  // result is not a NaN (a theorem, see docs/invsqrt.md and the header), the
  // model itself where it is.
  // Where the SIMD kernel left a NaN: the scalar model, which decides NaN encodings.
  template <int V>
  void fix_nan_lanes(std::uint32_t n) {
    for (std::uint32_t i = 0; i < n; ++i)
      if (core::is_nan_bits(ys[V][i]))
        ys[V][i] = core::bits(core::inv_sqrt<VarArith<V>>(x_at(i), core::InvSqrtRead::kLp64, kTop<V>));
  }

  template <int V>
  void odd_from_even(std::uint32_t n) {
    const std::uint32_t* ev = ys[V - 1].data();
    std::uint32_t* od = ys[V].data();
    std::uint32_t nan = 0;
    if (simd) {
      nan = HWY_DYNAMIC_DISPATCH(NegateRow)(ev, od, n) ? 1u : 0u;
    } else {
      for (std::uint32_t i = 0; i < n; ++i) {
        od[i] = ev[i] ^ core::kSignBit;
        nan |= static_cast<std::uint32_t>((ev[i] & ~core::kSignBit) > core::kExpMask);
      }
    }
    if (nan)
      for (std::uint32_t i = 0; i < n; ++i)
        if (core::is_nan_bits(ev[i]))
          od[i] = core::bits(core::inv_sqrt<VarArith<V>>(x_at(i), core::InvSqrtRead::kLp64, kTop<V>));
  }

  // One input, one variant, everything: the reference path.
  template <int V>
  void note(std::uint32_t u, std::uint32_t yb, double sx, bool pf, bool pos_normal) {
    VariantAcc& a = var[V];
    const int c = static_cast<int>(classify_input(u));
    const auto o = static_cast<int>(classify_output(yb));
    const bool is_nan = o == static_cast<int>(OutClass::kNan);
    Cell& cell = a.cells[c][o];
    ++cell.count;
    if (u < cell.first_input) cell.first_input = u;
    if (u > cell.last_input) cell.last_input = u;
    offer_extremes(a, c, o, out_key(yb, is_nan), yb, u);
    if (is_nan) {
      const float x = core::from_bits(u);
      const std::uint32_t est = core::invsqrt_estimate_bits(u, core::InvSqrtRead::kLp64, kTop<V>);
      note_nan(a.nan[0][c][static_cast<int>(nan_relation(u, est, yb))], u, yb);
      const std::uint32_t yc = core::bits(
          core::inv_sqrt<VarArithCanon<V>>(x, core::InvSqrtRead::kLp64, kTop<V>));
      const NanRel rc = core::is_nan_bits(yc) ? nan_relation(u, est, yc) : NanRel::kOther;
      note_nan(a.nan[1][c][static_cast<int>(rc)], u, yc);
    } else if (pf) {
      const double r = static_cast<double>(core::from_bits(yb)) * sx - 1.0;
      ErrAcc& err = err_of(V, pos_normal);
      ++err.count;
      err.mn.offer(u, yb, r);
      err.mx.offer(u, yb, r);
      if (pos_normal) {
        Binade& b = a.binades[(u >> 23) & 0xFFu];
        if (r < b.min_rel_err || (r == b.min_rel_err && u < b.min_input)) { b.min_rel_err = r; b.min_input = u; }
        if (r > b.max_rel_err || (r == b.max_rel_err && u < b.max_input)) { b.max_rel_err = r; b.max_input = u; }
      }
    }
  }

  // Row [i0, n) of variant V, all outputs normal and of one sign, one input class.
  template <int V>
  // lo / hi: the min / max encoding of y[i0, n).
  void fast_row(std::uint32_t base, std::uint32_t m_lo, std::uint32_t i0, std::uint32_t n, std::uint32_t lo,
                std::uint32_t hi, bool pf, bool pos_normal) {
    VariantAcc& a = var[V];
    const std::uint32_t* y = ys[V].data();
    const std::uint32_t u0 = base | (m_lo + i0), u1 = base | (m_lo + n - 1);
    const int c = static_cast<int>(classify_input(u0));
    const bool negative = (y[i0] & core::kSignBit) != 0;
    const int o = static_cast<int>(negative ? OutClass::kNegNormal : OutClass::kPosNormal);
    Cell& cell = a.cells[c][o];
    cell.count += n - i0;
    cell.first_input = std::min(cell.first_input, u0);
    cell.last_input = std::max(cell.last_input, u1);
    // Same sign: value order is encoding order (positive) or its reverse.
    const std::uint32_t kmin = out_key(negative ? hi : lo, false), kmax = out_key(negative ? lo : hi, false);
    // Look for the (smallest) input attaining an extreme only when it can win.
    if (kmin <= a.min_key[c][o]) {
      const std::uint32_t vmin = negative ? hi : lo;
      const std::uint32_t umin = base | (m_lo + find_first(y, i0, n, vmin));
      if (kmin < a.min_key[c][o] || umin < cell.min_output_input) {
        a.min_key[c][o] = kmin;
        cell.min_output = vmin;
        cell.min_output_input = umin;
      }
    }
    if (kmax >= a.max_key[c][o]) {
      const std::uint32_t vmax = negative ? lo : hi;
      const std::uint32_t umax = base | (m_lo + find_first(y, i0, n, vmax));
      if (kmax > a.max_key[c][o] || umax < cell.max_output_input) {
        a.max_key[c][o] = kmax;
        cell.max_output = vmax;
        cell.max_output_input = umax;
      }
    }
    if (!pf) return;
    double* r = rs.data();
    double rmin = 0, rmax = 0;
    if (simd) {
      HWY_DYNAMIC_DISPATCH(RelErrRow)(y + i0, sqp + i0, sqs, r + i0, n - i0, &rmin, &rmax);
    } else {
      for (std::uint32_t i = i0; i < n; ++i) r[i] = static_cast<double>(std::bit_cast<float>(y[i])) * sq_at(i) - 1.0;
      min_max(r, i0, n, rmin, rmax);
    }
    ErrAcc& err = err_of(V, pos_normal);
    err.count += n - i0;
    if (err.mn.near(rmin))
      for (std::uint32_t i = i0; i < n; ++i) err.mn.offer(base | (m_lo + i), y[i], r[i]);
    if (err.mx.near(rmax))
      for (std::uint32_t i = i0; i < n; ++i) err.mx.offer(base | (m_lo + i), y[i], r[i]);
    if (pos_normal) {
      Binade& b = a.binades[(base >> 23) & 0xFFu];
      if (rmin <= b.min_rel_err) {
        const std::uint32_t w = base | (m_lo + find_first(r, i0, n, rmin));
        if (rmin < b.min_rel_err || w < b.min_input) { b.min_rel_err = rmin; b.min_input = w; }
      }
      if (rmax >= b.max_rel_err) {
        const std::uint32_t w = base | (m_lo + find_first(r, i0, n, rmax));
        if (rmax > b.max_rel_err || w < b.max_input) { b.max_rel_err = rmax; b.max_input = w; }
      }
    }
  }

  // Row [i0, n) of variant V when every output is one encoding that is not a
  // NaN and the inputs are not positive finite (no error to account): what
  // note<V> does input by input, done once. (The negative inputs from about
  // -2^-4 down give -inf or +inf on a whole row: a quarter of all inputs.)
  // False, and nothing done, for any other row.
  template <int V>
  bool uniform_row(std::uint32_t base, std::uint32_t m_lo, std::uint32_t i0, std::uint32_t n, std::uint32_t lo,
                   std::uint32_t hi) {
    if (lo != hi || core::is_nan_bits(lo)) return false;
    const std::uint32_t u0 = base | (m_lo + i0), u1 = base | (m_lo + n - 1);
    const InClass ci = classify_input(u0);
    if (classify_input(u1) != ci) return false;  // (finite inputs of one row: one class)
    VariantAcc& a = var[V];
    const int c = static_cast<int>(ci);
    const int o = static_cast<int>(classify_output(lo));
    Cell& cell = a.cells[c][o];
    cell.count += n - i0;
    cell.first_input = std::min(cell.first_input, u0);
    cell.last_input = std::max(cell.last_input, u1);
    // note<V> in ascending u: only the row's first input can set an extreme.
    offer_extremes(a, c, o, out_key(lo, false), lo, u0);
    return true;
  }

  // A row of NaN inputs (biased exponent 255, mantissas m_lo.. m_lo+n-1, all
  // nonzero), every variant: what evaluating the model and note<V> input by
  // input would do, done once per variant. It rests on a fact of the model:
  // every variant returns a NaN x quieted (x | quiet bit) under the x86 rule
  // and the canonical NaN under the canonical one (the unit test
  // InvSqrtNan.NanInputsGiveTheQuietInputOrTheCanonicalNan checks these
  // outputs on all 2^24 - 2 NaN encodings). Why: the estimate y0 of a NaN x
  // is never a NaN (the magic constant minus half of x's bits has an
  // exponent field below all ones), so each of the Newton step's operations
  // has exactly one NaN operand, the one carried from x * 0.5; and as y0 is
  // no NaN, nan_relation's "quiet estimate" case cannot arise. So each input is in the NaN output class with the
  // relation "quiet input" (and "canonical" for the canonical rule); the
  // outputs x | quiet increase with x within a row (a row never spans the
  // quiet bit), so the row's first input has the least and its last the
  // greatest; and the even and odd variants give the same NaN. The row that
  // holds 0x7FC00000, whose canonical result is its own quieted self, and
  // rows of two input classes go the long way (false, nothing done).
  bool nan_row(std::uint32_t base, std::uint32_t m_lo, std::uint32_t n) {
    const std::uint32_t u0 = base | m_lo, u1 = base | (m_lo + n - 1);
    if (((base >> 23) & 0xFFu) != 255 || m_lo == 0) return false;
    if (u0 <= core::kCanonicalNan && core::kCanonicalNan <= u1) return false;
    const InClass ci = classify_input(u0);
    if (classify_input(u1) != ci) return false;
    const int c = static_cast<int>(ci), o = static_cast<int>(OutClass::kNan);
    for (VariantAcc& a : var) {
      Cell& cell = a.cells[c][o];
      cell.count += n;
      cell.first_input = std::min(cell.first_input, u0);
      cell.last_input = std::max(cell.last_input, u1);
      offer_extremes(a, c, o, out_key(u0 | kQuiet, true), u0 | kQuiet, u0);
      offer_extremes(a, c, o, out_key(u1 | kQuiet, true), u1 | kQuiet, u1);
      note_nan_run(a.nan[0][c][static_cast<int>(NanRel::kQuietInput)], u0, u0 | kQuiet, n);
      note_nan_run(a.nan[1][c][static_cast<int>(NanRel::kCanonical)], u0, core::kCanonicalNan, n);
    }
    for (NegationCheck& ng : neg) {
      ng.both_nan += n;
      ng.same_nan += n;
    }
    return true;
  }

  template <int V>
  void account(std::uint32_t base, std::uint32_t m_lo, std::uint32_t n, bool pos_finite, bool pos_normal) {
    const std::uint32_t* y = ys[V].data();
    // Input m = 0 of a row of exponent 0 or 255 is a zero or an infinity.
    const bool special_first = m_lo == 0 && (((base >> 23) & 0xFFu) == 0 || ((base >> 23) & 0xFFu) == 255);
    std::uint32_t i0 = 0;
    if (special_first) {
      const bool pf = pos_finite && ((base >> 23) & 0xFFu) != 0;  // +0 has no finite true value
      note<V>(base, y[0], pf ? sq_at(0) : 0.0, pf, pos_normal);
      i0 = 1;
    }
    if (i0 >= n) return;
    std::uint32_t bad = 0, all_or = 0, all_and = 0xFFFFFFFFu, lo = 0, hi = 0;
    if (simd) {
      bad = HWY_DYNAMIC_DISPATCH(RowShape)(y + i0, n - i0, &lo, &hi);  // bit 1: mixed signs
      all_and = 0;
    } else {
      for (std::uint32_t i = i0; i < n; ++i) {
        const std::uint32_t e = (y[i] >> 23) & 0xFFu;
        bad |= static_cast<std::uint32_t>(e == 0) | static_cast<std::uint32_t>(e == 255);
        all_or |= y[i];
        all_and &= y[i];
      }
    }
    if (!bad && ((all_or ^ all_and) & core::kSignBit) == 0) {
      if (!simd) min_max(y, i0, n, lo, hi);
      fast_row<V>(base, m_lo, i0, n, lo, hi, pos_finite, pos_normal);
      return;
    }
    // The uniform rows with the SIMD passes only: --scalar keeps note<V> on
    // them, so that tests/invsqrt's SIMD-against-scalar comparison checks it.
    if (simd && !pos_finite && uniform_row<V>(base, m_lo, i0, n, lo, hi)) return;
    for (std::uint32_t i = i0; i < n; ++i) note<V>(base | (m_lo + i), y[i], sq_at(i), pos_finite, pos_normal);
  }

  void compute_ref(int parity) {
    const std::uint32_t e = static_cast<std::uint32_t>(parity ? SweepResult::kRefOddExp
                                                              : SweepResult::kRefEvenExp);
    for (std::uint32_t i = 0; i < kBlock; ++i) {
      const float x = core::from_bits((e << 23) | (block_m0 + i));
      ref[parity][0][i] = result_bits<0>(x);
      ref[parity][1][i] = result_bits<1>(x);
      ref[parity][2][i] = result_bits<2>(x);
      ref[parity][3][i] = result_bits<3>(x);
      ref_sqrt[parity][i] = std::sqrt(static_cast<double>(x));
    }
    ref_ok[parity] = true;
  }

  void negation_row(NegationCheck& ng, std::uint32_t base, std::uint32_t m_lo, std::uint32_t n,
                    const std::uint32_t* even, const std::uint32_t* odd) {
    std::uint32_t diff = 0, nan = 0;
    if (simd) {
      diff = HWY_DYNAMIC_DISPATCH(IsNegatedRow)(even, odd, n) ? 0u : 1u;
    } else {
      for (std::uint32_t i = 0; i < n; ++i) {
        diff |= (even[i] ^ odd[i]) ^ core::kSignBit;
        nan |= static_cast<std::uint32_t>((even[i] & ~core::kSignBit) > core::kExpMask);
      }
    }
    if (diff == 0 && nan == 0) {
      ng.negated += n;
      return;
    }
    for (std::uint32_t i = 0; i < n; ++i) {
      const bool ne = core::is_nan_bits(even[i]), no = core::is_nan_bits(odd[i]);
      if (!ne && !no && odd[i] == (even[i] ^ core::kSignBit)) {
        ++ng.negated;
      } else if (ne && no) {
        ++ng.both_nan;
        if (even[i] == odd[i]) ++ng.same_nan;
      } else {
        ++ng.other;
        ng.first_other = std::min(ng.first_other, base | (m_lo + i));
      }
    }
  }

  // Inputs base|m for m in [m_lo, m_hi), one sign and exponent.
  void row(std::uint32_t sign, std::uint32_t e, std::uint32_t m_lo, std::uint32_t m_hi) {
    const std::uint32_t base = (sign << 31) | (e << 23);
    const std::uint32_t n = m_hi - m_lo;
    const bool pos_finite = sign == 0 && e != 255;
    const bool pos_normal = pos_finite && e != 0;
    const int parity = static_cast<int>(e & 1u);
    row_base = base;
    row_m_lo = m_lo;
    // Input classes and the int32 read identity.
    {
      std::uint32_t mism = 0;
      if (simd) {
        mism = HWY_DYNAMIC_DISPATCH(Int32IdentityMismatches)(base | m_lo, n);
      } else {
        for (std::uint32_t i = 0; i < n; ++i) {
          const std::uint32_t u = base | (m_lo + i);
          mism += static_cast<std::uint32_t>(core::invsqrt_estimate_bits(u, core::InvSqrtRead::kInt32, 0) !=
                                             core::invsqrt_estimate_bits(u, core::InvSqrtRead::kLp64, u >> 31));
        }
      }
      if (mism) {
        ident_mismatch += mism;
        for (std::uint32_t i = 0; i < n; ++i) {
          const std::uint32_t u = base | (m_lo + i);
          if (core::invsqrt_estimate_bits(u, core::InvSqrtRead::kInt32, 0) !=
              core::invsqrt_estimate_bits(u, core::InvSqrtRead::kLp64, u >> 31)) {
            first_ident = std::min(first_ident, u);
            break;
          }
        }
      }
      std::uint32_t i = 0;
      if (m_lo == 0) {
        ++inputs[static_cast<int>(classify_input(base))];
        i = 1;
      }
      if (i < n) inputs[static_cast<int>(classify_input(base | (m_lo + i)))] += n - i;
    }
    // NaN inputs, with the SIMD passes only (--scalar keeps the long way, so
    // that tests/invsqrt's SIMD-against-scalar comparison checks this).
    if (simd && nan_row(base, m_lo, n)) return;
    if (simd) {
      // Positive x with biased exponent 2..254: x, x*0.5 >= 2^-126 and the
      // estimate y0 are normal, (x*0.5)*y0 ~ sqrt(x)/2, t2 ~ 0.5, 1.5 - t2 ~ 1
      // and y ~ y0 are normal by factors of 2^60 and more: nothing to flush.
      // (Checked: tests/invsqrt's SIMD-against-scalar comparison, whose
      // scalar passes flush every value, on the lowest and the largest binades.)
      const bool ftz_is_ieee = sign == 0 && e >= 2 && e <= 254;
      if (HWY_DYNAMIC_DISPATCH(EvalEven)(base | m_lo, n, ys[0].data(), ys[2].data(), ftz_is_ieee)) {
        fix_nan_lanes<0>(n);
        fix_nan_lanes<2>(n);
      }
    } else {
      eval_row<0>(n);
      eval_row<2>(n);
    }
    if (odd_by_negation) {
      odd_from_even<1>(n);
      odd_from_even<3>(n);
    } else {
      eval_row<1>(n);
      eval_row<3>(n);
    }
    // sqrt(x): for normal x = x_ref * 4^k it is sqrt(x_ref) * 2^k exactly.
    int kexp = 0;
    if (pos_normal) {
      if (!ref_ok[parity]) compute_ref(parity);
      kexp = (static_cast<int>(e) - (parity ? SweepResult::kRefOddExp : SweepResult::kRefEvenExp)) / 2;
      sqp = ref_sqrt[parity].data() + (m_lo - block_m0);
      sqs = std::ldexp(1.0, kexp);
    } else {
      if (pos_finite)
        for (std::uint32_t i = 0; i < n; ++i) sq[i] = std::sqrt(static_cast<double>(x_at(i)));
      sqp = sq.data();
      sqs = 1.0;
    }
    account<0>(base, m_lo, n, pos_finite, pos_normal);
    account<1>(base, m_lo, n, pos_finite, pos_normal);
    account<2>(base, m_lo, n, pos_finite, pos_normal);
    account<3>(base, m_lo, n, pos_finite, pos_normal);
    negation_row(neg[0], base, m_lo, n, ys[0].data(), ys[1].data());
    negation_row(neg[1], base, m_lo, n, ys[2].data(), ys[3].data());
    if (pos_normal) {
      // Results at x * 4^k are the reference's scaled by 2^-k: encodings - k*2^23.
      const std::uint32_t shift = static_cast<std::uint32_t>(kexp) << 23;  // modulo 2^32
      for (int v = 0; v < 4; ++v) {
        const std::uint32_t* y = ys[v].data();
        const std::uint32_t* rf = ref[parity][v].data() + (m_lo - block_m0);
        std::uint32_t mism = 0;
        if (simd)
          mism = HWY_DYNAMIC_DISPATCH(ScaleMismatches)(y, rf, shift, n);
        else
          for (std::uint32_t i = 0; i < n; ++i) mism += static_cast<std::uint32_t>(y[i] != rf[i] - shift);
        Binade& b = var[v].binades[e];
        b.inputs += n;
        if (mism) {
          b.scale_mismatches += mism;
          for (std::uint32_t i = 0; i < n; ++i)
            if (y[i] != rf[i] - shift) {
              b.first_mismatch = std::min(b.first_mismatch, base | (m_lo + i));
              break;
            }
        }
      }
    }
  }
};

Extreme finish_extreme(ExtremeAcc acc, bool is_max) {
  Extreme out;
  // Keep only the inputs near the final best: the threshold grows with the
  // best, so every one of them was kept by whichever worker saw it, and the
  // count (`candidates`) does not depend on the thread count or scheduling.
  acc.prune();
  if (acc.cands.empty()) return out;
  // Exact comparison on y*sqrt(x) (see the comment at the top of the file).
  bool have = false;
  Big best;
  for (const Candidate& c : acc.cands) {
    const float x = core::from_bits(c.input), y = core::from_bits(c.output);
    const Big s = std::isinf(y) ? Big(y) : exact_scaled(x, y);
    if (!have || (is_max ? s > best : s < best)) {
      have = true;
      best = s;
      out.input = c.input;
      out.output = c.output;
      out.rel_err_double = c.r;
      out.attained_by = 1;
    } else if (s == best) {
      ++out.attained_by;
      if (c.input < out.input) {
        out.input = c.input;
        out.output = c.output;
        out.rel_err_double = c.r;
      }
    }
  }
  out.set = true;
  out.candidates = acc.cands.size();
  const ExactErr e = exact_rel_err(core::from_bits(out.input), core::from_bits(out.output));
  out.rel_err = e.value;
  out.rel_err_exact = e.text;
  return out;
}

ErrStats finish_err(const ErrAcc& a) {
  ErrStats s;
  s.count = a.count;
  s.min = finish_extreme(a.mn, false);
  s.max = finish_extreme(a.mx, true);
  return s;
}

// A variant's accumulator restricted to the input classes of one sign.
void copy_classes(ProfileResult& p, const VariantAcc& v, const std::array<std::uint64_t, kInClasses>& inputs,
                  int sign /* -1 all */) {
  for (int c = 0; c < kInClasses; ++c) {
    const bool neg = (c <= 5) ? (c & 1) != 0 : (c == 7 || c == 10 || c == 11);
    if (sign >= 0 && neg != (sign == 1)) continue;
    p.cells[c] = v.cells[c];
    p.inputs[c] = inputs[c];
    for (int m = 0; m < 2; ++m) p.nan[m][c] = v.nan[m][c];
  }
}

}  // namespace

std::vector<std::string> simd_targets() {
  std::vector<std::string> names;
  for (const std::int64_t t : hwy::SupportedAndGeneratedTargets()) names.emplace_back(hwy::TargetName(t));
  return names;  // bit order is best first on x86 (HWY_AVX3 < HWY_AVX2 < ...)
}

namespace {

// Restricts Highway's dispatch to one target while alive (none: no change).
class TargetChoice {
 public:
  explicit TargetChoice(const std::string& name) {
    if (name.empty()) return;
    for (const std::int64_t t : hwy::SupportedAndGeneratedTargets())
      if (name == hwy::TargetName(t)) {
        hwy::SetSupportedTargetsForTest(t);
        set_ = true;
        return;
      }
    std::string known;
    for (const std::string& n : simd_targets()) known += (known.empty() ? "" : ", ") + n;
    throw std::invalid_argument("invsqrt sweep: unknown SIMD target \"" + name + "\" (this CPU: " + known + ")");
  }
  ~TargetChoice() {
    if (set_) hwy::SetSupportedTargetsForTest(0);
  }
  TargetChoice(const TargetChoice&) = delete;
  TargetChoice& operator=(const TargetChoice&) = delete;

 private:
  bool set_ = false;
};

}  // namespace

SweepResult sweep(const SweepOptions& opt) {
  if (opt.end > 0x1'0000'0000ull || opt.begin > opt.end)
    throw std::invalid_argument("invsqrt sweep: range must lie within [0, 2^32]");
  const TargetChoice choice(opt.simd ? opt.simd_target : std::string());
  const auto t0 = std::chrono::steady_clock::now();
  unsigned nthreads = opt.threads ? opt.threads : std::max(1u, std::thread::hardware_concurrency());

  constexpr std::uint32_t kItems = (1u << 23) / kBlock;  // 4096
  const std::uint64_t total = opt.end - opt.begin;
  std::atomic<std::uint32_t> next{0};
  std::atomic<std::uint64_t> done{0};
  std::atomic<unsigned> finished{0};
  std::vector<std::unique_ptr<Worker>> workers;
  for (unsigned t = 0; t < nthreads; ++t) {
    workers.push_back(std::make_unique<Worker>());
    workers.back()->odd_by_negation = !opt.evaluate_odd;
    workers.back()->simd = opt.simd;
  }
  std::exception_ptr failure;
  std::mutex failure_mu;

  auto work = [&](Worker& w) {
    try {
      for (;;) {
        const std::uint32_t item = next.fetch_add(1);
        if (item >= kItems) break;
        const std::uint32_t m0 = item * kBlock, m1 = m0 + kBlock;
        w.block_m0 = m0;
        w.ref_ok = {false, false};
        std::uint64_t n = 0;
        for (std::uint32_t sign = 0; sign < 2; ++sign) {
          for (std::uint32_t e = 0; e < 256; ++e) {
            const std::uint64_t base = (std::uint64_t{sign} << 31) | (std::uint64_t{e} << 23);
            const std::uint64_t lo = std::max<std::uint64_t>(base | m0, opt.begin);
            const std::uint64_t hi = std::min<std::uint64_t>(base | m1, opt.end);
            if (lo >= hi) continue;
            w.row(sign, e, static_cast<std::uint32_t>(lo - base), static_cast<std::uint32_t>(hi - base));
            n += hi - lo;
          }
        }
        done.fetch_add(n, std::memory_order_relaxed);
      }
    } catch (...) {
      std::lock_guard lock(failure_mu);
      if (!failure) failure = std::current_exception();
      next.store(kItems);
    }
    finished.fetch_add(1);
  };

  std::vector<std::thread> threads;
  threads.reserve(nthreads);
  for (unsigned t = 0; t < nthreads; ++t) threads.emplace_back(work, std::ref(*workers[t]));
  while (finished.load() < nthreads) {
    std::this_thread::sleep_for(std::chrono::milliseconds(opt.progress ? 250 : 20));
    if (opt.progress) opt.progress(done.load(std::memory_order_relaxed), total);
  }
  for (auto& t : threads) t.join();
  if (failure) std::rethrow_exception(failure);

  // Merge in thread order; every merge is order-independent (ties go to the
  // smallest input), so the result does not depend on scheduling.
  Worker& all = *workers[0];
  for (unsigned t = 1; t < nthreads; ++t) {
    Worker& w = *workers[t];
    for (int v = 0; v < 4; ++v) merge_variant(all.var[v], w.var[v]);
    for (int c = 0; c < kInClasses; ++c) all.inputs[c] += w.inputs[c];
    for (int s = 0; s < 2; ++s) {
      NegationCheck& a = all.neg[s];
      const NegationCheck& b = w.neg[s];
      a.negated += b.negated;
      a.both_nan += b.both_nan;
      a.same_nan += b.same_nan;
      if (b.other) a.first_other = a.other ? std::min(a.first_other, b.first_other) : b.first_other;
      a.other += b.other;
    }
    if (w.ident_mismatch)
      all.first_ident = all.ident_mismatch ? std::min(all.first_ident, w.first_ident) : w.first_ident;
    all.ident_mismatch += w.ident_mismatch;
  }

  SweepResult res;
  res.begin = opt.begin;
  res.end = opt.end;
  res.inputs = total;
  res.threads = nthreads;
  res.negation = all.neg;
  res.odd_evaluated = opt.evaluate_odd;
  res.simd = opt.simd ? HWY_DYNAMIC_DISPATCH(KernelTarget)() : "scalar";
  res.int32_identity_mismatches = all.ident_mismatch;
  res.first_int32_identity_mismatch = all.first_ident;
  for (int s = 0; s < 2; ++s) {
    const Subnormals sub = s ? Subnormals::kFlushToZero : Subnormals::kIeee;
    const VariantAcc& even = all.var[s * 2];
    const VariantAcc& odd = all.var[s * 2 + 1];
    ProfileResult& pe = res.profiles[static_cast<int>(Read::kLp64Even)][s];
    ProfileResult& po = res.profiles[static_cast<int>(Read::kLp64Odd)][s];
    ProfileResult& pi = res.profiles[static_cast<int>(Read::kInt32)][s];
    pe.id = {Read::kLp64Even, sub};
    po.id = {Read::kLp64Odd, sub};
    pi.id = {Read::kInt32, sub};
    copy_classes(pe, even, all.inputs, -1);
    copy_classes(po, odd, all.inputs, -1);
    copy_classes(pi, even, all.inputs, 0);
    copy_classes(pi, odd, all.inputs, 1);
    pe.pos_normal = finish_err(even.normal);
    pe.pos_subnormal = finish_err(even.subnormal);
    po.pos_normal = finish_err(odd.normal);
    po.pos_subnormal = finish_err(odd.subnormal);
    // int32 on positive inputs is the even variant.
    pi.pos_normal = pe.pos_normal;
    pi.pos_subnormal = pe.pos_subnormal;
    pe.binades = even.binades;
    po.binades = odd.binades;
    pi.binades = even.binades;
  }
  for (auto& per_read : res.profiles)
    for (auto& p : per_read)
      for (auto& b : p.binades)
        if (b.inputs == 0) b.min_rel_err = b.max_rel_err = 0;
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

}  // namespace quadcheck::oracle::invsqrt
#endif  // HWY_ONCE
