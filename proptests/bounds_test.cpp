// The two properties of issue 4's rigorous bounds (oracle/bounds.hpp,
// docs/error-analysis.md), as RapidCheck properties with shrinking, under
// every profile preset (core::kPresets) in each case. docs/properties.md.
//
//  * Bounds.HitPointOnSurfaceWithinBound: the exact hit point of reference
//    (a) lies in the box p_kernel +- bound.point (decided exactly by
//    oracle::check), AND the quadric's surface passes through that box: a
//    certified interval enclosure of Q over the box (Taylor form, exact for a
//    quadratic, in double with outward rounding, independent of the oracle's
//    big-number arithmetic) contains 0. Also the oracle's own point is on the
//    surface: Q over (a)'s double point +- 2^-40 relative contains 0.
//  * Bounds.ErrorWithinBoundFlipsOnlyAtRisk: every field the kernel computed
//    is within its bound (oracle::check, exact), and every decision the judge
//    finds flipped by rounding, in every quadric, was reported at risk; in
//    particular no decision at risk means the kernel's index is (a)'s.
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "quadcheck/core/profile.hpp"
#include "quadcheck/oracle/bounds.hpp"
#include "quadcheck/oracle/oracle.hpp"
#include "support.hpp"

namespace qo = quadcheck::oracle;
using namespace quadcheck;
using namespace quadcheck::proptest;

