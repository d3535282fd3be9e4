// quadcheck core: A, B, C and disc of the listing, operation for operation,
// over an `Ops` (see core::quadratic in kernel.hpp).
//
// No include guard on purpose: kernel.hpp includes it once inside namespace
// quadcheck::core, and core/src/batch.cpp includes it once per SIMD target
// inside Highway's per-target namespace, so that the batch core's lanes run
// this very code, compiled with that target's instructions (a template
// defined outside that region could not call the target's vector
// operations inline). So the evaluation order exists once. It includes
// nothing and must come after layout.hpp and <array>, inside a namespace
// that sees quadcheck::core::layout.

template <typename V>
struct Quadratic {
  V A, B, C;
};

// The terms of a quadric and of a ray that A, B and C share: the doubled
// coefficients 2*b, 2*c, 2*d, 2*f, 2*g, 2*i (the int 2 converted, times
// the word) and the ray's three cross sums of B. The functions below take
// the quadric either as its ten loaded coefficients, and then form each
// doubled coefficient where the listing does (A and C each form theirs, so
// counting operations, variants/ops.hpp, counts the listing's), or as
// QuadTerms, formed once by a caller that evaluates many rays
// (core/src/batch.cpp). The values, and so every bit of A, B and C, are the
// same.
template <typename V>
using Coeffs10 = std::array<V, layout::kCoeffsPerQuad>;
template <typename V>
struct QuadTerms {
  Coeffs10<V> k;      // a..j, loaded
  Coeffs10<V> twice;  // twice[n] = 2 * k[n] for n = b, c, d, f, g, i (the others unused)
};
template <typename Ops, typename V>
inline QuadTerms<V> quad_terms(const Coeffs10<V>& k) {
  using namespace layout;
  QuadTerms<V> q{k, k};
  for (std::size_t n : {kB, kC, kD, kF, kG, kI}) q.twice[n] = Ops::mul(Ops::constant(2.0F), k[n]);
  return q;
}
template <typename V>
inline const Coeffs10<V>& coeffs_of(const Coeffs10<V>& k) { return k; }
template <typename V>
inline const Coeffs10<V>& coeffs_of(const QuadTerms<V>& q) { return q.k; }
template <typename Ops, typename V>
inline V twice_of(const Coeffs10<V>& k, std::size_t n) { return Ops::mul(Ops::constant(2.0F), k[n]); }
template <typename Ops, typename V>
inline V twice_of(const QuadTerms<V>& q, std::size_t n) { return q.twice[n]; }

template <typename V>
struct RayTerms {
  std::array<V, 3> p, d;  // origin and direction, loaded
  V xy, xz, yz;           // px*dy + dx*py, px*dz + dx*pz, py*dz + dy*pz
};
template <typename Ops, typename V>
inline RayTerms<V> ray_terms(const std::array<V, 3>& p, const std::array<V, 3>& d) {
  auto cross = [](const V& pa, const V& db, const V& da, const V& pb) {
    return Ops::add(Ops::mul(pa, db), Ops::mul(da, pb));
  };
  return {p, d, cross(p[0], d[1], d[0], p[1]), cross(p[0], d[2], d[0], p[2]), cross(p[1], d[2], d[1], p[2])};
}

// A = (a*dx*dx) + (2*b*dx*dy) + (2*c*dx*dz) + (e*dy*dy) + (2*f*dy*dz) + (h*dz*dz):
// the direction's terms only (kernel variants that hoist B and C use it alone).
template <typename Ops, typename Q, typename V>
inline V quadratic_a(const Q& q, const std::array<V, 3>& d) {
  using namespace layout;
  auto mul3 = [](const V& x, const V& y, const V& z) { return Ops::mul(Ops::mul(x, y), z); };
  const auto& k = coeffs_of(q);
  const V &dx = d[0], &dy = d[1], &dz = d[2];
  V Aq = mul3(k[kA], dx, dx);
  Aq = Ops::add(Aq, mul3(twice_of<Ops>(q, kB), dx, dy));
  Aq = Ops::add(Aq, mul3(twice_of<Ops>(q, kC), dx, dz));
  Aq = Ops::add(Aq, mul3(k[kE], dy, dy));
  Aq = Ops::add(Aq, mul3(twice_of<Ops>(q, kF), dy, dz));
  Aq = Ops::add(Aq, mul3(k[kH], dz, dz));
  return Aq;
}

// B = 2 * ((a*px*dx) + (b*(px*dy + dx*py)) + (c*(px*dz + dx*pz)) + (d*dx)
//        + (e*py*dy) + (f*(py*dz + dy*pz)) + (g*dy) + (h*pz*dz) + (i*dz))
template <typename Ops, typename Q, typename V>
inline V quadratic_b(const Q& q, const RayTerms<V>& r) {
  using namespace layout;
  auto mul3 = [](const V& x, const V& y, const V& z) { return Ops::mul(Ops::mul(x, y), z); };
  const auto& k = coeffs_of(q);
  const V &px = r.p[0], &py = r.p[1], &pz = r.p[2], &dx = r.d[0], &dy = r.d[1], &dz = r.d[2];
  V s = mul3(k[kA], px, dx);
  s = Ops::add(s, Ops::mul(k[kB], r.xy));
  s = Ops::add(s, Ops::mul(k[kC], r.xz));
  s = Ops::add(s, Ops::mul(k[kD], dx));
  s = Ops::add(s, mul3(k[kE], py, dy));
  s = Ops::add(s, Ops::mul(k[kF], r.yz));
  s = Ops::add(s, Ops::mul(k[kG], dy));
  s = Ops::add(s, mul3(k[kH], pz, dz));
  s = Ops::add(s, Ops::mul(k[kI], dz));
  return Ops::mul(Ops::constant(2.0F), s);
}

// C = (a*px*px) + (2*b*px*py) + (2*c*px*pz) + (2*d*px) + (e*py*py)
//   + (2*f*py*pz) + (2*g*py) + (h*pz*pz) + (2*i*pz) + (j): the origin's terms only.
template <typename Ops, typename Q, typename V>
inline V quadratic_c(const Q& q, const std::array<V, 3>& p) {
  using namespace layout;
  auto mul3 = [](const V& x, const V& y, const V& z) { return Ops::mul(Ops::mul(x, y), z); };
  const auto& k = coeffs_of(q);
  const V &px = p[0], &py = p[1], &pz = p[2];
  V Cq = mul3(k[kA], px, px);
  Cq = Ops::add(Cq, mul3(twice_of<Ops>(q, kB), px, py));
  Cq = Ops::add(Cq, mul3(twice_of<Ops>(q, kC), px, pz));
  Cq = Ops::add(Cq, Ops::mul(twice_of<Ops>(q, kD), px));
  Cq = Ops::add(Cq, mul3(k[kE], py, py));
  Cq = Ops::add(Cq, mul3(twice_of<Ops>(q, kF), py, pz));
  Cq = Ops::add(Cq, Ops::mul(twice_of<Ops>(q, kG), py));
  Cq = Ops::add(Cq, mul3(k[kH], pz, pz));
  Cq = Ops::add(Cq, Ops::mul(twice_of<Ops>(q, kI), pz));
  Cq = Ops::add(Cq, k[kJ]);
  return Cq;
}

// disc = (B * B) - (4 * A * C)
template <typename Ops, typename V>
inline V discriminant(const Quadratic<V>& abc) {
  const V four = Ops::from_int(4);
  return Ops::sub(Ops::mul(abc.B, abc.B), Ops::mul(Ops::mul(four, abc.A), abc.C));
}

