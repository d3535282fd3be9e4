// The gate set's claims, checked by replaying it through the model: every
// platform option pair told apart, every input word observably used, every
// output word changed by something, the boundaries present, reproducible.
#include <gtest/gtest.h>

#include <cstdio>
#include <map>
#include <set>
#include <string>

#include "quadcheck/core/kernel.hpp"
#include "quadcheck/gate/candidates.hpp"
#include "quadcheck/gate/gate_set.hpp"
#include "quadcheck/gate/order.hpp"
#include "quadcheck/vectors/io.hpp"

namespace qg = quadcheck::gate;
namespace qv = quadcheck::vectors;
namespace core = quadcheck::core;
using core::bits;

namespace {

const qg::GateSet& the_set() {
  static const qg::GateSet s = qg::make_gate_set(1);
  return s;
}

bool same(const core::Output& a, const core::Output& b) {
  if (a.status != b.status) return false;
  for (std::size_t k = 0; k < 8; ++k)
    if (bits(a.words[k]) != bits(b.words[k])) return false;
  return true;
}

core::Trace trace_of(const qv::Vector& v) {
  core::Trace t{};
  core::evaluate(v.input(), core::Profile{}, &t);
  return t;
}

std::vector<const qv::Vector*> with_purpose(const std::string& p) {
  std::vector<const qv::Vector*> out;
  for (const auto& v : the_set().vectors)
    if (qg::purpose_of(v.id) == p) out.push_back(&v);
  return out;
}

}  // namespace

TEST(GateSet, ReproducibleCompactUniqueIds) {
  const auto again = qg::make_gate_set(1);
  ASSERT_EQ(again.vectors.size(), the_set().vectors.size());
  for (std::size_t k = 0; k < again.vectors.size(); ++k)
    EXPECT_EQ(qv::format_vector_line(again.vectors[k]), qv::format_vector_line(the_set().vectors[k]));
  EXPECT_LE(the_set().vectors.size(), qg::kGateSetMax);
  std::set<std::string> ids;
  for (const auto& v : the_set().vectors) {
    EXPECT_TRUE(ids.insert(v.id).second) << v.id;
    EXPECT_NE(qg::purpose_of(v.id), "other") << v.id;
  }
  EXPECT_TRUE(the_set().unseparated.empty());
}

TEST(GateSet, PurposeOfIds) {
  EXPECT_EQ(qg::purpose_of("gate/eps_t0/x"), "eps_t0");
  EXPECT_EQ(qg::purpose_of("gate/eps_t0"), "other");
  EXPECT_EQ(qg::purpose_of("scene-a/r00c00"), "other");
}

// For every pair of candidates one option apart (except int32 against lp64
// with an even word beyond y, which no input can separate), some vector gives
// different words; and every option is separated by at least 3 vectors.
TEST(GateSet, EveryOptionPairToldApart) {
  const auto& c = qg::candidates();
  std::vector<std::vector<core::Output>> outs(24);
  for (std::size_t p = 0; p < 24; ++p)
    for (const auto& v : the_set().vectors) outs[p].push_back(core::evaluate(v.input(), c[p].profile));
  std::map<std::string, std::size_t> per_option;
  for (std::size_t p = 0; p < 24; ++p)
    for (std::size_t q = p + 1; q < 24; ++q) {
      if (qg::options_apart(c[p].profile, c[q].profile) != 1) continue;
      const bool read_even = qg::differs_in(c[p].profile, c[q].profile, qg::Option::kRead) &&
                             c[p].profile.beyond == 0 && c[q].profile.beyond == 0;
      std::size_t sep = 0;
      for (std::size_t k = 0; k < outs[p].size(); ++k) sep += same(outs[p][k], outs[q][k]) ? 0 : 1;
      if (read_even) {
        EXPECT_EQ(sep, 0u) << "int32 and lp64-even were thought inseparable: " << c[p].name << " / " << c[q].name;
        continue;
      }
      EXPECT_GE(sep, 3u) << c[p].name << " / " << c[q].name;
    }
  // The presets too: each pair is separated.
  for (std::size_t p = 0; p < core::kPresets.size(); ++p)
    for (std::size_t q = p + 1; q < core::kPresets.size(); ++q) {
      const auto &pp = core::kPresets[p].profile, &pq = core::kPresets[q].profile;
      if (qg::options_apart(pp, pq) == 1 && qg::differs_in(pp, pq, qg::Option::kRead) && !(pp.beyond & 1u) &&
          !(pq.beyond & 1u))
        continue;  // int32 against an even word beyond y: inseparable (above)
      bool sep = false;
      for (const auto& v : the_set().vectors)
        sep = sep || !same(core::evaluate(v.input(), core::kPresets[p].profile),
                           core::evaluate(v.input(), core::kPresets[q].profile));
      EXPECT_TRUE(sep) << core::kPresets[p].name << " / " << core::kPresets[q].name;
    }
}