namespace {

// ---- Certified interval arithmetic in double (round to nearest, then one ulp
// outward: valid for every finite result, subnormals included) ---------------

struct Iv {
  double lo, hi;
};
double down(double x) { return std::nextafter(x, -std::numeric_limits<double>::infinity()); }
double up(double x) { return std::nextafter(x, std::numeric_limits<double>::infinity()); }
Iv pt(double x) { return {x, x}; }
Iv operator+(Iv a, Iv b) { return {down(a.lo + b.lo), up(a.hi + b.hi)}; }
Iv operator*(Iv a, Iv b) {
  const double p[4] = {a.lo * b.lo, a.lo * b.hi, a.hi * b.lo, a.hi * b.hi};
  double lo = p[0], hi = p[0];
  for (double x : p) lo = std::min(lo, x), hi = std::max(hi, x);
  return {down(lo), up(hi)};
}
Iv sq(Iv a) {  // a^2, tighter than a * a when a contains 0
  const double m = std::max(std::fabs(a.lo), std::fabs(a.hi));
  const double n = (a.lo <= 0 && a.hi >= 0) ? 0.0 : std::min(std::fabs(a.lo), std::fabs(a.hi));
  return {n == 0 ? 0.0 : down(n * n), up(m * m)};
}
bool finite(Iv a) { return std::isfinite(a.lo) && std::isfinite(a.hi); }
bool contains_zero(Iv a) { return a.lo <= 0 && 0 <= a.hi; }

// Q(x) = (x,1)^T M (x,1) for the coefficients a..j (core::layout::Coef), over
// the box c +- r, by the Taylor form at c (exact for a quadratic):
//   Q(c + h) = Q(c) + 2 (M3 c + m) . h + h^T M3 h,   |h_k| <= r_k.
Iv enclose_q(const qv::Coeffs& q, const std::array<double, 3>& c, const std::array<double, 3>& r) {
  const double a = q[0], b = q[1], cc = q[2], d = q[3], e = q[4], f = q[5], g = q[6], h = q[7], i = q[8], j = q[9];
  const Iv x = pt(c[0]), y = pt(c[1]), z = pt(c[2]), two = pt(2);
  const Iv qc = pt(a) * sq(x) + two * pt(b) * x * y + two * pt(cc) * x * z + two * pt(d) * x + pt(e) * sq(y) +
                two * pt(f) * y * z + two * pt(g) * y + pt(h) * sq(z) + two * pt(i) * z + pt(j);
  const Iv gx = pt(a) * x + pt(b) * y + pt(cc) * z + pt(d);  // half gradient at c
  const Iv gy = pt(b) * x + pt(e) * y + pt(f) * z + pt(g);
  const Iv gz = pt(cc) * x + pt(f) * y + pt(h) * z + pt(i);
  const Iv hx{-r[0], r[0]}, hy{-r[1], r[1]}, hz{-r[2], r[2]};
  const Iv lin = two * (gx * hx + gy * hy + gz * hz);
  const Iv quad = pt(a) * sq(hx) + two * pt(b) * hx * hy + two * pt(cc) * hx * hz + pt(e) * sq(hy) +
                  two * pt(f) * hy * hz + pt(h) * sq(hz);
  return qc + lin + quad;
}

// ---- Adversarial vectors (RapidCheck-native: every parameter shrinks to a
// small, simple case) --------------------------------------------------------

// The sphere with a dyadic centre (k/8) and r^2 = (k/4)^2: exact floats.
qv::Coeffs sphere_dyadic(const std::array<float, 3>& c, float r, bool negate) {
  const double cx = c[0], cy = c[1], cz = c[2], rr = static_cast<double>(r) * r;
  qv::Coeffs s{1, 0, 0, static_cast<float>(-cx), 1, 0, static_cast<float>(-cy), 1, static_cast<float>(-cz),
               static_cast<float>(cx * cx + cy * cy + cz * cz - rr)};
  if (negate)
    for (auto& w : s) w = -w;
  return s;
}
rc::Gen<std::array<float, 3>> gen_centre() {
  return rc::gen::map(rc::gen::container<std::vector<int>>(3, rc::gen::inRange(-40, 41)), [](const std::vector<int>& k) {
    return std::array<float, 3>{static_cast<float>(k[0]) / 8, static_cast<float>(k[1]) / 8, static_cast<float>(k[2]) / 8};
  });
}
// s * 2^-m, s = +-1: a small relative offset.
rc::Gen<double> gen_offset(int lo, int hi) {
  return rc::gen::map(rc::gen::pair(rc::gen::inRange(lo, hi + 1), rc::gen::arbitrary<bool>()),
                      [](const std::pair<int, bool>& p) { return (p.second ? -1.0 : 1.0) * std::ldexp(1.0, -p.first); });
}

// A near 0: x^2 + y^2 - z^2 = k (a cone or hyperboloid) and a direction
// (cos th, sin th, 1 + delta) near its asymptotic cone.
rc::Gen<qv::Vector> gen_a_near_zero() {
  return rc::gen::exec([] {
    const auto c = *gen_centre();
    const int k = *rc::gen::inRange(-4, 5);
    qv::Coeffs s{1, 0, 0, -c[0], 1, 0, -c[1], -1, c[2],
                 static_cast<float>(static_cast<double>(c[0]) * c[0] + static_cast<double>(c[1]) * c[1] -
                                    static_cast<double>(c[2]) * c[2] - k / 4.0)};
    const double th = *rc::gen::inRange(0, 64) * (6.283185307179586 / 64);
    core::Ray r;
    r.origin = *gen_centre();
    const bool ulp = *rc::gen::arbitrary<bool>();
    r.direction = {static_cast<float>(std::cos(th)), static_cast<float>(std::sin(th)),
                   ulp ? std::nextafter(1.0F, *rc::gen::arbitrary<bool>() ? 2.0F : 0.0F)
                       : static_cast<float>(1 + *gen_offset(8, 30))};
    return assemble(r, {s});
  });
}

// disc near 0: a ray along x grazing a sphere, its offset from the tangent r * 2^-m.
rc::Gen<qv::Vector> gen_disc_near_zero() {
  return rc::gen::exec([] {
    const auto c = *gen_centre();
    const float r = static_cast<float>(*rc::gen::inRange(1, 17)) / 4;
    core::Ray ray;
    const bool exact_tangent = *rc::gen::inRange(0, 5) == 0;
    const double off = exact_tangent ? 0.0 : *gen_offset(6, 30);
    ray.origin = {c[0] - static_cast<float>(*rc::gen::inRange(2, 21)), static_cast<float>(c[1] + r * (1 + off)),
                  static_cast<float>(c[2] + (*rc::gen::arbitrary<bool>() ? 0.0 : *gen_offset(10, 30)))};
    ray.direction = {1, static_cast<float>(*rc::gen::arbitrary<bool>() ? 0.0 : *gen_offset(20, 40)), 0};
    return assemble(ray, {sphere_dyadic(c, r, *rc::gen::arbitrary<bool>())});
  });
}

// Roots near eps: the origin about 0.0008 in front of or behind a sphere's surface.
rc::Gen<qv::Vector> gen_roots_near_eps() {
  return rc::gen::exec([] {
    const auto c = *gen_centre();
    const float r = static_cast<float>(*rc::gen::inRange(2, 13)) / 4;
    const double t = 0.0008 * (1 + *gen_offset(4, 24));
    core::Ray ray;
    const int where = *rc::gen::inRange(0, 3);  // 0: outside, front; 1: just inside; 2: inside, far wall
    const double x = where == 0 ? c[0] - r - t : where == 1 ? c[0] - r + t : c[0] + r - t;
    ray.origin = {static_cast<float>(x), c[1], c[2]};
    ray.direction = {1, 0, static_cast<float>(*rc::gen::arbitrary<bool>() ? 0.0 : *gen_offset(20, 40))};
    return assemble(ray, {sphere_dyadic(c, r, *rc::gen::arbitrary<bool>())});
  });
}

// Cancellation in -B + sqrt(disc): a x^2 + 2 d x + j from the origin along x,
// A, B, C exact, C = 2^-k: one root near 0, the other far.
rc::Gen<qv::Vector> gen_cancellation() {
  return rc::gen::exec([] {
    qv::Coeffs s{};
    s[0] = static_cast<float>(*rc::gen::inRange(4, 17)) / 8;
    s[3] = -static_cast<float>(*rc::gen::inRange(4, 17)) / 8;
    s[9] = static_cast<float>(std::ldexp(*rc::gen::inRange(8, 17) / 16.0, -*rc::gen::inRange(0, 24)));
    core::Ray r;
    r.origin = {0, 0, 0};
    r.direction = {1, 0, 0};
    return assemble(r, {s});
  });
}

// Candidates near the cap 1000000.125: x^2 - 1e12 (+- ulps) from the origin,
// or a unit sphere at distance ~1e6.
rc::Gen<qv::Vector> gen_near_cap() {
  return rc::gen::exec([] {
    core::Ray r;
    r.origin = {0, 0, 0};
    r.direction = {1, 0, 0};
    if (*rc::gen::arbitrary<bool>()) {
      qv::Coeffs s{};
      s[0] = 1;
      s[9] = -core::step_ulps(1.0e12F, *rc::gen::inRange(-32, 33));
      return assemble(r, {s});
    }
    const float x = core::step_ulps(1000001.125F, *rc::gen::inRange(-8, 9));
    return assemble(r, {sphere_dyadic({x, 0, 0}, 1, false), sphere_dyadic({x, 0, 0}, 1, false)});
  });
}

// Near ties: a sphere and its copy with j moved by a few ulps.
rc::Gen<qv::Vector> gen_near_tie() {
  return rc::gen::exec([] {
    const auto c = *gen_centre();
    const float r = static_cast<float>(*rc::gen::inRange(1, 17)) / 4;
    qv::Coeffs s = sphere_dyadic(c, r, false), u = s;
    u[9] = core::step_ulps(u[9], *rc::gen::inRange(-3, 4));
    core::Ray ray;
    ray.origin = {c[0] - 10, c[1] + static_cast<float>(*rc::gen::inRange(-8, 9)) / 16 * r, c[2]};
    ray.direction = {1, 0, 0};
    return *rc::gen::arbitrary<bool>() ? assemble(ray, {s, u}) : assemble(ray, {u, s});
  });
}

// Huge exponent spans: a vector with every quadric's coefficients times its
// own 2^k, the direction times 2^m, the origin times 2^p (rounded: products
// may underflow to subnormals or 0, or overflow).
rc::Gen<qv::Vector> gen_exponent_span() {
  return rc::gen::exec([] {
    qv::Vector v = *rc::gen::oneOf(gen_int_vector(3), gen_family_vector(finite_ray_kinds(), 3));
    for (auto& q : v.quads) {
      const int k = *rc::gen::inRange(-100, 101);
      for (auto& w : q) w = static_cast<float>(std::ldexp(static_cast<double>(w), k));
    }
    const int m = *rc::gen::inRange(-50, 51), p = *rc::gen::inRange(-50, 51);
    for (auto& w : v.ray.direction) w = static_cast<float>(std::ldexp(static_cast<double>(w), m));
    if (*rc::gen::arbitrary<bool>())
      for (auto& w : v.ray.origin) w = static_cast<float>(std::ldexp(static_cast<double>(w), p));
    return v;
  });
}

// Subnormals: a vector with some of its words replaced by subnormal bit patterns.
rc::Gen<qv::Vector> gen_subnormal() {
  return rc::gen::exec([] {
    qv::Vector v = *rc::gen::oneOf(gen_int_vector(2), gen_family_vector(finite_ray_kinds(), 2));
    auto sub = [] {
      const auto m = *rc::gen::inRange<std::uint32_t>(1, 0x800000u);
      return core::from_bits((*rc::gen::arbitrary<bool>() ? 0x80000000u : 0u) | m);
    };
    const auto mask = *rc::gen::arbitrary<std::uint64_t>();
    std::size_t bit = 0;
    auto maybe = [&](float& w) {
      const std::size_t k = bit++;
      if ((mask >> (k % 64)) & (mask >> ((k * 7 + 3) % 64)) & 1u) w = sub();
    };
    for (auto& w : v.ray.origin) maybe(w);
    for (auto& w : v.ray.direction) maybe(w);
    for (auto& q : v.quads)
      for (auto& w : q) maybe(w);
    return v;
  });
}

rc::Gen<qv::Vector> gen_adversarial() {
  return rc::gen::oneOf(gen_family_vector(all_ray_kinds(), 3), gen_a_near_zero(), gen_disc_near_zero(),
                        gen_roots_near_eps(), gen_cancellation(), gen_exponent_span(), gen_subnormal(),
                        gen_near_cap(), gen_near_tie(), gen_bits_vector(2), gen_int_vector(3));
}

std::string field_report(const char* name, const qo::FieldCheck& f) {
  std::ostringstream s;
  s << name << ": bound " << std::hexfloat << f.bound << " observed " << f.observed << " exact " << f.exact
    << std::defaultfloat << (f.within ? "" : "  <-- VIOLATED") << "\n";
  return s.str();
}

std::string all_fields(const qo::BoundsCheck& c) {
  std::string s;
  for (std::size_t x = 0; x < c.quads.size(); ++x)
    for (std::size_t f = 0; f < qo::kQuadFields; ++f)
      if (c.quads[x][f].defined) s += "  quad " + std::to_string(x) + " " + field_report(qo::field_name(static_cast<qo::Field>(f)), c.quads[x][f]);
  if (c.same_hit) {
    s += "  " + field_report(qo::field_name(qo::Field::kT), c.t);
    for (std::size_t k = 0; k < 3; ++k) s += "  " + field_report(qo::field_name(qo::Field::kPoint), c.point[k]) + "  " + field_report(qo::field_name(qo::Field::kNormal), c.normal[k]);
  }
  return s;
}

}  // namespace

