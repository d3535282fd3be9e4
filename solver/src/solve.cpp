#include "quadcheck/solver/solve.hpp"

#include <chrono>
#include <cmath>
#include <algorithm>
#include <map>
#include <stdexcept>

#include "quadcheck/solver/symbolic.hpp"
#include "quadcheck/solver/version.hpp"

namespace quadcheck::solver {
namespace {

Slot F(float x) { return Slot{x, {}}; }
Slot V(const char* name) { return Slot{std::nullopt, name}; }

}  // namespace

// Rays start on an axis and run along it, so that A is exact and the free
// words are few (docs/solver.md: with all 16 words free, queries take minutes).
const std::vector<Template>& templates() {
  static const std::vector<Template> k{
      {"sphere", "unit sphere about (0,0,0) scaled by j: x^2+y^2+z^2+j; ray (0,0,pz) along +z; free pz, j",
       {F(0), F(0), V("pz"), F(0), F(0), F(1), F(1), F(0), F(0), F(0), F(1), F(0), F(0), F(1), F(0), V("j")}},
      {"sphere-scaled", "s(x^2+y^2+z^2)+j; ray (0,0,pz) along +z; free s (a=e=h), pz, j",
       {F(0), F(0), V("pz"), F(0), F(0), F(1), V("s"), F(0), F(0), F(0), V("s"), F(0), F(0), V("s"), F(0), V("j")}},
      {"cylinder", "x^2+y^2+j about the z axis; ray (px,0.5,0) along +x; free px, j",
       {V("px"), F(0.5F), F(0), F(1), F(0), F(0), F(1), F(0), F(0), F(0), F(1), F(0), F(0), F(0), F(0), V("j")}},
      {"plane-pair", "z^2+2iz+j (two planes z = -i +- sqrt(i^2-j)); ray (0,0,0) along +z; free i, j",
       {F(0), F(0), F(0), F(0), F(0), F(1), F(0), F(0), F(0), F(0), F(0), F(0), F(0), F(1), V("i"), V("j")}},
      {"axis", "hz^2+2iz+j (plane-pair with A = h free); ray (0,0,0) along +z; free h, i, j",
       {F(0), F(0), F(0), F(0), F(0), F(1), F(0), F(0), F(0), F(0), F(0), F(0), F(0), V("h"), V("i"), V("j")}},
      {"general", "every word free: ray px py pz dx dy dz and a..j (slow: see docs/solver.md)",
       {V("px"), V("py"), V("pz"), V("dx"), V("dy"), V("dz"), V("a"), V("b"), V("c"), V("d"), V("e"), V("f"),
        V("g"), V("h"), V("i"), V("j")}},
  };
  return k;
}

const Template* find_template(std::string_view name) {
  for (const auto& t : templates())
    if (t.name == name) return &t;
  return nullptr;
}

std::vector<std::string> free_vars(const Template& t) {
  std::vector<std::string> out;
  for (const auto& s : t.slots)
    if (!s.fixed && std::find(out.begin(), out.end(), s.var) == out.end()) out.push_back(s.var);
  return out;
}

std::string solver_name() {
  unsigned major = 0, minor = 0, build = 0, rev = 0;
  Z3_get_version(&major, &minor, &build, &rev);
  return "z3 " + std::to_string(major) + "." + std::to_string(minor) + "." + std::to_string(build);
}

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// Local queries are small (one sub-expression): a shorter limit, after which
// the whole path decides.
constexpr double kLocalTimeout = 5;

const float kJustUnderInitial = std::nextafter(core::kInitialTFinal, 0.0F);

// The template's variables and the symbolic input built from them.
struct Built {
  std::map<std::string, z3::expr> vars;
  SymInput in;
  z3::expr finite;  // every free word a finite float
};

Built build(const Template& t) {
  Built b{{}, {}, ctx().bool_val(true)};
  std::array<Sym, kTemplateWords> w;
  for (std::size_t k = 0; k < kTemplateWords; ++k) {
    const Slot& s = t.slots[k];
    if (s.fixed) {
      w[k] = from_float(*s.fixed);
      continue;
    }
    auto it = b.vars.find(s.var);
    if (it == b.vars.end()) {
      it = b.vars.emplace(s.var, ctx().bv_const(s.var.c_str(), 32)).first;
      const Sym v = from_word(it->second);
      b.finite = b.finite && !v.f.mk_is_nan() && !v.f.mk_is_inf();
    }
    w[k] = from_word(it->second);
  }
  for (std::size_t k = 0; k < 3; ++k) {
    b.in.ray.origin[k] = w[k];
    b.in.ray.direction[k] = w[3 + k];
  }
  SymQuad q;
  for (std::size_t k = 0; k < core::layout::kCoeffsPerQuad; ++k) q[k] = w[6 + k];
  b.in.quads.push_back(q);
  for (auto& o : b.in.out_init) o = from_float(0.0F);
  return b;
}

vectors::Vector vector_of(const Template& t, const std::map<std::string, std::uint32_t>& val, std::string id) {
  vectors::Vector v;
  v.id = std::move(id);
  v.num_quads = 1;
  std::array<float, kTemplateWords> w{};
  for (std::size_t k = 0; k < kTemplateWords; ++k)
    w[k] = t.slots[k].fixed ? *t.slots[k].fixed : core::from_bits(val.at(t.slots[k].var));
  for (std::size_t k = 0; k < 3; ++k) {
    v.ray.origin[k] = w[k];
    v.ray.direction[k] = w[3 + k];
  }
  vectors::Coeffs c{};
  for (std::size_t k = 0; k < c.size(); ++k) c[k] = w[6 + k];
  v.quads.push_back(c);
  return v;
}

z3::expr words_differ(const SymOutput& a, const SymOutput& b) {
  z3::expr d = ctx().bool_val(false);
  for (std::size_t k = 0; k < a.words.size(); ++k) d = d || (a.words[k] != b.words[k]);
  return d;
}

z3::expr goal_term(const GoalSpec& g, const Built& b) {
  const SymOutput o = evaluate(b.in, g.profile);
  const SymQuadTrace& q = o.quads[0];
  auto br = [&](core::Branch x) { return q.branch == ctx().bv_val(static_cast<unsigned>(x), 8); };
  const z3::expr computed = !br(core::Branch::kAZero) && !br(core::Branch::kDiscNegative);
  switch (g.goal) {
    case Goal::kT0At: return computed && word(q.t0) == bv32(g.value);
    case Goal::kT1At: return computed && word(q.t1) == bv32(g.value);
    case Goal::kDiscZero: return !br(core::Branch::kAZero) && q.disc.f.mk_is_zero();
    case Goal::kTinyAHit: {
      const z3::expr absA(ctx(), Z3_mk_fpa_abs(ctx(), q.A.f));
      return o.hit && !q.A.f.mk_is_zero() && absA < from_float(core::from_bits(g.threshold)).f;
    }
    case Goal::kTUnderInitial: return o.hit && word(o.t_final) == bv32(core::bits(kJustUnderInitial));
    case Goal::kTAtInitial: return word(q.t_final) == bv32(core::bits(core::kInitialTFinal));
    case Goal::kProfileDiff: return words_differ(o, evaluate(b.in, g.other));
  }
  throw std::logic_error("goal");
}

// One satisfiability query with a time limit.
struct Answer {
  Verdict verdict;
  double seconds;
  std::string reason;
  std::map<std::string, std::uint32_t> values;
};

Answer check(const z3::expr& query, const std::map<std::string, z3::expr>& vars, double timeout_s) {
  z3::solver s(ctx());
  z3::params p(ctx());
  p.set("timeout", static_cast<unsigned>(std::max(1.0, timeout_s * 1000.0)));
  s.set(p);
  s.add(query);
  const auto t0 = Clock::now();
  const z3::check_result r = s.check();
  Answer a{Verdict::kUnknown, since(t0), {}, {}};
  if (r == z3::unsat) a.verdict = Verdict::kUnsat;
  if (r == z3::unknown) a.reason = s.reason_unknown();
  if (r == z3::sat) {
    a.verdict = Verdict::kSat;
    const z3::model m = s.get_model();
    for (const auto& [name, e] : vars) {
      std::uint64_t u = 0;
      if (!m.eval(e, true).is_numeral_u64(u)) throw std::logic_error("solver: no value for " + name);
      a.values[name] = static_cast<std::uint32_t>(u);
    }
  }
  return a;
}

}  // namespace