// Each input word matters: for each ray word, each coefficient at slots 0, 1
// and 49, and out_init 1-7, the set holds a vector and the same vector with
// only that word changed, whose outputs differ. Every output word is changed
// by one of these changes or by a change of profile.
TEST(GateSet, EveryWordObservablyUsed) {
  std::set<std::string> inputs;
  std::set<std::size_t> outputs;
  const auto& vs = the_set().vectors;
  for (std::size_t a = 0; a < vs.size(); ++a)
    for (std::size_t b = a + 1; b < vs.size() && b < a + 80; ++b) {
      const auto &x = vs[a], &y = vs[b];
      if (x.num_quads != y.num_quads || x.quads.size() != y.quads.size()) continue;
      std::vector<std::string> changed;
      for (std::size_t k = 0; k < 3; ++k) {
        if (bits(x.ray.origin[k]) != bits(y.ray.origin[k])) changed.push_back("ray" + std::to_string(k));
        if (bits(x.ray.direction[k]) != bits(y.ray.direction[k])) changed.push_back("ray" + std::to_string(k + 3));
      }
      for (std::size_t q = 0; q < x.quads.size(); ++q)
        for (std::size_t k = 0; k < 10; ++k)
          if (bits(x.quads[q][k]) != bits(y.quads[q][k]))
            changed.push_back("q" + std::to_string(q) + "." + std::to_string(k));
      for (std::size_t k = 0; k < 8; ++k)
        if (bits(x.out_init[k]) != bits(y.out_init[k])) changed.push_back("out" + std::to_string(k));
      if (changed.size() != 1) continue;
      const auto ox = core::evaluate(x.input()), oy = core::evaluate(y.input());
      if (same(ox, oy)) continue;
      inputs.insert(changed[0]);
      for (std::size_t k = 0; k < 8; ++k)
        if (bits(ox.words[k]) != bits(oy.words[k])) outputs.insert(k);
    }
  for (int k = 0; k < 6; ++k) EXPECT_TRUE(inputs.count("ray" + std::to_string(k))) << "ray word " << k;
  for (int q : {0, 1, 49})
    for (int k = 0; k < 10; ++k)
      EXPECT_TRUE(inputs.count("q" + std::to_string(q) + "." + std::to_string(k))) << "slot " << q << " coef " << k;
  for (int k = 1; k < 8; ++k) EXPECT_TRUE(inputs.count("out" + std::to_string(k))) << "out_init " << k;
  for (std::size_t k = 0; k < 8; ++k) EXPECT_TRUE(outputs.count(k)) << "output word " << k;
}

