// The symbolic path (solver/symbolic.hpp) on concrete inputs: every input word
// a constant, every term folded, so the 8 output words are numerals. They must
// be the model's words bit for bit, under every preset profile, on a sample of
// the default vector set (every QUADCHECK_SOLVER_STRIDE-th vector: 101 in the
// default labels, 7 in the nightly build of this file), on the gate set
// (`gen --set gate`: every QUADCHECK_SOLVER_GATE_STRIDE-th vector, 8 in the
// default labels, every vector in the nightly build) and on hand-made special
// values.
#include <gtest/gtest.h>

#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include "quadcheck/core/kernel.hpp"
#include "quadcheck/gate/gate_set.hpp"
#include "quadcheck/solver/symbolic.hpp"
#include "quadcheck/vectors/generate.hpp"

namespace core = quadcheck::core;
namespace solver = quadcheck::solver;
namespace vectors = quadcheck::vectors;

#ifndef QUADCHECK_SOLVER_STRIDE
#define QUADCHECK_SOLVER_STRIDE 101
#endif
#ifndef QUADCHECK_SOLVER_GATE_STRIDE
#define QUADCHECK_SOLVER_GATE_STRIDE 8
#endif

namespace {

// The symbolic words of a vector (1..50 quadrics), folded to numbers.
core::Words8 symbolic_words(const vectors::Vector& v, const core::Profile& prof) {
  z3::context c;
  solver::Scope scope(c, /*fold=*/true);
  solver::SymInput in;
  for (std::size_t k = 0; k < 8; ++k) in.out_init[k] = solver::from_float(v.out_init[k]);
  for (std::size_t k = 0; k < 3; ++k) {
    in.ray.origin[k] = solver::from_float(v.ray.origin[k]);
    in.ray.direction[k] = solver::from_float(v.ray.direction[k]);
  }
  for (const auto& q : v.quads) {
    solver::SymQuad s;
    for (std::size_t k = 0; k < q.size(); ++k) s[k] = solver::from_float(q[k]);
    in.quads.push_back(s);
  }
  const solver::SymOutput out = solver::evaluate(in, prof);
  core::Words8 w{};
  for (std::size_t k = 0; k < 8; ++k) {
    const z3::expr e = out.words[k].simplify();
    std::uint64_t u = 0;
    if (!e.is_numeral_u64(u)) ADD_FAILURE() << "word " << k << " of " << v.id << " did not fold: " << e;
    w[k] = core::from_bits(static_cast<std::uint32_t>(u));
  }
  return w;
}

void expect_same(const vectors::Vector& v, std::size_t& checked) {
  for (const auto& np : core::kPresets) {
    const core::Output m = core::evaluate(v.input(), np.profile);
    const core::Words8 s = symbolic_words(v, np.profile);
    for (std::size_t k = 0; k < 8; ++k)
      EXPECT_EQ(core::bits(s[k]), core::bits(m.words[k]))
          << v.id << " word " << k << " profile " << np.name;
  }
  ++checked;
}

vectors::Vector one(const char* id, core::Ray ray, vectors::Coeffs q) {
  vectors::Vector v;
  v.id = id;
  v.num_quads = 1;
  v.ray = ray;
  v.quads = {q};
  return v;
}

}  // namespace

TEST(SolverConcrete, DefaultSetSampleGivesTheModelsWords) {
  const vectors::Family& fam = vectors::families()[0];
  vectors::GenOptions opt;
  std::size_t seen = 0, checked = 0, hits = 0;
  fam.generate(opt, [&](const vectors::Vector& v) {
    if (seen++ % QUADCHECK_SOLVER_STRIDE != 0) return;
    if (v.num_quads < 1 || v.num_quads > 50 || v.quads.size() != static_cast<std::size_t>(v.num_quads)) return;
    hits += core::evaluate(v.input()).hit();
    expect_same(v, checked);
  });
  EXPECT_GT(checked, 20u);
  EXPECT_GT(hits, 5u);  // the sample covers hits, and misses
  EXPECT_LT(hits, checked);
}

TEST(SolverConcrete, GateSetGivesTheModelsWords) {
  // The symbolic path evaluates 1..50 quadrics; the gate set's count vectors
  // outside that range (num_quads 0, 51, negative) are the shell's status
  // checks, which the symbolic call does not model (docs/solver.md).
  const quadcheck::gate::GateSet set = quadcheck::gate::make_gate_set(1);
  std::size_t seen = 0, checked = 0, hits = 0;
  std::set<std::string> purposes;
  for (const vectors::Vector& v : set.vectors) {
    if (seen++ % QUADCHECK_SOLVER_GATE_STRIDE != 0) continue;
    if (v.num_quads < 1 || v.num_quads > 50 || v.quads.size() != static_cast<std::size_t>(v.num_quads)) continue;
    hits += core::evaluate(v.input()).hit();
    purposes.insert(quadcheck::gate::purpose_of(v.id));
    expect_same(v, checked);
  }
  EXPECT_GT(checked, set.vectors.size() / QUADCHECK_SOLVER_GATE_STRIDE - 10);
  EXPECT_GT(hits, checked / 4);
  EXPECT_LT(hits, checked);
  // The sample reaches the purposes the solver's goals are about.
  for (const char* p : {"eps_t0", "eps_t1", "disc_zero", "a_zero", "cap", "sep_nan", "sep_sub", "order", "hard"})
    EXPECT_TRUE(purposes.count(p)) << p;
}

TEST(SolverConcrete, SpecialValuesGiveTheModelsWords) {
  std::size_t checked = 0;
  const float nan_payload = core::from_bits(0x7FA00001u), inf = core::from_bits(0x7F800000u);
  const float sub = core::from_bits(0x00000003u);
  // A sphere hit; a NaN origin (x86 payload propagation into the point and normal).
  expect_same(one("sphere", {{0, 0, -5}, {0, 0, 1}}, {1, 0, 0, 0, 1, 0, 0, 1, 0, -1}), checked);
  expect_same(one("nan-origin", {{nan_payload, 0, -5}, {0, 0, 1}}, {1, 0, 0, 0, 1, 0, 0, 1, 0, -1}), checked);
  // Subnormal coefficients and direction (FTZ flushes them); A = 0; infinities.
  expect_same(one("subnormal", {{0, 0, -5}, {sub, 0, 1}}, {1, sub, 0, 0, 1, 0, 0, 1, sub, -1}), checked);
  expect_same(one("a-zero", {{0, 0, -5}, {0, 0, 1}}, {1, 0, 0, 0, 1, 0, 0, 0, 1, -1}), checked);
  expect_same(one("inf", {{0, 0, -5}, {0, 0, 1}}, {1, 0, 0, 0, 1, 0, 0, 1, 0, -inf}), checked);
  // t1 exactly float(0.0008): eps=float and eps=double disagree here.
  expect_same(one("eps", {{0, 0, core::from_bits(0xC0A0000Cu)}, {0, 0, 1}}, {1, 0, 0, 0, 1, 0, 0, 1, 0, -1}), checked);
  EXPECT_EQ(checked, 6u);
}