Found solve(const GoalSpec& g, const Template& t, double timeout_s) {
  z3::context c;
  Scope scope(c);
  const auto t0 = Clock::now();
  const Built b = build(t);
  std::string id;
  for (const auto& gi : goals())
    if (gi.goal == g.goal) id = std::string(gi.name) + "-" + std::string(t.name);
  if (g.goal == Goal::kProfileDiff) {
    // First the scan alone (smaller: no hit path): the profiles take
    // different quadrics or t. A vector found is kept if its words differ;
    // otherwise (or unsat: the difference is in the hit) the 8 words decide.
    const SymOutput oa = evaluate(b.in, g.profile), ob = evaluate(b.in, g.other);
    const z3::expr scan = oa.hit != ob.hit || (oa.hit && word(oa.t_final) != word(ob.t_final));
    const Answer a = check(b.finite && scan, b.vars, timeout_s);
    if (a.verdict == Verdict::kSat) {
      vectors::Vector v = vector_of(t, a.values, id);
      if (meets(g, v)) return Found{a.verdict, since(t0), "the scan differs", std::move(v)};
    }
    timeout_s = std::max(1.0, timeout_s - since(t0));
  }
  const z3::expr q = b.finite && goal_term(g, b);
  const Answer a = check(q, b.vars, timeout_s);
  Found f{a.verdict, since(t0), a.reason, std::nullopt};
  if (a.verdict == Verdict::kSat) {
    vectors::Vector v = vector_of(t, a.values, id);
    if (!meets(g, v)) throw std::logic_error("solver: the vector found does not meet the goal on the model");
    f.vector = std::move(v);
  }
  return f;
}