TEST(GateSet, DecisionsAtTheirBoundaries) {
  std::set<std::uint32_t> t0s, t1s, caps;
  for (const auto* v : with_purpose("eps_t0")) t0s.insert(bits(trace_of(*v).quads[0].t0));
  for (const auto* v : with_purpose("eps_t1")) t1s.insert(bits(trace_of(*v).quads[0].t1));
  for (const auto* v : with_purpose("cap")) caps.insert(bits(trace_of(*v).quads[0].t_final));
  for (std::uint32_t u : {0x3A51B715u, 0x3A51B716u, 0x3A51B717u, 0x3A51B718u, 0x3A51B719u}) {
    EXPECT_TRUE(t0s.count(u)) << std::hex << u;
    EXPECT_TRUE(t1s.count(u)) << std::hex << u;
  }
  const std::uint32_t cap = bits(core::kInitialTFinal);
  for (std::uint32_t u : {cap - 1, cap, cap + 1}) EXPECT_TRUE(caps.count(u)) << std::hex << u;

  std::set<std::uint32_t> as;
  for (const auto* v : with_purpose("a_zero")) as.insert(bits(trace_of(*v).quads[0].A));
  for (std::uint32_t u : {0x00000000u, 0x80000000u, 0x00000001u, 0x80000001u, 0x007FFFFFu}) EXPECT_TRUE(as.count(u));
  int disc_zero = 0, disc_neg = 0, disc_pos = 0;
  for (const auto* v : with_purpose("disc_zero")) {
    const float d = trace_of(*v).quads[0].disc;
    disc_zero += bits(d) == 0u;
    disc_neg += d < 0;
    disc_pos += d > 0;
  }
  EXPECT_GE(disc_zero, 3);
  EXPECT_GE(disc_neg, 3);
  EXPECT_GE(disc_pos, 3);

  std::set<std::int32_t> counts;
  for (const auto* v : with_purpose("num_quads")) counts.insert(v->num_quads);
  for (std::int32_t n : {0, 1, 49, 50, 51, -1}) EXPECT_TRUE(counts.count(n)) << n;
  std::set<int> slots;
  for (const auto* v : with_purpose("slot")) {
    const auto o = core::evaluate(v->input());
    if (o.hit()) slots.insert(static_cast<int>(o.words[7]));
  }
  EXPECT_TRUE(slots.count(0));
  EXPECT_TRUE(slots.count(49));
  // ties: equal t won by the first; one ulp nearer won by the second
  int first_wins = 0, second_wins = 0;
  for (const auto* v : with_purpose("tie")) {
    const auto t = trace_of(*v);
    const int idx = t.index;
    if (idx < 0) continue;
    const float mine = t.quads[idx].t_final;
    const float other = t.quads[idx == 0 || idx == 48 ? idx + 1 : idx - 1].t_final;
    if (bits(mine) == bits(other)) ++first_wins;
    else ++second_wins;
  }
  EXPECT_GE(first_wins, 2);
  EXPECT_GE(second_wins, 2);
}

// Each order vector is kept for one variant (gate/order/<variant>_<n>, or
// overflow_<A|C>_... for the int 2 multiplied last): the model run with that
// variant's value in place gives another status or output word. Every
// variant of A, B, C, disc, the point, the gradient and |n|^2 has a vector,
// except two no input shows: disc as B*B - 4*(A*C) (multiplying by 4 is
// exact in range), and A with the 2 last (2*b overflowing in A overflows in
// C too, and C's (2*b)*px*py is then inf or NaN: a miss either way).
TEST(GateSet, OrderVectorsChangeAnOutputWordUnderTheirVariant) {
  const auto vs = with_purpose("order");
  ASSERT_FALSE(vs.empty());
  std::map<std::string, int> per_name;
  for (const auto* v : vs) {
    const std::string detail = v->id.substr(std::string("gate/order/").size());
    const bool overflow = detail.rfind("overflow_", 0) == 0;
    const std::string name = overflow ? detail.substr(9, 1) + "_product" : detail.substr(0, detail.rfind('_'));
    bool changes = false;
    for (const auto& x : qg::order_variants(*v)) changes = changes || (x.name == name && qg::changes_output(*v, x));
    EXPECT_TRUE(changes) << v->id;
    ++per_name[name];
  }
  for (const char* n : {"A_fused", "B_fused", "C_fused", "A_reassociated", "C_reassociated", "C_product",
                        "disc_fused", "point_fused", "gradient_fused", "gradient_reassociated",
                        "norm2_fused", "norm2_reassociated"})
    EXPECT_GE(per_name[n], 1) << n;
}

