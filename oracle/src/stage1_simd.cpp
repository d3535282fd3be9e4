// quadcheck oracle: stage 1 of the certified filter (fast.hpp) for many
// quadrics at once, one quadric per SIMD lane, with Highway's runtime
// dispatch (AVX-512, AVX2, the scalar fallback; as core/src/batch.cpp).
//
// The lanes run fast.hpp's stage1_of, the one spelling of stage 1, on
// vectors of doubles: the same operations in the same order as the scalar
// stage1<double>, so every lane holds the scalar's bits (IEEE double +, -,
// * and |x| give the same result in every lane width; the library carries
// core's -ffp-contract=off, so nothing is fused). The proof in fast.hpp is
// about those operations, not about how many run at once.
//
// The coefficients are ten floats per quadric (the vector's buffer); they
// are first transposed into one row per coefficient, padded with zeros to
// a whole number of vectors (zero lanes compute zeros and are not read).
#include <cstddef>
#include <stdexcept>

#include "fast.hpp"

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "src/stage1_simd.cpp"
#include "hwy/foreach_target.h"  // IWYU pragma: keep
#include "hwy/highway.h"

HWY_BEFORE_NAMESPACE();
namespace quadcheck::oracle::detail::stage1_simd {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

using DD = hn::ScalableTag<double>;
using DF = hn::Rebind<float, DD>;  // as many floats as DD has doubles
using VD = hn::Vec<DD>;

#include "stage1_sums.inc"  // stage1_of, compiled here for this target's vectors

void Lanes(const float* rows, std::size_t padded, const core::Ray& ray, Stage1Lanes* out) {
  const DD d;
  const DF df;
  const std::size_t L = hn::Lanes(d);
  VD o[3], dir[3];
  for (std::size_t k = 0; k < 3; ++k) {
    o[k] = hn::Set(d, static_cast<double>(ray.origin[k]));
    dir[k] = hn::Set(d, static_cast<double>(ray.direction[k]));
  }
  const VD two = hn::Set(d, 2.0), four = hn::Set(d, 4.0);
  for (std::size_t x = 0; x < padded; x += L) {
    VD c[core::layout::kCoeffsPerQuad];
    for (std::size_t k = 0; k < core::layout::kCoeffsPerQuad; ++k)
      c[k] = hn::PromoteTo(d, hn::LoadU(df, rows + k * Stage1Lanes::kCap + x));
    const Stage1<VD> s = stage1_of<VD>(c, o, dir, two, four, [](VD v) { return hn::Abs(v); });
    hn::Store(s.A, d, out->A + x), hn::Store(s.MA, d, out->MA + x);
    hn::Store(s.B, d, out->B + x), hn::Store(s.MB, d, out->MB + x);
    hn::Store(s.C, d, out->C + x), hn::Store(s.MC, d, out->MC + x);
    hn::Store(s.D, d, out->D + x), hn::Store(s.X, d, out->X + x);
  }
}
std::size_t LaneCount() { return hn::Lanes(DD()); }

}  // namespace HWY_NAMESPACE
}  // namespace quadcheck::oracle::detail::stage1_simd
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace quadcheck::oracle::detail {
namespace stage1_simd {
HWY_EXPORT(Lanes);
HWY_EXPORT(LaneCount);
}  // namespace stage1_simd

void stage1_lanes(const float* coeffs, std::size_t n, const core::Ray& ray, Stage1Lanes* out) {
  const std::size_t L = HWY_DYNAMIC_DISPATCH(stage1_simd::LaneCount)();
  const std::size_t padded = (n + L - 1) / L * L;
  if (padded > Stage1Lanes::kCap) throw std::logic_error("oracle: stage1_lanes: more quadrics than lanes");
  alignas(64) float rows[core::layout::kCoeffsPerQuad * Stage1Lanes::kCap];
  for (std::size_t x = 0; x < n; ++x)
    for (std::size_t k = 0; k < core::layout::kCoeffsPerQuad; ++k)
      rows[k * Stage1Lanes::kCap + x] = coeffs[x * core::layout::kCoeffsPerQuad + k];
  for (std::size_t k = 0; k < core::layout::kCoeffsPerQuad; ++k)
    for (std::size_t x = n; x < padded; ++x) rows[k * Stage1Lanes::kCap + x] = 0.0F;
  HWY_DYNAMIC_DISPATCH(stage1_simd::Lanes)(rows, padded, ray, out);
}

}  // namespace quadcheck::oracle::detail
#endif  // HWY_ONCE