// ---- Equivalence -----------------------------------------------------------------

namespace {

std::string step_line(const std::string& what, const Answer& a) {
  char buf[64];
  std::snprintf(buf, sizeof buf, " (%.2f s)", a.seconds);
  return what + ": " + (a.verdict == Verdict::kUnsat ? "same" : a.verdict == Verdict::kSat ? "differs" : "unknown") +
         buf;
}

// The sub-expressions a profile option changes, over all their inputs: one
// query per option that differs. Each query's variables are free words.
std::vector<std::pair<std::string, z3::expr>> local_queries(const core::Profile& pa, const core::Profile& pb) {
  std::vector<std::pair<std::string, z3::expr>> out;
  const Sym x = from_word(ctx().bv_const("x", 32));
  const Sym y = from_word(ctx().bv_const("y", 32));
  if (pa.eps != pb.eps) {
    out.emplace_back("epsilon compares (t < 0.0008, t > 0.0008) over every t", with_sym_ops(pa, [&]<typename A>() {
      return with_sym_ops(pb, [&]<typename B>() {
        return z3::expr(core::below_epsilon<A>(x, pa.eps) != core::below_epsilon<B>(x, pb.eps) ||
                        core::above_epsilon<A>(x, pa.eps) != core::above_epsilon<B>(x, pb.eps));
      });
    }));
  }
  if (pa.sub != pb.sub || pa.nan != pb.nan) {
    out.emplace_back("float operations (load, + - * /, sqrt) over every pair of words",
                     with_sym_ops(pa, [&]<typename A>() {
                       return with_sym_ops(pb, [&]<typename B>() {
                         return z3::expr(word(A::load(x)) != word(B::load(x)) ||
                                         word(A::add(x, y)) != word(B::add(x, y)) ||
                                         word(A::sub(x, y)) != word(B::sub(x, y)) ||
                                         word(A::mul(x, y)) != word(B::mul(x, y)) ||
                                         word(A::div(x, y)) != word(B::div(x, y)) ||
                                         word(A::sqrt(x)) != word(B::sqrt(x)));
                       });
                     }));
  }
  const bool read_differs = pa.read != pb.read || ((pa.read == core::InvSqrtRead::kLp64) && pa.beyond != pb.beyond);
  if (read_differs) {
    out.emplace_back("calcInvSqRoot's bit trick over every word",
                     word(invsqrt_estimate(x, pa.read, pa.beyond)) != word(invsqrt_estimate(x, pb.read, pb.beyond)));
  }
  return out;
}

}  // namespace

// Whether two versions give other words on `in` (the replay of a distinguishing vector).
bool versions_differ(const Version& a, const Version& b, const core::KernelInput& in) {
  const core::Output x = run(a, in), y = run(b, in);
  if (x.status != y.status) return true;
  for (std::size_t k = 0; k < x.words.size(); ++k)
    if (!core::same_bits(x.words[k], y.words[k])) return true;
  return false;
}

