// quadcheck core: the model of dma_master_test, bit for bit.
//
// Each statement below mirrors one of the listing's, in its order and types.
// C evaluates `x * y * z` as (x * y) * z and `p + q + r` as (p + q) + r; the
// integer constants 2 and 4 are converted to float before multiplying; the
// double literal 0.0008 widens the float it is compared with.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "quadcheck/core/arith.hpp"
#include "quadcheck/core/float_bits.hpp"
#include "quadcheck/core/guards.hpp"
#include "quadcheck/core/invsqrt.hpp"
#include "quadcheck/core/layout.hpp"
#include "quadcheck/core/profile.hpp"

namespace quadcheck::core {

// ---- Inputs and outputs --------------------------------------------------

using Words8 = std::array<float, layout::kOutWords>;

// A ray of buffer words; W is float for the model, a symbolic word for the
// solver (solver/), which runs the templates below on its own values.
template <typename W>
struct BasicRay {
  std::array<W, 3> origin{};
  std::array<W, 3> direction{};
};
using Ray = BasicRay<float>;

struct KernelInput {
  Words8 out_init{};             // output words before the call (the kernel keeps 1-7 on a miss)
  Ray ray{};
  std::int32_t num_quads = 0;    // the kernel's `int num_quads`
  std::span<const float> coeffs; // 10 per quadric, quadric-major
};

enum class Status : std::uint8_t {
  kOk,
  // num_quads < 0: defined in C (both loops run zero times), so the model
  // returns that miss, but no caller of the kernel means it.
  kCountNegative,
  // num_quads > 50: the loops would index past buff and t_finals (undefined
  // behaviour). Nothing is computed; words are out_init.
  kCountTooLarge,
  // Fewer than 10 * num_quads coefficients given: a caller error; nothing is
  // computed or read.
  kCoeffsMissing,
  // Never produced by the model: a backend that could not run the vector
  // (the board driver, hw/pynq/run_board.py). The words are the vector's
  // out_init, not a measurement; a gate fails such a result.
  kBoardTimeout,  // the IP did not finish within the driver's timeout
  kBoardNotIdle,  // the IP was not idle when the vector was to start
};

constexpr const char* status_name(Status s) {
  switch (s) {
    case Status::kOk: return "ok";
    case Status::kCountNegative: return "num_quads_negative";
    case Status::kCountTooLarge: return "num_quads_above_50";
    case Status::kCoeffsMissing: return "coefficients_missing";
    case Status::kBoardTimeout: return "board_timeout";
    case Status::kBoardNotIdle: return "board_not_idle";
  }
  return "?";
}

struct Output {
  Words8 words{};
  Status status = Status::kOk;