// docs/properties.md, "The hit point lies on the surface within the bound".
QC_PROP(Bounds, HitPointOnSurfaceWithinBound, 2000, ()) {
  const qv::Vector v = *rc::gen::oneOf(gen_family_vector(finite_ray_kinds(), 3), gen_family_vector(finite_ray_kinds(), 1),
                                       gen_disc_near_zero(), gen_roots_near_eps(), gen_cancellation(), gen_a_near_zero(),
                                       gen_near_tie(), gen_near_cap(), gen_exponent_span(), gen_subnormal());
  // (a)'s point is on its quadric's surface: Q over (a)'s double point +- 2^-40
  // relative contains 0. The exact path (force_exact: MPFR at 256 bits, the
  // double is the nearest one) is used: the filtered path's doubles are
  // interval midpoints and can be further off than 2^-40 under cancellation
  // (docs/properties.md, "Findings"; the words are correct on both paths).
  qo::Options exact;
  exact.force_exact = true;
  const qo::Reference a = qo::reference(v, qo::Which::kExactKernel, exact);
  RC_PRE(a.defined && a.index >= 0);
  const auto& qa = v.quads[static_cast<std::size_t>(a.index)];
  std::array<double, 3> ra{};
  for (std::size_t k = 0; k < 3; ++k) ra[k] = up(up(std::fabs(a.point[k]) * 0x1p-40) * (1 + 0x1p-39));
  const Iv ea = enclose_q(qa, a.point, ra);
  RC_LOG() << "(a): index " << a.index << " point " << std::hexfloat << a.point[0] << " " << a.point[1] << " "
           << a.point[2] << " Q encl [" << ea.lo << ", " << ea.hi << "]" << std::defaultfloat << "\n";
  RC_CLASSIFY(!finite(ea), "(a)'s enclosure not finite");
  if (finite(ea)) RC_ASSERT(contains_zero(ea));

  const auto method = *rc::gen::element(qo::BoundMethod::kEnclosure, qo::BoundMethod::kRunning);
  RC_TAG(qo::method_name(method));
  int boxes = 0, not_same = 0, unbounded = 0;
  double widest = 0;  // max over the boxes of bound.point[k] / |p_k|
  for (const auto& preset : core::kPresets) {
    core::Trace tr;
    core::evaluate(v.input(), preset.profile, &tr);
    const qo::VectorBounds b = qo::bound(v, tr, preset.profile, method);
    RC_ASSERT(b.defined);
    const qo::BoundsCheck c = qo::check(v, tr, preset.profile, b);
    // The bound's point is about (a)'s hit: only when the kernel's hit is (a)'s.
    if (!c.same_hit) {
      ++not_same;
      continue;
    }
    std::array<double, 3> p{}, r{};
    for (std::size_t k = 0; k < 3; ++k) p[k] = tr.point[k], r[k] = b.point[k];
    RC_LOG() << preset.name << ": kernel point " << hex(tr.point[0]) << " " << hex(tr.point[1]) << " "
             << hex(tr.point[2]) << " bound " << std::hexfloat << r[0] << " " << r[1] << " " << r[2]
             << std::defaultfloat << "\n";
    // (i) the exact point is in the box (exact comparison by check()).
    for (std::size_t k = 0; k < 3; ++k) {
      RC_ASSERT(c.point[k].defined);
      if (!c.point[k].within) RC_FAIL(std::string(preset.name) + std::string(": point outside its bound\n") + all_fields(c));
    }
    bool fin = true;
    for (std::size_t k = 0; k < 3; ++k) fin = fin && std::isfinite(p[k]) && std::isfinite(r[k]);
    if (!fin) {
      ++unbounded;
      continue;
    }
    // (ii) the surface passes through the box, checked independently of the oracle.
    const Iv e = enclose_q(v.quads[static_cast<std::size_t>(tr.index)], p, r);
    if (!finite(e)) {
      ++unbounded;
      continue;
    }
    ++boxes;
    for (std::size_t k = 0; k < 3; ++k)
      if (p[k] != 0) widest = std::max(widest, r[k] / std::fabs(p[k]));
    if (!contains_zero(e)) {
      std::ostringstream s;
      s << std::string(preset.name) << ": Q over the box [" << std::hexfloat << e.lo << ", " << e.hi << "] excludes 0\n"
        << all_fields(c);
      RC_FAIL(s.str());
    }
  }
  RC_TAG(std::string("profiles: checked ") + std::to_string(boxes) + ", flipped hit " + std::to_string(not_same) +
         ", no finite box " + std::to_string(unbounded));
  RC_TAG(boxes == 0 ? "box n/a" : widest <= 0x1p-20 ? "widest box <= 2^-20 relative"
                                : widest <= 0x1p-10 ? "widest box <= 2^-10 relative" : "widest box > 2^-10 relative");
}

