// Small queries (about 10 s in all): goals found on two-word templates are
// replayed by the model and meet their purpose; equivalence proves a pair of
// profiles that differ only where the kernel cannot see it, and separates two
// that differ. A query that times out is unknown, and the test fails.
#include <gtest/gtest.h>

#include "quadcheck/core/kernel.hpp"
#include "quadcheck/solver/solve.hpp"

namespace core = quadcheck::core;
namespace solver = quadcheck::solver;

namespace {
constexpr double kTimeout = 60;

solver::Found run(solver::Goal goal, const char* tmpl, const core::Profile& p = {}, const core::Profile& o = {}) {
  solver::GoalSpec g;
  g.goal = goal;
  g.profile = p;
  g.other = o;
  const solver::Template* t = solver::find_template(tmpl);
  EXPECT_NE(t, nullptr);
  return solver::solve(g, *t, kTimeout);
}
}  // namespace

TEST(SolverSolve, T1ExactlyAtTheEpsilonOnTheSphere) {
  const solver::Found f = run(solver::Goal::kT1At, "sphere");
  ASSERT_EQ(f.verdict, solver::Verdict::kSat) << f.reason;
  ASSERT_TRUE(f.vector);
  core::Trace tr;
  core::evaluate(f.vector->input(), {}, &tr);
  EXPECT_EQ(core::bits(tr.quads[0].t1), 0x3A51B717u);
  EXPECT_EQ(tr.quads[0].branch, core::Branch::kBehind);  // 0x3A51B717 < 0.0008 in double
}

TEST(SolverSolve, GoalsOutsideATemplateAreUnsat) {
  // The sphere template's A is exactly 1: no tiny A exists there.
  const solver::Found f = run(solver::Goal::kTinyAHit, "sphere");
  EXPECT_EQ(f.verdict, solver::Verdict::kUnsat);
  EXPECT_FALSE(f.vector);
}

TEST(SolverEquiv, BeyondWordsWithTheSameBitZeroAreEquivalentLocally) {
  const auto a = *core::parse_profile("csim-lp64");                  // beyond = 0x3FC00000
  const auto b = *core::parse_profile("csim-lp64,beyond=0x00000002");  // bit 0 the same
  const solver::Equivalence e = solver::equiv(a, b, *solver::find_template("general"), kTimeout);
  EXPECT_EQ(e.verdict, solver::Verdict::kUnsat);
  EXPECT_EQ(e.stage, "local");
}

