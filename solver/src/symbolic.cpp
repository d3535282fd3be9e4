#include "quadcheck/solver/symbolic.hpp"

#include <optional>
#include <stdexcept>

namespace quadcheck::solver {
namespace {
struct State {
  z3::context* ctx = nullptr;
  bool fold = false;
  std::vector<z3::expr> path;
};
thread_local State g_state;
}  // namespace

Scope::Scope(z3::context& c, bool fold) {
  if (g_state.ctx) throw std::logic_error("solver::Scope: one scope per thread");
  g_state.ctx = &c;
  g_state.fold = fold;
}
Scope::~Scope() {
  g_state.path.clear();
  g_state.ctx = nullptr;
}

z3::context& ctx() {
  if (!g_state.ctx) throw std::logic_error("solver: no Scope on this thread");
  return *g_state.ctx;
}
bool folding() { return g_state.fold; }

z3::sort fp32() { return ctx().fpa_sort<32>(); }
z3::expr bv32(std::uint32_t u) { return ctx().bv_val(static_cast<unsigned>(u), 32); }
z3::expr fold(const z3::expr& e) { return g_state.fold ? e.simplify() : e; }

Sym from_word(const z3::expr& bits) { return Sym{fold(bits.mk_from_ieee_bv(fp32())), bits}; }
Sym from_float(float x) { return from_word(bv32(core::bits(x))); }

z3::expr word(const Sym& x) { return fold(z3::ite(x.f.mk_is_nan(), x.nan, x.f.mk_to_ieee_bv())); }

Sym invsqrt_estimate(const Sym& n, core::InvSqrtRead read, std::uint32_t beyond) {
  // core::invsqrt_estimate_bits on terms: magic - ((F >> 1) | top).
  const z3::expr f = word(n);
  const z3::expr shifted(ctx(), Z3_mk_bvlshr(ctx(), f, bv32(1)));
  const z3::expr top = read == core::InvSqrtRead::kInt32 ? (f & bv32(core::kSignBit))
                                                         : bv32((beyond & 1u) << 31);
  const z3::expr est = fold(bv32(core::kInvSqrtMagic) - (shifted | top));
  return from_word(est);
}

Sym merge(const z3::expr& c, const Sym& a, const Sym& b) {
  return Sym{fold(z3::ite(c, a.f, b.f)), fold(z3::ite(c, a.nan, b.nan))};
}
z3::expr merge(const z3::expr& c, const z3::expr& a, const z3::expr& b) { return fold(z3::ite(c, a, b)); }

namespace detail {
std::vector<z3::expr>& path() { return g_state.path; }
z3::expr path_condition() {
  z3::expr pc = ctx().bool_val(true);
  for (const auto& c : g_state.path) pc = pc && c;
  return fold(pc);
}
z3::expr rne() { return z3::expr(ctx(), Z3_mk_fpa_rne(ctx())); }
}  // namespace detail

namespace {

// The call's shell around one quadric's candidate and the hit: the scan
// (core::nearest_step), the winner's coefficients selected by index, the 8
// words on a hit or a miss. cand(x, out) gives t_finals[x]; hit(q, t) the hit
// path of quadric q (10 words) at t.
template <typename Ops, typename Cand, typename Hit>
SymOutput shell(const SymInput& in, Cand&& cand, Hit&& hit) {
  using namespace core::layout;
  using Scan = typename Ops::ValueOnly;  // as the model's scan without a trace
  SymOutput out{{bv32(0), bv32(0), bv32(0), bv32(0), bv32(0), bv32(0), bv32(0), bv32(0)}, {}, Scan::index(-1),
                Sym{}, ctx().bool_val(false)};
  core::BasicNearest<Sym, z3::expr> best{Scan::index(-1), Scan::constant(core::kInitialTFinal)};
  for (std::size_t x = 0; x < in.quads.size(); ++x) {
    const Sym tx = cand(x, out);
    core::nearest_step<Scan>(best, tx, static_cast<int>(x));
  }
  out.index = best.index;
  out.t_final = best.t;
  out.hit = fold(best.index != Scan::index(-1));

  // The winner's coefficients: buff[success_index * 10 + k] as a selection.
  SymQuad q = in.quads.back();
  for (std::size_t x = in.quads.size() - 1; x-- > 0;)
    for (std::size_t k = 0; k < kCoeffsPerQuad; ++k)
      q[k] = merge(fold(best.index == Scan::index(static_cast<int>(x))), in.quads[x][k], q[k]);
  const core::BasicHitPath<Sym> h = hit(q.data(), best.t);
  const z3::expr index_word =
      word(Sym{fold(z3::expr(ctx(), Z3_mk_fpa_to_fp_signed(ctx(), detail::rne(), best.index, fp32()))), bv32(0)});
  auto pick = [&](const z3::expr& hit_word, const Sym& init) { return fold(z3::ite(out.hit, hit_word, word(init))); };
  out.words[kOutT] = fold(z3::ite(out.hit, word(best.t), bv32(core::bits(-1.0F))));
  for (std::size_t k = 0; k < 3; ++k) {
    out.words[kOutPoint + k] = pick(word(h.point[k]), in.out_init[kOutPoint + k]);
    out.words[kOutNormal + k] = pick(word(h.normal[k]), in.out_init[kOutNormal + k]);
  }
  out.words[kOutIndex] = pick(index_word, in.out_init[kOutIndex]);
  return out;
}

template <typename Ops>
SymOutput evaluate_with(const SymInput& in, const core::Profile& prof) {
  using Scan = typename Ops::ValueOnly;
  auto cand = [&](std::size_t x, SymOutput& out) {
    std::optional<SymQuadTrace> tr;
    const Sym tx = core::quad_path<Scan>(
        in.quads[x].data(), in.ray, prof.eps,
        [&](const z3::expr& br, const core::Quadratic<Sym>& abc, const Sym& disc, const Sym& ds, const Sym& t0,
            const Sym& t1, const Sym& tf) {
          const SymQuadTrace now{abc.A, abc.B, abc.C, disc, ds, t0, t1, tf, br};
          if (!tr) {
            tr = now;
          } else {
            // Leaves are disjoint and cover every input: the first leaf is the default.
            const z3::expr pc = detail::path_condition();
            *tr = SymQuadTrace{merge(pc, now.A, tr->A),       merge(pc, now.B, tr->B),   merge(pc, now.C, tr->C),
                              merge(pc, now.disc, tr->disc), merge(pc, now.ds, tr->ds), merge(pc, now.t0, tr->t0),
                              merge(pc, now.t1, tr->t1),     merge(pc, now.t_final, tr->t_final),
                              merge(pc, now.branch, tr->branch)};
          }
          return tf;
        });
    out.quads.push_back(*tr);
    return tx;
  };
  auto hit = [&](const Sym* q, const Sym& t) { return core::hit_path<Ops>(q, in.ray, t, prof.read, prof.beyond); };
  return shell<Ops>(in, cand, hit);
}

template <typename Ops>
SymOutput evaluate_variant_with(const SymInput& in, const variants::Spec& spec, const core::Profile& prof) {
  using Scan = typename Ops::ValueOnly;
  std::vector<variants::Hoisted<Sym>> hoisted;
  if (spec.hoist)
    for (const SymQuad& q : in.quads) hoisted.push_back(variants::hoist_quadric<Scan>(q.data(), in.ray.origin));
  auto cand = [&](std::size_t x, SymOutput&) {
    return variants::candidate<Scan>(in.quads[x].data(), in.ray, spec, prof.eps, spec.hoist ? &hoisted[x] : nullptr);
  };
  auto hit = [&](const Sym* q, const Sym& t) { return variants::hit<Ops>(q, in.ray, t, spec, prof); };
  return shell<Ops>(in, cand, hit);
}

}  // namespace

SymOutput evaluate(const SymInput& in, const core::Profile& prof) {
  if (in.quads.empty() || in.quads.size() > core::layout::kMaxQuads)
    throw std::invalid_argument("solver::evaluate: 1 to 50 quadrics");
  return with_sym_ops(prof, [&]<typename Ops>() { return evaluate_with<Ops>(in, prof); });
}

SymOutput evaluate_variant(const SymInput& in, const variants::Spec& spec, const core::Profile& prof,
                           const EpsMutant* mutant) {
  if (in.quads.empty() || in.quads.size() > core::layout::kMaxQuads)
    throw std::invalid_argument("solver::evaluate_variant: 1 to 50 quadrics");
  if (spec.precision != variants::Precision::kFloat)
    throw std::invalid_argument("solver: a double-precision variant has no symbolic form (binary32 terms only)");
  if (mutant && (!(spec == variants::Spec{}) || prof.eps != core::EpsCompare::kDouble))
    throw std::invalid_argument("solver: a mutant is the listing (no variant) under a profile with eps=double");
  return with_sym_ops(prof, [&]<typename Base>() {
    using Ops = typename VariantOpsOf<Base>::type;
    if (!mutant) return evaluate_variant_with<Ops>(in, spec, prof);
    MutantScope scope(mutant);
    return evaluate_variant_with<MutantOps<Ops>>(in, spec, prof);
  });
}

z3::expr compare_double(const Sym& t, Cmp op, double c) {
  const z3::expr x(ctx(), Z3_mk_fpa_to_fp_float(ctx(), detail::rne(), t.f, ctx().fpa_sort<64>()));
  const z3::expr k = ctx().fpa_val(c);
  switch (op) {
    case Cmp::kLt: return fold(x < k);
    case Cmp::kLe: return fold(x <= k);
    case Cmp::kGt: return fold(x > k);
    case Cmp::kGe: return fold(x >= k);
    case Cmp::kNe: return fold(!z3::fp_eq(x, k));
  }
  throw std::logic_error("solver: compare");
}

}  // namespace quadcheck::solver
