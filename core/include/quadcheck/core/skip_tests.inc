// quadcheck core: the skip tests, written over an `Ops` so that one spelling
// serves floats (core/skip.hpp) and SIMD lanes (core/src/batch.cpp).
//
// This file has no include guard on purpose: skip.hpp includes it once inside
// namespace quadcheck::core, and batch.cpp includes it once per SIMD target
// inside Highway's per-target namespace, so that each copy is compiled with
// that target's instructions (a template defined outside that region could
// not call the target's vector operations inline). It includes nothing and
// must be included inside a namespace.

// The test's products of a direction, once per ray: dx*dx, dy*dy, dz*dz,
// dx*dy, dx*dz, dy*dz. `Ops` has mul and add (floats, or SIMD lanes).
template <typename Ops, typename V>
inline std::array<V, 6> skip_products(const V& dx, const V& dy, const V& dz) {
  return {Ops::mul(dx, dx), Ops::mul(dy, dy), Ops::mul(dz, dz),
          Ops::mul(dx, dy), Ops::mul(dx, dz), Ops::mul(dy, dz)};
}

// The form on those products: ((t0 + t1) + (t2 + t3)) + (t4 + t5), t_k =
// n_k * dd_k (each term meets at most 5 roundings; the bound allows 7).
template <typename Ops, typename V>
inline V skip_form(const std::array<V, 6>& n, const std::array<V, 6>& dd) {
  const V s01 = Ops::add(Ops::mul(n[0], dd[0]), Ops::mul(n[1], dd[1]));
  const V s23 = Ops::add(Ops::mul(n[2], dd[2]), Ops::mul(n[3], dd[3]));
  const V s45 = Ops::add(Ops::mul(n[4], dd[4]), Ops::mul(n[5], dd[5]));
  return Ops::add(Ops::add(s01, s23), s45);
}

// ---- The second skip: a quadric that cannot beat the current best ---------
//
// After the kernel's floats two_a = 2*A (A != 0), B and disc >= 0 of a
// quadric are known, its roots t0 = (-B - ds) / two_a and t1 = (-B + ds) /
// two_a (ds = sqrt(disc); core::roots) cannot be taken by the scan, whose
// update is `t < best` (strict), if the kernel's t_finals[x] (t0, t1 or 0)
// is 0 or >= best, the lane's current t_final. The smaller root is the one
// whose numerator is m - ds over |two_a|, with m = -B for two_a > 0 (t0) and
// m = B for two_a < 0 (t1). Every one of the kernel's operations is IEEE
// rounding, a non-decreasing function of its exact result that leaves a
// float unchanged, perhaps followed by FTZ's flush. So, with reals first and
// floats (best, pu, r, rsq) as bounds:
//   pu >= best |two_a|,  r <= m - pu,  r >= 0,  rsq <= r^2,  disc <= rsq
//   => sqrt(disc) <= r                    => ds <= r         (ds = fl(sqrt disc) <= fl(r) = r)
//   => m - ds >= pu                       => fl(m - ds) >= pu
//   => fl(m - ds) / |two_a| >= best       => the smaller root >= fl(best) = best,
// and so is the larger one (for two_a < 0 the kernel's -B + ds and two_a are
// the negations of m - ds and |two_a|; rounding and flushing are symmetric
// about 0). Under FTZ one step more: a numerator fl(m - ds) >= pu may be
// subnormal (pu is, when |two_a| < 2^-126 / best), and then it is flushed
// to 0 and that root is +-0. If it is the smaller root as t1 (two_a < 0),
// t1 < 0.0008: the kernel continues, t_finals[x] = 0. If it is t0 (two_a >
// 0), t0 is not > 0.0008, so the kernel takes t1, whose numerator is at
// least as large: normal, so t1 >= best, or flushed, so t1 = 0 < 0.0008 and
// the kernel continues. Either way t_finals[x] is 0 or >= best.
// The bounds come from round-to-nearest: its result is within half a
// spacing of the exact value, so the next float up (bits + 1, for x >= 0)
// is above it and the next float down (bits - 1, for x > 0) is below it.
// The test costs five float operations, three bit steps, three compares and
// two ands, against the kernel's sqrt, two divisions and the rest; its own
// operations are plain IEEE (not flushed), in the CPU's IEEE mode like all
// of core. Nothing is certified where a compare meets a NaN: p < inf keeps
// next_up off NaN and inf, and where r is +0 or r * r underflows to +0,
// next_down(+0) is a NaN (bits 0xFFFFFFFF), so disc <= rsq is false.
// `Ops` (floats here, SIMD lanes in batch.cpp) has mul, sub, abs, neg,
// flip_sign(x, s) (x with its sign flipped where s is negative), next_up,
// next_down, le, gt_zero, lt_inf and both(m1, m2).
template <typename Ops, typename V>
inline auto cannot_beat(const V& two_a, const V& b, const V& disc, const V& best) {
  const V m = Ops::flip_sign(Ops::neg(b), two_a);
  const V p = Ops::mul(best, Ops::abs(two_a));
  const V rr = Ops::sub(m, Ops::next_up(p));
  const V r = Ops::next_down(rr);
  const V rsq = Ops::next_down(Ops::mul(r, r));
  return Ops::both(Ops::both(Ops::lt_inf(p), Ops::gt_zero(rr)), Ops::le(disc, rsq));
}

