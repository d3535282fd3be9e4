// Order variants and the model with one of them in place (order.hpp).
#include "quadcheck/gate/order.hpp"

#include <cmath>
#include <stdexcept>

namespace quadcheck::gate {

namespace {

using core::bits;
using vectors::Vector;

// ---- The variants' arithmetics (for core::quadratic) -------------------------------

struct Fused {
  float v, fa, fb;
  bool product;
};
struct FusedOps {
  static Fused load(float x) { return {x, 0, 0, false}; }
  static Fused constant(float c) { return {c, 0, 0, false}; }
  static Fused mul(const Fused& a, const Fused& b) { return {a.v * b.v, a.v, b.v, true}; }
  static Fused add(const Fused& a, const Fused& b) {
    if (b.product) return {std::fmaf(b.fa, b.fb, a.v), 0, 0, false};
    if (a.product) return {std::fmaf(a.fa, a.fb, b.v), 0, 0, false};
    return {a.v + b.v, 0, 0, false};
  }
};

struct Terms {
  float v;
  std::vector<float> terms;  // the summands of the top-level sum, left to right
};
struct TermOps {
  static Terms load(float x) { return {x, {x}}; }
  static Terms constant(float c) { return {c, {c}}; }
  static Terms mul(const Terms& a, const Terms& b) { return {a.v * b.v, {a.v * b.v}}; }
  static Terms add(const Terms& a, const Terms& b) {
    Terms r{a.v + b.v, a.terms};
    r.terms.insert(r.terms.end(), b.terms.begin(), b.terms.end());
    return r;
  }
  static float right_to_left(const Terms& t) {
    float acc = t.terms.back();
    for (std::size_t k = t.terms.size() - 1; k-- > 0;) acc = t.terms[k] + acc;
    return acc;
  }
};

// The int 2 multiplied last: a product chain that starts with the literal 2
// carries the factor and applies it when the chain ends (in a sum).
struct Twice {
  float v;
  bool is_two, pending;
  float resolved() const { return pending ? 2.0F * v : v; }
};
struct TwoLastOps {
  static Twice load(float x) { return {x, false, false}; }
  static Twice constant(float c) { return {c, c == 2.0F, false}; }
  static Twice mul(const Twice& a, const Twice& b) {
    if (a.is_two) return {b.v, false, true};
    return {a.v * b.v, false, a.pending || b.pending};
  }
  static Twice add(const Twice& a, const Twice& b) { return {a.resolved() + b.resolved(), false, false}; }
};

// Counts the add and mul operations of core::quadratic: the ordinal of the
// last operation of A, B and C (each is the last operation of its statement,
// whatever order the compiler evaluates the arguments in).
struct CountOps {
  static inline thread_local int n = 0;
  static int load(float) { return 0; }
  static int constant(float) { return 0; }
  static int mul(int, int) { return ++n; }
  static int add(int, int) { return ++n; }
};

// ---- The model with one operation's result replaced ---------------------------------

// The model's arithmetic (Base) with a counter of the results of add, sub,
// mul, div and sqrt. Phase 0 is the first loop on the one quadric; the scan's
// one `both` starts phase 1, the hit path (core::hit_path). The result with
// ordinal `target` in phase `target_phase` is replaced by `value`.
struct ReplaceState {
  int phase = 0, count = 0;
  int target_phase = -1, target = 0;
  float value = 0, replaced = 0;
  bool done = false;
};
inline thread_local ReplaceState g_replace;

template <typename Base>
struct Replacing : Base {
  using ValueOnly = Replacing;
  static float hook(float r) {
    auto& s = g_replace;
    if (++s.count == s.target && s.phase == s.target_phase) {
      s.replaced = r;
      s.done = true;
      return s.value;
    }
    return r;
  }
  static float add(float a, float b) { return hook(Base::add(a, b)); }
  static float sub(float a, float b) { return hook(Base::sub(a, b)); }
  static float mul(float a, float b) { return hook(Base::mul(a, b)); }
  static float div(float a, float b) { return hook(Base::div(a, b)); }
  static float sqrt(float a) { return hook(Base::sqrt(a)); }
  static bool both(bool a, bool b) {
    g_replace.phase = 1;
    g_replace.count = 0;
    return Base::both(a, b);
  }
};

// Ordinals in the hit path (core::hit_path): point k is mul, add (2k+2);
// gradient row r six operations after the points (12 + 6r); |n|^2 five
// after the gradient (29).
std::pair<int, int> ordinal(const Vector& v, OrderSite site, std::size_t comp) {
  CountOps::n = 0;
  const auto ids = core::quadratic<CountOps>(v.quads[0].data(), v.ray);
  switch (site) {
    case OrderSite::kA: return {0, ids.A};
    case OrderSite::kB: return {0, ids.B};
    case OrderSite::kC: return {0, ids.C};
    case OrderSite::kDisc: return {0, ids.C + 4};  // B*B, 4*A, (4*A)*C, the difference
    case OrderSite::kPoint: return {1, 2 * static_cast<int>(comp) + 2};
    case OrderSite::kGradient: return {1, 12 + 6 * static_cast<int>(comp)};
    case OrderSite::kNorm2: return {1, 29};
  }
  throw std::logic_error("order: unknown site");
}

}  // namespace

std::vector<OrderVariant> order_variants(const Vector& v) {
  std::vector<OrderVariant> out;
  if (v.num_quads != 1 || v.quads.size() != 1) return out;
  core::Trace t{};
  core::evaluate(v.input(), core::Profile{}, &t);
  const core::QuadTrace& q = t.quads[0];
  auto add = [&](std::string name, OrderSite site, std::size_t comp, float model, float value) {
    if (bits(value) != bits(model)) out.push_back({std::move(name), site, comp, model, value});
  };
  const float* c = v.quads[0].data();
  const auto fused = core::quadratic<FusedOps>(c, v.ray);
  const auto terms = core::quadratic<TermOps>(c, v.ray);
  const auto twice = core::quadratic<TwoLastOps>(c, v.ray);
  add("A_fused", OrderSite::kA, 0, q.A, fused.A.v);
  add("B_fused", OrderSite::kB, 0, q.B, fused.B.v);
  add("C_fused", OrderSite::kC, 0, q.C, fused.C.v);
  add("A_reassociated", OrderSite::kA, 0, q.A, TermOps::right_to_left(terms.A));
  add("C_reassociated", OrderSite::kC, 0, q.C, TermOps::right_to_left(terms.C));
  add("A_product", OrderSite::kA, 0, q.A, twice.A.resolved());
  add("C_product", OrderSite::kC, 0, q.C, twice.C.resolved());
  if (q.branch != core::Branch::kAZero) {
    add("disc_fused", OrderSite::kDisc, 0, q.disc, std::fmaf(q.B, q.B, -((4.0F * q.A) * q.C)));
    add("disc_reassociated", OrderSite::kDisc, 0, q.disc, q.B * q.B - 4.0F * (q.A * q.C));
  }
  if (t.index != 0) return out;
  const float* o = v.ray.origin.data();
  const float* d = v.ray.direction.data();
  for (std::size_t k = 0; k < 3; ++k)
    add("point_fused", OrderSite::kPoint, k, t.point[k], std::fmaf(t.t_final, d[k], o[k]));
  const auto& p = t.point;
  for (std::size_t r = 0; r < 3; ++r) {
    const auto& m = core::layout::kGradientRows[r];
    add("gradient_fused", OrderSite::kGradient, r, t.gradient[r],
        std::fmaf(c[m[2]], p[2], std::fmaf(c[m[1]], p[1], c[m[0]] * p[0])) + c[m[3]]);
    add("gradient_reassociated", OrderSite::kGradient, r, t.gradient[r],
        c[m[0]] * p[0] + (c[m[1]] * p[1] + (c[m[2]] * p[2] + c[m[3]])));
  }
  const auto& g = t.gradient;
  add("norm2_fused", OrderSite::kNorm2, 0, t.norm2, std::fmaf(g[2], g[2], std::fmaf(g[1], g[1], g[0] * g[0])));
  add("norm2_reassociated", OrderSite::kNorm2, 0, t.norm2, g[0] * g[0] + (g[1] * g[1] + g[2] * g[2]));
  return out;
}

core::Output evaluate_replacing(const Vector& v, const OrderVariant& variant) {
  if (v.num_quads != 1 || v.quads.size() != 1) throw std::logic_error("order: " + v.id + " has not one quadric");
  const auto [phase, target] = ordinal(v, variant.site, variant.component);
  g_replace = ReplaceState{};
  g_replace.target_phase = phase;
  g_replace.target = target;
  g_replace.value = variant.value;
  const core::Profile intended{};
  const core::Output out = core::with_arith(intended, [&]<typename A>() {
    return core::evaluate_with<Replacing<A>>(v.input(), intended, nullptr);
  });
  if (!g_replace.done || bits(g_replace.replaced) != bits(variant.model))
    throw std::logic_error("order: " + variant.name + " of " + v.id + " did not replace the model's value");
  return out;
}

bool changes_output(const Vector& v, const OrderVariant& variant) {
  const core::Output a = core::evaluate(v.input()), b = evaluate_replacing(v, variant);
  return a.status != b.status || !core::same_words(a.words, b.words);
}

}  // namespace quadcheck::gate
