// quadcheck variants: kernel variants behind the core's interface.
//
// A variant is the listing (core/kernel.hpp) with some of its choices changed
// (docs/variants.md says which and why): how the roots are formed, how the
// normal is normalised, what happens for A < 0 and A == 0, the arithmetic's
// precision, and whether the terms that do not depend on the ray's direction
// are computed once per image. It runs the core's own templates
// (core::quadratic's parts, core::discriminant, core::roots,
// core::nearest_step, core::hit_path_with, core::newton_step) on an `Ops`
// policy (ops.hpp): floats under a profile, doubles, or either while counting
// operators. Only the changed steps are spelled here; every decision is an
// Ops hook, as in the core.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <type_traits>
#include <string_view>
#include <vector>

#include "quadcheck/core/kernel.hpp"
#include "quadcheck/variants/ops.hpp"

namespace quadcheck::variants {

enum class RootForm : std::uint8_t {
  kListing,  // t0 = (-B - ds) / 2A, t1 = (-B + ds) / 2A
  kStable,   // u = -B - sign(B) ds (no cancellation); one root u / 2A, the other 2C / u
};
enum class Normalise : std::uint8_t {
  kFast,              // calcInvSqRoot: the bit trick and one Newton step
  kNewton2,           // the same with a second Newton step
  kCorrectlyRounded,  // 1/sqrt(|n|^2) correctly rounded in the arithmetic's precision
};
enum class Precision : std::uint8_t { kFloat, kDouble };

struct Spec {
  RootForm roots = RootForm::kListing;
  Normalise normalise = Normalise::kFast;
  bool far_root_fixed = false;  // the nearer root beyond eps whatever the sign of A
  bool planes = false;          // A == 0: the linear hit t = -C/B (B != 0) instead of a skip
  Precision precision = Precision::kFloat;
  bool hoist = false;           // C and the half gradient at the origin once per image; B = 2 (g . d)
  friend bool operator==(const Spec&, const Spec&) = default;
};

struct Variant {
  std::string_view name;
  std::string_view what;
  Spec spec;
};

// Every variant; the first is the listing.
inline std::span<const Variant> variants() {
  static const Variant v[] = {
      {"listing", "the HLS kernel as it is", {}},
      {"stable-roots", "roots without cancellation: u = -B - sign(B) sqrt(disc), t = u/2A and 2C/u",
       {RootForm::kStable}},
      {"cr-rsqrt", "a correctly rounded 1/sqrt for the normal", {RootForm::kListing, Normalise::kCorrectlyRounded}},
      {"newton2", "the fast inverse sqrt with a second Newton step", {RootForm::kListing, Normalise::kNewton2}},
      {"far-root", "the nearer root beyond eps for A < 0 too (roots ordered by value)",
       {RootForm::kListing, Normalise::kFast, true}},
      {"planes", "A == 0 handled: the linear hit t = -C/B", {RootForm::kListing, Normalise::kFast, false, true}},
      {"double", "the listing in double arithmetic, words rounded to float",
       {RootForm::kListing, Normalise::kCorrectlyRounded, false, false, Precision::kDouble}},
      {"hoist", "C and the half gradient at the origin once per image; per ray A and B = 2 (g . d)",
       {RootForm::kListing, Normalise::kFast, false, false, Precision::kFloat, true}},
      {"fixed", "stable roots, far root, planes and a correctly rounded 1/sqrt, in float",
       {RootForm::kStable, Normalise::kCorrectlyRounded, true, true}},
      {"fixed-double", "the fixed algorithm in double",
       {RootForm::kStable, Normalise::kCorrectlyRounded, true, true, Precision::kDouble}},
  };
  return v;
}

inline const Variant* find_variant(std::string_view name) {
  for (const Variant& v : variants())
    if (v.name == name) return &v;
  return nullptr;
}

// ---- Per image: what does not depend on the ray's direction -------------------

template <typename V>
struct Hoisted {
  V C;                    // the listing's C (core::quadratic_c): bit for bit the per-ray one
  std::array<V, 3> grad;  // half the gradient at the origin (core::half_gradient)
};

template <typename Ops, typename W>
inline Hoisted<typename Ops::Value> hoist_quadric(const W* q, const std::array<W, 3>& origin) {
  using V = typename Ops::Value;
  const std::array<V, 3> p{Ops::load(origin[0]), Ops::load(origin[1]), Ops::load(origin[2])};
  return {core::quadratic_c<Ops>(core::load_quadric<Ops>(q), p), core::half_gradient<Ops>(q, p)};
}

// A, B and C for one quadric: the listing's core::quadratic, or, hoisted,
// A (core::quadratic_a) with B = 2 * ((g0*dx + g1*dy) + g2*dz) and C from `h`.
template <typename Ops, typename W>
inline core::Quadratic<typename Ops::Value> variant_quadratic(const W* q, const core::BasicRay<W>& ray,
                                                              const Hoisted<typename Ops::Value>* h) {
  using V = typename Ops::Value;
  if (!h) return core::quadratic<Ops>(q, ray);
  const std::array<V, 3> d{Ops::load(ray.direction[0]), Ops::load(ray.direction[1]),
                           Ops::load(ray.direction[2])};
  const V gd = Ops::add(Ops::add(Ops::mul(h->grad[0], d[0]), Ops::mul(h->grad[1], d[1])), Ops::mul(h->grad[2], d[2]));
  return {core::quadratic_a<Ops>(core::load_quadric<Ops>(q), d), Ops::mul(Ops::constant(2.0F), gd), h->C};
}

// The roots without cancellation: for B < 0, u = -B + ds, t1 = u / 2A and
// t0 = 2C / u; otherwise u = -B - ds, t0 = u / 2A and t1 = 2C / u (the same
// values as the listing's t0 and t1 in exact arithmetic: t0 t1 = C/A).
template <typename Ops>
inline core::Roots<typename Ops::Value> stable_roots(const core::Quadratic<typename Ops::Value>& abc,
                                                     const typename Ops::Value& ds) {
  using V = typename Ops::Value;
  const V two = Ops::from_int(2);
  const V minus_b = Ops::neg(abc.B);
  const auto b_neg = Ops::lt(abc.B, Ops::from_int(0));
  const V u = Ops::choose(b_neg, [&] { return Ops::add(minus_b, ds); }, [&] { return Ops::sub(minus_b, ds); });
  const V by_a = Ops::div(u, Ops::mul(two, abc.A));
  const V by_u = Ops::div(Ops::mul(two, abc.C), u);
  return {Ops::choose(b_neg, [&] { return by_u; }, [&] { return by_a; }),
          Ops::choose(b_neg, [&] { return by_a; }, [&] { return by_u; })};
}

// What the first loop leaves in t_finals[x] for one quadric under `s`.
// With s == Spec{} (and no h) these are the listing's operations and
// decisions, in its order (tests/variants proves it bit for bit).
template <typename Ops, typename W>
inline typename Ops::Value candidate(const W* q, const core::BasicRay<W>& ray, const Spec& s, core::EpsCompare eps,
                                     const Hoisted<typename Ops::Value>* h) {
  using V = typename Ops::Value;
  const core::Quadratic<V> abc = variant_quadratic<Ops>(q, ray, h);
  const V zero = Ops::constant(0.0F);
  return Ops::choose(Ops::eq(abc.A, Ops::from_int(0)), [&]() -> V {
    if (!s.planes) return zero;  // `if (A == 0) continue;`
    // B t + C = 0: t = -C / B, taken when beyond eps (B == 0: no single point).
    return Ops::choose(Ops::eq(abc.B, Ops::from_int(0)), [&] { return zero; }, [&] {
      const V t = Ops::div(Ops::neg(abc.C), abc.B);
      return Ops::choose(core::above_epsilon<Ops>(t, eps), [&] { return t; }, [&] { return zero; });
    });
  }, [&]() -> V {
    const V disc = core::discriminant<Ops>(abc);
    return Ops::choose(Ops::lt(disc, Ops::from_int(0)), [&] { return zero; }, [&] {
      const V ds = Ops::sqrt(disc);
      const core::Roots<V> r = s.roots == RootForm::kStable ? stable_roots<Ops>(abc, ds) : core::roots<Ops>(abc, ds);
      // The listing takes t0 as the nearer root and t1 as the farther: true
      // for A > 0 only. Fixed: ordered by value (a NaN keeps the listing's order).
      V lo = r.t0, hi = r.t1;
      if (s.far_root_fixed) {
        const auto swap = Ops::lt(r.t1, r.t0);
        lo = Ops::choose(swap, [&] { return r.t1; }, [&] { return r.t0; });
        hi = Ops::choose(swap, [&] { return r.t0; }, [&] { return r.t1; });
      }
      return Ops::choose(core::below_epsilon<Ops>(hi, eps), [&] { return zero; }, [&] {
        return Ops::choose(core::above_epsilon<Ops>(lo, eps), [&] { return lo; }, [&] { return hi; });
      });
    });
  });
}

// candidate() on its own (no call-level hoisting given): with s.hoist, what
// hoist_quadric() precomputes for the call is computed here first.
template <typename Ops, typename W>
inline typename Ops::Value candidate_alone(const W* q, const core::BasicRay<W>& ray, const Spec& s,
                                           core::EpsCompare eps) {
  std::optional<Hoisted<typename Ops::Value>> h;
  if (s.hoist) h = hoist_quadric<Ops>(q, ray.origin);
  return candidate<Ops>(q, ray, s, eps, h ? &*h : nullptr);
}

// The normalisation of the hit's half gradient under `s`.
template <typename Ops>
inline core::BasicInvSqrtTrace<typename Ops::Value> normalise(const typename Ops::Value& n2, const Spec& s,
                                                               const core::Profile& prof) {
  using V = typename Ops::Value;
  if (s.normalise == Normalise::kCorrectlyRounded) {
    const V r = Ops::rsqrt(n2);
    return {r, r};
  }
  if constexpr (!std::is_same_v<V, double>) {  // floats, and the solver's float terms
    core::BasicInvSqrtTrace<V> t = core::inv_sqrt_traced<Ops>(n2, prof.read, prof.beyond);
    if (s.normalise == Normalise::kNewton2) t.result = core::newton_step<Ops>(core::half_of<Ops>(n2), t.result);
    return t;
  } else {
    // The bit trick is defined on a float's encoding; a double variant
    // normalises correctly rounded only (variants() never asks otherwise).
    const V r = Ops::rsqrt(n2);
    return {r, r};
  }
}

// The hit, once the scan has chosen quadric `q` at `t`.
template <typename Ops, typename W>
inline core::BasicHitPath<typename Ops::Value> hit(const W* q, const core::BasicRay<W>& ray,
                                                    const typename Ops::Value& t, const Spec& s,
                                                    const core::Profile& prof) {
  using V = typename Ops::Value;
  return core::hit_path_with<Ops>(q, ray, t, [&](const V& n2) { return normalise<Ops>(n2, s, prof); });
}

// One kernel call on `Ops`, as core::evaluate_with does it: statuses, the
// fused loops (core::nearest_step), the hit, the 8 words. `hoisted`, when
// given, holds hoist_quadric() of each quadric for this call's origin.
template <typename Ops>
inline core::Output evaluate_on(const core::KernelInput& in, const Spec& s, const core::Profile& prof,
                                const Hoisted<typename Ops::Value>* hoisted = nullptr) {
  using namespace core::layout;
  using V = typename Ops::Value;
  core::Output out{in.out_init, core::Status::kOk};
  if (in.num_quads > static_cast<std::int32_t>(kMaxQuads)) {
    out.status = core::Status::kCountTooLarge;
    return out;
  }
  const std::size_t n = in.num_quads > 0 ? static_cast<std::size_t>(in.num_quads) : 0;
  if (in.coeffs.size() < n * kCoeffsPerQuad) {
    out.status = core::Status::kCoeffsMissing;
    return out;
  }
  if (in.num_quads < 0) out.status = core::Status::kCountNegative;
  // The loop on the host's NaN encoding, as core::evaluate_with runs it
  // without a trace: a NaN candidate is never selected.
  using Loop = typename Ops::ValueOnly;
  core::BasicNearest<V, int> best{-1, Loop::constant(core::kInitialTFinal)};
  for (std::size_t x = 0; x < n; ++x) {
    const V tx = candidate<Loop>(in.coeffs.data() + x * kCoeffsPerQuad, in.ray, s, prof.eps,
                                 hoisted ? hoisted + x : nullptr);
    core::nearest_step<Loop>(best, tx, static_cast<int>(x));
  }
  if (best.index >= 0) {
    const float* q = in.coeffs.data() + static_cast<std::size_t>(best.index) * kCoeffsPerQuad;
    const core::BasicHitPath<V> h = hit<Ops>(q, in.ray, best.t, s, prof);
    out.words[kOutT] = Ops::word(best.t);
    for (std::size_t k = 0; k < 3; ++k) {
      out.words[kOutPoint + k] = Ops::word(h.point[k]);
      out.words[kOutNormal + k] = Ops::word(h.normal[k]);
    }
    out.words[kOutIndex] = Ops::index_word(best.index);
  } else {
    out.words[kOutT] = -1.0F;  // buff[0] = -1
  }
  return out;
}

// Calls f.template operator()<Ops>() with the variant's value arithmetic:
// the profile's float policy (subnormals, NaN encoding), or DoubleOps.
template <typename F>
decltype(auto) with_ops(const Spec& s, const core::Profile& prof, F&& f) {
  if (s.precision == Precision::kDouble) return f.template operator()<DoubleOps>();
  return core::with_arith(prof, [&]<typename A>() { return f.template operator()<FloatOps<A>>(); });
}

// A scene as many rays see it: the quadrics and the origin that every call
// of an image shares (what the hoisting variant computes once).
template <typename Ops>
inline std::vector<Hoisted<typename Ops::Value>> hoist_scene(std::span<const float> coeffs, std::size_t n,
                                                             const std::array<float, 3>& origin) {
  std::vector<Hoisted<typename Ops::Value>> h;
  h.reserve(n);
  for (std::size_t x = 0; x < n && (x + 1) * core::layout::kCoeffsPerQuad <= coeffs.size(); ++x)
    h.push_back(hoist_quadric<Ops>(coeffs.data() + x * core::layout::kCoeffsPerQuad, origin));
  return h;
}

// Whether two calls share their quadrics, count and origin, bit for bit.
inline bool same_scene(const core::KernelInput& a, const core::KernelInput& b) {
  if (a.num_quads != b.num_quads || a.coeffs.size() != b.coeffs.size()) return false;
  for (std::size_t k = 0; k < 3; ++k)
    if (!core::same_bits(a.ray.origin[k], b.ray.origin[k])) return false;
  for (std::size_t k = 0; k < a.coeffs.size(); ++k)
    if (!core::same_bits(a.coeffs[k], b.coeffs[k])) return false;
  return true;
}

// Evaluates calls that may share scenes: runs of consecutive calls with the
// same quadrics, count and origin (bitwise) share one hoist_scene() when the
// variant hoists. `out` gets one Output per input.
template <typename Ops>
inline void evaluate_many_on(std::span<const core::KernelInput> in, const Spec& s, const core::Profile& prof,
                             std::span<core::Output> out) {
  using V = typename Ops::Value;
  std::vector<Hoisted<V>> h;
  for (std::size_t i = 0; i < in.size(); ++i) {
    if (!s.hoist) {
      out[i] = evaluate_on<Ops>(in[i], s, prof);
      continue;
    }
    if (i == 0 || !same_scene(in[i], in[i - 1])) {
      const std::size_t n = in[i].num_quads > 0 ? static_cast<std::size_t>(in[i].num_quads) : 0;
      h = hoist_scene<typename Ops::ValueOnly>(in[i].coeffs, std::min<std::size_t>(n, core::layout::kMaxQuads),
                                               in[i].ray.origin);
    }
    out[i] = evaluate_on<Ops>(in[i], s, prof, h.empty() ? nullptr : h.data());
  }
}

inline core::Output evaluate(const core::KernelInput& in, const Spec& s, const core::Profile& prof = {}) {
  return with_ops(s, prof, [&]<typename Ops>() {
    if (!s.hoist) return evaluate_on<Ops>(in, s, prof);
    const std::size_t n = in.num_quads > 0 ? static_cast<std::size_t>(in.num_quads) : 0;
    const auto h = hoist_scene<typename Ops::ValueOnly>(in.coeffs, std::min<std::size_t>(n, core::layout::kMaxQuads),
                                                         in.ray.origin);
    return evaluate_on<Ops>(in, s, prof, h.empty() ? nullptr : h.data());
  });
}

inline void evaluate_many(std::span<const core::KernelInput> in, const Spec& s, const core::Profile& prof,
                          std::span<core::Output> out) {
  with_ops(s, prof, [&]<typename Ops>() { evaluate_many_on<Ops>(in, s, prof, out); });
}

}  // namespace quadcheck::variants