namespace {

// The sub-expressions two versions on the variants path (variants, mutants)
// differ in, over all their inputs, for what is not a profile option: the
// candidate t_finals[x] over every quadric and ray (roots, far root, planes,
// hoisting), the normal's scale over every |n|^2 (normalisation), each
// epsilon test over every t (a mutant's compare).
std::vector<std::pair<std::string, z3::expr>> local_variant_queries(const Version& a, const Version& b) {
  std::vector<std::pair<std::string, z3::expr>> out;
  const core::Profile& prof = a.profile;
  const variants::Spec &sa = a.spec, &sb = b.spec;
  with_sym_ops(prof, [&]<typename Base>() {
    using Ops = typename VariantOpsOf<Base>::type;
    using Scan = typename Ops::ValueOnly;
    const bool cand = sa.roots != sb.roots || sa.far_root_fixed != sb.far_root_fixed || sa.planes != sb.planes ||
                      sa.hoist != sb.hoist;
    if (cand) {
      std::array<Sym, kTemplateWords> w;
      for (std::size_t k = 0; k < kTemplateWords; ++k)
        w[k] = from_word(ctx().bv_const(("w" + std::to_string(k)).c_str(), 32));
      core::BasicRay<Sym> ray;
      for (std::size_t k = 0; k < 3; ++k) ray.origin[k] = w[k], ray.direction[k] = w[3 + k];
      const Sym* q = w.data() + 6;
      const Sym ta = variants::candidate_alone<Scan>(q, ray, sa, prof.eps);
      const Sym tb = variants::candidate_alone<Scan>(q, ray, sb, prof.eps);
      out.emplace_back("the candidate t_finals[x] over every quadric and ray (16 words)",
                       !(ta.f.mk_is_nan() && tb.f.mk_is_nan()) && word(ta) != word(tb));
    }
    if (sa.normalise != sb.normalise) {
      const Sym n2 = Ops::load(from_word(ctx().bv_const("n2", 32)));
      out.emplace_back("the normal's scale over every |n|^2",
                       word(variants::normalise<Ops>(n2, sa, prof).result) !=
                           word(variants::normalise<Ops>(n2, sb, prof).result));
    }
    if (a.mutant != b.mutant) {
      const Sym t = from_word(ctx().bv_const("t", 32));
      for (const bool t0 : {false, true}) {
        auto test = [&](const EpsMutant* m) {
          if (m && m->t0 == t0) return compare_double(t, m->op, m->literal);
          return t0 ? Scan::gt_double(t, core::kEpsilon) : Scan::lt_double(t, core::kEpsilon);
        };
        const bool touched = (a.mutant && a.mutant->t0 == t0) || (b.mutant && b.mutant->t0 == t0);
        if (touched)
          out.emplace_back(std::string(t0 ? "the t0 test (t0 > 0.0008)" : "the t1 test (t1 < 0.0008)") +
                               " over every t",
                           test(a.mutant) != test(b.mutant));
      }
    }
  });
  return out;
}

// Quadric 0's candidate differs between a and b: one takes it and the other
// does not, or both take it at other t (nearest_step's test: t < the initial
// t and t != 0).
z3::expr candidates_differ(const Version& a, const Version& b, const SymInput& in) {
  return with_sym_ops(a.profile, [&]<typename Base>() {
    using Scan = MutantOps<typename VariantOpsOf<Base>::type::ValueOnly>;
    auto cand = [&](const Version& v) {
      MutantScope m(v.mutant);
      return variants::candidate_alone<Scan>(in.quads[0].data(), in.ray, v.spec, v.profile.eps);
    };
    auto taken = [&](const Sym& t) {
      return Scan::both(Scan::lt(t, Scan::constant(core::kInitialTFinal)), Scan::ne(t, Scan::from_int(0)));
    };
    const Sym ta = cand(a), tb = cand(b);
    return z3::expr(taken(ta) != taken(tb) || (taken(ta) && word(ta) != word(tb)));
  });
}

}  // namespace

namespace {

// A sat answer's vector, replayed on floats: when a and b give other words
// or status on it, it is e's distinguishing vector (verdict sat) and true.
bool distinguishes(const Version& a, const Version& b, const Template& t, const Answer& ans, Equivalence& e) {
  vectors::Vector v = vector_of(t, ans.values, "equiv-" + std::string(t.name));
  if (!versions_differ(a, b, v.input())) return false;
  e.verdict = Verdict::kSat;
  e.vector = std::move(v);
  return true;
}

}  // namespace