// The replaced value is the one named: a hit point coordinate is an output
// word itself, so replacing it shows up there and in no other t, point or
// index word; a value
// replaced by the model's own gives the model's output; a vector without
// exactly one quadric is refused.
TEST(GateSet, EvaluateReplacingReplacesTheNamedValue) {
  int points = 0, others = 0;
  for (const auto* v : with_purpose("order"))
    for (auto x : qg::order_variants(*v)) {
      const core::Output model = core::evaluate(v->input());
      if (x.site == qg::OrderSite::kPoint) {
        const core::Output o = qg::evaluate_replacing(*v, x);
        for (std::size_t k : {0, 1, 2, 3, 7})  // t, the point, the index (the normal follows the point)
          EXPECT_EQ(bits(o.words[k]), k == 1 + x.component ? bits(x.value) : bits(model.words[k])) << v->id << " " << k;
        ++points;
      }
      x.value = x.model;
      EXPECT_TRUE(same(qg::evaluate_replacing(*v, x), model)) << v->id << " " << x.name;
      ++others;
    }
  EXPECT_GT(points, 0);
  EXPECT_GT(others, points);
  qv::Vector two = *with_purpose("order")[0];
  two.quads.push_back(two.quads[0]);
  two.num_quads = 2;
  const qg::OrderVariant a{"A_fused", qg::OrderSite::kA, 0, 0, 0};
  EXPECT_THROW(qg::evaluate_replacing(two, a), std::logic_error);
  EXPECT_TRUE(qg::order_variants(two).empty());
}

// The solver's vectors (gate/solver-vectors/, found by `quadcheck solve`,
// docs/solver.md): every one is in the set under gate/solver/<name>, bit for
// bit, still meets the goal it was found for on replay, and names its goal,
// template, solver and seconds; every goal of docs/solver.md's boundary list is there.
TEST(GateSet, SolverVectorsAreInTheSetAndMeetTheirGoals) {
  const std::vector<qg::SolverVector> sv = qg::solver_vectors();
  std::map<std::string, const qv::Vector*> by_id;
  for (const qv::Vector& v : the_set().vectors) by_id[v.id] = &v;
  std::set<std::string> goals;
  for (const qg::SolverVector& s : sv) {
    const std::string id = "gate/solver/" + s.detail;
    ASSERT_TRUE(by_id.count(id)) << id << " is not in the gate set (its goal no longer met?)";
    const qv::Vector& v = *by_id[id];
    ASSERT_EQ(v.quads.size(), s.vector.quads.size());
    for (std::size_t k = 0; k < v.quads[0].size(); ++k) EXPECT_EQ(bits(v.quads[0][k]), bits(s.vector.quads[0][k])) << id;
    for (std::size_t k = 0; k < 3; ++k) {
      EXPECT_EQ(bits(v.ray.origin[k]), bits(s.vector.ray.origin[k])) << id;
      EXPECT_EQ(bits(v.ray.direction[k]), bits(s.vector.ray.direction[k])) << id;
    }
    EXPECT_TRUE(quadcheck::solver::meets(s.goal, v)) << id;
    for (const char* k : {"\"goal\":", "\"template\":", "\"solver\":\"z3 ", "\"seconds\":"})
      EXPECT_NE(s.params.find(k), std::string::npos) << id << " lacks " << k;
    for (const auto& g : quadcheck::solver::goals())
      if (g.goal == s.goal.goal) goals.insert(std::string(g.name));
  }
  EXPECT_EQ(the_set().per_purpose.at("solver"), sv.size());
  for (const char* g : {"t0-at", "t1-at", "disc-zero", "tiny-a-hit", "t-under-initial", "t-at-initial", "profile-diff"})
    EXPECT_TRUE(goals.count(g)) << "no solver vector for goal " << g;
  // Which goals the rest of the set already met (printed: docs/solver.md,
  // "Gate-set holes closed"): a goal none of the other vectors meets is a
  // hole the solver's vectors close.
  for (const qg::SolverVector& s : sv) {
    std::size_t others = 0;
    for (const qv::Vector& v : the_set().vectors)
      if (qg::purpose_of(v.id) != "solver" && v.num_quads >= 1 && !v.quads.empty() &&
          quadcheck::solver::meets(s.goal, v))
        ++others;
    std::printf("solver vector %s: %zu other gate vectors meet its goal\n", s.detail.c_str(), others);
  }
  // The goal checks are not vacuous: the t1-at vectors' t1 is float(0.0008).
  for (const qg::SolverVector& s : sv)
    if (s.goal.goal == quadcheck::solver::Goal::kT1At && s.goal.value == 0x3A51B717u) {
      EXPECT_EQ(bits(trace_of(s.vector).quads[0].t1), 0x3A51B717u) << s.detail;
    }
}