// docs/properties.md, "The error never exceeds the bound; flips only where at risk".
QC_PROP(Bounds, ErrorWithinBoundFlipsOnlyAtRisk, 3000, ()) {
  const qv::Vector v = *gen_adversarial();
  const auto method = *rc::gen::element(qo::BoundMethod::kEnclosure, qo::BoundMethod::kRunning);
  RC_TAG(qo::method_name(method));
  bool any_flip = false, any_risk = false, any_defined = false;
  for (const auto& preset : core::kPresets) {
    core::Trace tr;
    const core::Output out = core::evaluate(v.input(), preset.profile, &tr);
    qo::VectorBounds b;
    try {
      b = qo::bound(v, tr, preset.profile, method);
    } catch (const std::exception& ex) {
      RC_FAIL(std::string(preset.name) + std::string(": bound() threw: ") + ex.what());
    }
    qo::Options opt;
    opt.profile = preset.profile;
    const qo::Judgement j = qo::judge(v, qv::core_result(v.id, out), opt);
    RC_ASSERT(j.backend_matches_model);
    RC_ASSERT(j.cls != qo::Class::kUnexplained);
    RC_ASSERT(b.defined == (j.domain == qo::Domain::kOk));
    if (!b.defined) continue;
    any_defined = true;
    any_risk = any_risk || b.any_at_risk();
    RC_LOG() << preset.name << ": " << qo::class_name(j.rounding) << "; " << b.describe() << "; words "
             << words_hex(out.words) << "\n";
    // Soundness: every bound against exact arithmetic.
    const qo::BoundsCheck c = qo::check(v, tr, preset.profile, b);
    if (!c.all_within()) RC_FAIL(std::string(preset.name) + std::string(": BOUND VIOLATED\n") + all_fields(c));
    // Every branch flip of every quadric was at risk.
    RC_ASSERT(j.quads.size() == b.quads.size());
    for (std::size_t x = 0; x < j.quads.size(); ++x) {
      const qo::Class f = j.quads[x].flip;
      if (f == qo::Class::kAgreesExactly) continue;
      any_flip = true;
      if (!qo::quad_flagged(f, b.quads[x]))
        RC_FAIL(std::string(preset.name) + std::string(": quadric ") + std::to_string(x) + " " + qo::class_name(f) +
                " not at risk: " + b.describe());
    }
    // The vector's class.
    if (qo::is_flip(j.rounding)) {
      any_flip = true;
      const bool flagged = qo::flip_flagged(j, b);
      if (!flagged) RC_FAIL(std::string(preset.name) + std::string(": ") + qo::class_name(j.rounding) + " not at risk: " + b.describe());
    }
    // Nothing at risk: the kernel's decisions are (a)'s, so its hit is (a)'s;
    // what differs is rounding, or an overflow on the hit's path (an inf or
    // NaN in the hit point, gradient or |n|^2 takes rounding_only's place).
    if (!b.any_at_risk()) {
      RC_ASSERT(j.rounding == qo::Class::kAgreesExactly || j.rounding == qo::Class::kRoundingOnly ||
                qo::is_overflow(j.rounding));
      RC_ASSERT(tr.index == j.exact_kernel.index);
      RC_ASSERT(tr.index < 0 || c.same_hit);
    }
  }
  RC_CLASSIFY(!any_defined, "outside the domain");
  RC_TAG(any_flip ? "flip" : any_risk ? "at risk, no flip" : any_defined ? "no risk" : "domain");
}

// The surface check is not vacuous: off-surface points are rejected.
TEST(Bounds, SurfaceEnclosureRejectsOffSurfaceBoxes) {
  const qv::Coeffs unit{1, 0, 0, 0, 1, 0, 0, 1, 0, -1};
  EXPECT_TRUE(contains_zero(enclose_q(unit, {1, 0, 0}, {0, 0, 0})));
  EXPECT_FALSE(contains_zero(enclose_q(unit, {1 + 0x1p-23, 0, 0}, {0x1p-24, 0x1p-24, 0x1p-24})));
  EXPECT_TRUE(contains_zero(enclose_q(unit, {1 + 0x1p-23, 0, 0}, {0x1p-23, 0, 0})));
  EXPECT_FALSE(contains_zero(enclose_q(unit, {0.6, 0.8 + 0x1p-20, 0}, {0x1p-24, 0x1p-24, 0x1p-24})));
}