  bool hit() const { return is_hit(words); }
};

// ---- Trace ---------------------------------------------------------------

// What happened to one quadric in the first loop.
enum class Branch : std::uint8_t {
  kAZero,        // A == 0: skipped, t_finals[x] stays 0
  kDiscNegative, // disc < 0: skipped
  kBehind,       // t1 < 0.0008: skipped
  kNearRoot,     // t0 > 0.0008: t_finals[x] = t0
  kFarRoot,      // otherwise: t_finals[x] = t1 (t0 <= 0.0008 or t0 NaN)
};

constexpr const char* branch_name(Branch b) {
  switch (b) {
    case Branch::kAZero: return "a_zero";
    case Branch::kDiscNegative: return "disc_negative";
    case Branch::kBehind: return "behind";
    case Branch::kNearRoot: return "near_root";
    case Branch::kFarRoot: return "far_root";
  }
  return "?";
}
inline constexpr std::size_t kBranchCount = 5;

template <typename V, typename Br = Branch>
struct BasicQuadTrace {
  V A, B, C, disc, ds, t0, t1;
  V t_final;  // what the first loop left in t_finals[x]
  Br branch;
};
using QuadTrace = BasicQuadTrace<float>;

struct Trace {
  std::array<QuadTrace, layout::kMaxQuads> quads;
  std::int32_t evaluated = 0;   // quadrics the first loop ran over
  std::int32_t index = -1;      // success_index
  float t_final = 0;
  std::array<float, 3> point{};   // pox, poy, poz
  std::array<float, 3> gradient{};// n_x, n_y, n_z (half the gradient)
  float norm2 = 0;              // n_x^2 + n_y^2 + n_z^2
  InvSqrtTrace mod{};
};

// ---- The epsilon and the initial nearest t ---------------------------------

inline constexpr double kEpsilon = 0.0008;               // a double literal in the listing
inline constexpr float kEpsilonAsFloat = static_cast<float>(kEpsilon);
inline constexpr float kInitialTFinal = static_cast<float>(1000000.1);  // `float t_final = 1000000.1;`

template <typename A, typename V>
inline auto below_epsilon(const V& t, EpsCompare eps) {  // `t < 0.0008`
  if (eps == EpsCompare::kFloat) return A::lt(t, A::constant(kEpsilonAsFloat));
  return A::lt_double(t, kEpsilon);
}
template <typename A, typename V>
inline auto above_epsilon(const V& t, EpsCompare eps) {  // `t > 0.0008`
  if (eps == EpsCompare::kFloat) return A::gt(t, A::constant(kEpsilonAsFloat));
  return A::gt_double(t, kEpsilon);
}

// ---- One quadric: the body of the first loop -------------------------------

// The ten coefficients of one quadric as `Ops` values (a..j, layout order).
template <typename Ops, typename W>
inline auto load_quadric(const W* q) {
  using V = decltype(Ops::load(q[0]));
  std::array<V, layout::kCoeffsPerQuad> k{};
  for (std::size_t n = 0; n < layout::kCoeffsPerQuad; ++n) k[n] = Ops::load(q[n]);
  return k;
}

#include "quadcheck/core/quadratic.inc"  // QuadTerms, RayTerms, quadratic_a, _b, _c, discriminant

// A, B and C of the listing, operation for operation. `Ops` supplies the
// arithmetic: load(W) for a buffer word, constant(float) for a literal of
// the listing, add and mul; its values may be floats (the model), any type
// that carries a float with more (the error bounds replay this very code),
// terms (solver/) or SIMD lanes (core/src/batch.cpp), so the evaluation
// order exists once.
template <typename Ops, typename W>
inline auto quadratic(const W* q, const BasicRay<W>& ray) {
  using V = decltype(Ops::load(ray.origin[0]));
  const std::array<V, 3> p{Ops::load(ray.origin[0]), Ops::load(ray.origin[1]), Ops::load(ray.origin[2])};
  const std::array<V, 3> d{Ops::load(ray.direction[0]), Ops::load(ray.direction[1]),
                           Ops::load(ray.direction[2])};
  const auto k = load_quadric<Ops>(q);
  return Quadratic<V>{quadratic_a<Ops>(k, d), quadratic_b<Ops>(k, ray_terms<Ops>(p, d)), quadratic_c<Ops>(k, p)};
}

// t0 = (-B - ds) / (2*A); t1 = (-B + ds) / (2*A), -B a sign flip.
template <typename V>
struct Roots {
  V t0, t1;
};
template <typename Ops, typename V>
inline Roots<V> roots(const Quadratic<V>& abc, const V& ds) {
  const V two_a = Ops::mul(Ops::from_int(2), abc.A);
  const V minus_b = Ops::neg(abc.B);
  return {Ops::div(Ops::sub(minus_b, ds), two_a), Ops::div(Ops::add(minus_b, ds), two_a)};
}

// The whole body for one quadric, on the values of `Ops` (the model's floats,
// or a symbolic arithmetic's terms): returns what the first loop leaves in
// t_finals[x]. Every decision is an Ops hook: `choose` runs only the branch
// taken for floats (the listing's early exits), and builds both branches and
// an if-then-else for terms. Each branch hands its values to `record`
// (record(branch, abc, disc, ds, t0, t1, t_final) returns t_final), which is
// how the model's trace, and the solver's view of t0 and t1, see them.
template <typename Ops, typename W, typename Record>
inline auto quad_path(const W* q, const BasicRay<W>& ray, EpsCompare eps, Record&& record) {
  const auto abc = quadratic<Ops>(q, ray);
  using V = decltype(abc.A);
  const V Aq = abc.A;
  const V zero = Ops::constant(0.0F);  // t_finals[MAX_QUAD] = { 0.0 }

  return Ops::choose(Ops::eq(Aq, Ops::from_int(0)), [&]() __attribute__((always_inline)) {
    return record(Ops::tag(Branch::kAZero), abc, zero, zero, zero, zero, zero);
  }, [&]() __attribute__((always_inline)) {
    const V disc = discriminant<Ops>(abc);
    return Ops::choose(Ops::lt(disc, Ops::from_int(0)), [&]() __attribute__((always_inline)) {
      return record(Ops::tag(Branch::kDiscNegative), abc, disc, zero, zero, zero, zero);
    }, [&]() __attribute__((always_inline)) {
      const V ds = Ops::sqrt(disc);
      const Roots<V> r = roots<Ops>(abc, ds);
      const V t0 = r.t0, t1 = r.t1;
      return Ops::choose(below_epsilon<Ops>(t1, eps), [&]() __attribute__((always_inline)) {
        return record(Ops::tag(Branch::kBehind), abc, disc, ds, t0, t1, zero);
      }, [&]() __attribute__((always_inline)) {
        return Ops::choose(above_epsilon<Ops>(t0, eps), [&]() __attribute__((always_inline)) {
          return record(Ops::tag(Branch::kNearRoot), abc, disc, ds, t0, t1, t0);
        }, [&]() __attribute__((always_inline)) {
          return record(Ops::tag(Branch::kFarRoot), abc, disc, ds, t0, t1, t1);
        });
      });
    });
  });
}

// Returns t_finals[x]. `q` points at the quadric's ten coefficients.
template <typename A>
inline float quad_candidate(const float* q, const Ray& ray, EpsCompare eps, QuadTrace* tr) {
  return quad_path<A>(q, ray, eps,
                      [tr](Branch br, const Quadratic<float>& abc, float disc, float ds, float t0,
                           float t1, float tf) {
                        if (tr) *tr = QuadTrace{abc.A, abc.B, abc.C, disc, ds, t0, t1, tf, br};
                        return tf;
                      });
}

// ---- The whole call ---------------------------------------------------------

struct Nearest {
  int index = -1;  // success_index
  float t = kInitialTFinal;
};

// The two loops of the listing, fused: the scan visits the same t_finals in
// the same order, strict < so that the first of equal t wins, 0 meaning "no hit".
template <typename V, typename I>
struct BasicNearest {
  I index;  // success_index
  V t;      // t_final
};

// One step of the second loop: `if (t_finals[x] < t_final && t_finals[x] != 0)`.
template <typename Ops, typename V, typename I>
inline void nearest_step(BasicNearest<V, I>& best, const V& tx, int x) {
  const auto take = Ops::both(Ops::lt(tx, best.t), Ops::ne(tx, Ops::from_int(0)));
  Ops::assign_if(take, best.t, tx);
  Ops::assign_if(take, best.index, Ops::index(x));
}

template <typename A>
inline Nearest nearest(const KernelInput& in, std::size_t n, EpsCompare eps, Trace* trace) {
  BasicNearest<float, int> best{-1, kInitialTFinal};
  for (std::size_t x = 0; x < n; ++x) {
    const float tx = quad_candidate<A>(in.coeffs.data() + x * layout::kCoeffsPerQuad, in.ray, eps,
                                       trace ? &trace->quads[x] : nullptr);
    nearest_step<A>(best, tx, static_cast<int>(x));
  }
  return Nearest{best.index, best.t};
}

// The hit: point, half gradient, its squared norm, calcInvSqRoot and the
// normal, in the listing's order, for the quadric `q` that won the scan.
template <typename V>
struct BasicHitPath {
  std::array<V, 3> point;     // pox, poy, poz
  std::array<V, 3> gradient;  // n_x, n_y, n_z
  V norm2;
  BasicInvSqrtTrace<V> mod;
  std::array<V, 3> normal;    // n_r * mod
};

// n_r = (buff[m0]*pox + buff[m1]*poy + buff[m2]*poz + buff[m3]), left to right:
// half the gradient of quadric `q` at `p`.
template <typename Ops, typename W, typename V>
inline std::array<V, 3> half_gradient(const W* q, const std::array<V, 3>& p) {
  auto w = [&](std::size_t k) { return Ops::load(q[k]); };
  std::array<V, 3> g{};
  for (std::size_t r = 0; r < 3; ++r) {
    const auto& m = layout::kGradientRows[r];
    g[r] = Ops::add(Ops::add(Ops::add(Ops::mul(w(m[0]), p[0]), Ops::mul(w(m[1]), p[1])), Ops::mul(w(m[2]), p[2])),
                    w(m[3]));
  }
  return g;
}

// The hit with the normalisation `inv_sqrt(norm2)` (returning a
// BasicInvSqrtTrace<V>) supplied: the listing's calcInvSqRoot in hit_path
// below; kernel variants (variants/) pass others.
template <typename Ops, typename W, typename V, typename InvSqrt>
inline BasicHitPath<V> hit_path_with(const W* q, const BasicRay<W>& ray, const V& t_final, InvSqrt&& inv_sqrt) {
  auto o = [&](std::size_t k) { return Ops::load(ray.origin[k]); };
  auto dir = [&](std::size_t k) { return Ops::load(ray.direction[k]); };
  BasicHitPath<V> h{};
  for (std::size_t k = 0; k < 3; ++k) h.point[k] = Ops::add(o(k), Ops::mul(t_final, dir(k)));
  h.gradient = half_gradient<Ops>(q, h.point);
  const auto& g = h.gradient;
  h.norm2 = Ops::add(Ops::add(Ops::mul(g[0], g[0]), Ops::mul(g[1], g[1])), Ops::mul(g[2], g[2]));
  h.mod = inv_sqrt(h.norm2);
  for (std::size_t k = 0; k < 3; ++k) h.normal[k] = Ops::mul(g[k], h.mod.result);
  return h;
}

template <typename Ops, typename W, typename V>
inline BasicHitPath<V> hit_path(const W* q, const BasicRay<W>& ray, const V& t_final,
                                InvSqrtRead read, std::uint32_t beyond) {
  return hit_path_with<Ops>(q, ray, t_final,
                            [&](const V& n2) { return inv_sqrt_traced<Ops>(n2, read, beyond); });
}

template <typename A>
inline Output evaluate_with(const KernelInput& in, const Profile& prof, Trace* trace) {
  using namespace layout;
  Output out{in.out_init, Status::kOk};
  if (in.num_quads > static_cast<std::int32_t>(kMaxQuads)) {
    out.status = Status::kCountTooLarge;
    return out;
  }
  const std::size_t n = in.num_quads > 0 ? static_cast<std::size_t>(in.num_quads) : 0;
  if (in.coeffs.size() < n * kCoeffsPerQuad) {
    out.status = Status::kCoeffsMissing;
    return out;
  }
  if (in.num_quads < 0) out.status = Status::kCountNegative;

  // Without a trace, NaN encodings in the loop are unobservable: a NaN
  // t_finals[x] is never selected, and no decision depends on a NaN's bits.
  const Nearest best = trace ? nearest<A>(in, n, prof.eps, trace)
                             : nearest<typename A::ValueOnly>(in, n, prof.eps, nullptr);
  const int success_index = best.index;
  const float t_final = best.t;
  if (trace) {
    trace->evaluated = static_cast<std::int32_t>(n);
    trace->index = success_index;
    trace->t_final = t_final;
  }

  if (success_index >= 0) {
    const float* q = in.coeffs.data() + static_cast<std::size_t>(success_index) * kCoeffsPerQuad;
    const BasicHitPath<float> h = hit_path<A>(q, in.ray, t_final, prof.read, prof.beyond);
    out.words[kOutT] = t_final;
    for (std::size_t k = 0; k < 3; ++k) {
      out.words[kOutPoint + k] = h.point[k];
      out.words[kOutNormal + k] = h.normal[k];
    }
    out.words[kOutIndex] = A::from_int(success_index);
    if (trace) {
      trace->point = h.point;
      trace->gradient = h.gradient;
      trace->norm2 = h.norm2;
      trace->mod = h.mod;
    }
  } else {
    out.words[kOutT] = A::from_int(-1);  // buff[0] = -1; words 1-7 keep their input values
  }
  return out;
}

// Evaluates one kernel call under a profile. `trace`, when given, receives the
// intermediate values. Allocates nothing.
inline Output evaluate(const KernelInput& in, const Profile& prof = {}, Trace* trace = nullptr) {
  return with_arith(prof, [&]<typename A>() { return evaluate_with<A>(in, prof, trace); });
}

// The kernel's own view: a 514-word buffer and num_quads.
using Buffer = std::array<float, layout::kBufferWords>;

inline KernelInput input_from_buffer(const Buffer& buf, std::int32_t num_quads) {
  using namespace layout;
  KernelInput in;
  for (std::size_t k = 0; k < kOutWords; ++k) in.out_init[k] = buf[k];
  for (std::size_t k = 0; k < 3; ++k) {
    in.ray.origin[k] = buf[kRayOrigin + k];
    in.ray.direction[k] = buf[kRayDirection + k];
  }
  in.num_quads = num_quads;
  in.coeffs = std::span<const float>(buf.data() + kQuadBase, kMaxQuads * kCoeffsPerQuad);
  return in;
}

}  // namespace quadcheck::core