Equivalence equiv(const Version& a, const Version& b, const Template& t, double timeout_s) {
  // Variants and mutants are compared under one arithmetic (their terms are
  // built with a's operations).
  if (a.on_variants_path() && b.on_variants_path() && !(a.profile == b.profile))
    throw std::invalid_argument("equiv: two variants or mutants must run under the same profile");
  z3::context c;
  Scope scope(c);
  const auto t0 = Clock::now();
  Equivalence e;
  e.stage = "local";
  bool all_same = true;
  if (a.on_variants_path() != b.on_variants_path()) {
    // The model's templates against the variants path: different code, so no
    // sub-expression argument; the whole path decides.
    e.steps.push_back("local: none (the model's path against a variant's: the whole path decides)");
    all_same = false;
  } else {
    std::vector<std::pair<std::string, z3::expr>> qs = local_queries(a.profile, b.profile);
    if (a.on_variants_path())
      for (auto& q : local_variant_queries(a, b)) qs.push_back(std::move(q));
    if (qs.empty()) e.steps.push_back("local: the same code under the same profile");
    for (const auto& [what, q] : qs) {
      const Answer ans = check(q, {}, std::min(timeout_s, kLocalTimeout));
      e.steps.push_back("local " + step_line(what, ans));
      if (ans.verdict != Verdict::kUnsat) all_same = false;
    }
  }
  if (all_same) {
    e.verdict = Verdict::kUnsat;
    e.seconds = since(t0);
    return e;
  }
  e.stage = "path";
  const Built bt = build(t);
  if (a.on_variants_path() && b.on_variants_path() && a.spec.normalise == b.spec.normalise) {
    // What differs is in the candidate (roots, far root, planes, hoisting, an
    // epsilon test): with one quadric, the call's words are the same when
    // both take it at the same t or both skip it (the scan, the hit and the
    // words are the same code under the same profile). First that, smaller.
    const Answer ans = check(bt.finite && candidates_differ(a, b, bt.in), bt.vars, timeout_s);
    e.steps.push_back("path " + step_line(std::string("the candidate (taken, t) on template ") + std::string(t.name),
                                          ans));
    if (ans.verdict == Verdict::kUnsat) {
      e.verdict = Verdict::kUnsat;
      e.seconds = since(t0);
      return e;
    }
    if (ans.verdict == Verdict::kSat) {
      if (distinguishes(a, b, t, ans, e)) {
        e.seconds = since(t0);
        return e;
      }
      e.steps.push_back("path: that vector gives the same words on replay; the 8 words decide");
    }
  }
  const SymOutput oa = run_symbolic(a, bt.in), ob = run_symbolic(b, bt.in);
  if (!(a.on_variants_path() && b.on_variants_path() && a.spec.normalise == b.spec.normalise)) {
    // The scan alone first (smaller: no hit path): another quadric or t. A
    // vector found there is the answer if its words differ on replay.
    const z3::expr scan = oa.hit != ob.hit || (oa.hit && word(oa.t_final) != word(ob.t_final));
    const Answer ans = check(bt.finite && scan, bt.vars, timeout_s);
    e.steps.push_back("path " + step_line(std::string("the scan (hit, t) on template ") + std::string(t.name), ans));
    if (ans.verdict == Verdict::kSat) {
      if (distinguishes(a, b, t, ans, e)) {
        e.seconds = since(t0);
        return e;
      }
    }
  }
  const z3::expr q = bt.finite && words_differ(oa, ob);
  const Answer ans = check(q, bt.vars, timeout_s);
  e.steps.push_back("path " + step_line(std::string("the 8 words on template ") + std::string(t.name), ans));
  e.verdict = ans.verdict;
  if (ans.verdict == Verdict::kSat) {
    vectors::Vector v = vector_of(t, ans.values, "equiv-" + std::string(t.name));
    if (!versions_differ(a, b, v.input()))
      throw std::logic_error("solver: the distinguishing vector gives the same words on replay");
    e.vector = std::move(v);
  }
  e.seconds = since(t0);
  return e;
}

Equivalence equiv(const core::Profile& pa, const core::Profile& pb, const Template& t, double timeout_s) {
  Version a, b;
  a.name = core::to_spec(pa);
  a.profile = pa;
  b.name = core::to_spec(pb);
  b.profile = pb;
  return equiv(a, b, t, timeout_s);
}

}  // namespace quadcheck::solver
