// The longer queries (label nightly, solver; minutes on 2 shared cores): a hit
// just under the initial t, and eps=double against eps=float separated on the
// whole path. A query that times out is unknown, and the test fails.
#include <gtest/gtest.h>

#include "quadcheck/core/kernel.hpp"
#include "quadcheck/solver/solve.hpp"
#include "quadcheck/solver/version.hpp"

#include <string>

namespace core = quadcheck::core;
namespace solver = quadcheck::solver;

namespace {
constexpr double kTimeout = 300;

solver::Found run(solver::Goal goal, const char* tmpl) {
  solver::GoalSpec g;
  g.goal = goal;
  const solver::Template* t = solver::find_template(tmpl);
  EXPECT_NE(t, nullptr);
  return solver::solve(g, *t, kTimeout);
}
}  // namespace

TEST(SolverSolve, HitJustUnderTheInitialT) {
  const solver::Found f = run(solver::Goal::kTUnderInitial, "sphere");
  ASSERT_EQ(f.verdict, solver::Verdict::kSat) << f.reason;
  const core::Output o = core::evaluate(f.vector->input());
  EXPECT_TRUE(o.hit());
  EXPECT_EQ(core::bits(o.words[0]), core::bits(1000000.0625F));
}

TEST(SolverEquiv, EpsilonDoubleAgainstFloatIsSeparatedByAVector) {
  const auto a = *core::parse_profile("intended");
  const auto b = *core::parse_profile("intended,eps=float");
  // plane-pair: 5-7 s (the scan stage); on sphere 15-60 s, and unknown at
  // 300 s per query when the machine is loaded.
  const solver::Equivalence e = solver::equiv(a, b, *solver::find_template("plane-pair"), kTimeout);
  ASSERT_EQ(e.verdict, solver::Verdict::kSat);
  EXPECT_EQ(e.stage, "path");
  ASSERT_TRUE(e.vector);
  const core::Output x = core::evaluate(e.vector->input(), a), y = core::evaluate(e.vector->input(), b);
  EXPECT_NE(core::bits(x.words[0]), core::bits(y.words[0]));
}

TEST(SolverEquiv, StableRootsDifferFromTheListingOnTheSphere) {
  // Variants on the variants path: the candidate query finds where the
  // stable roots round otherwise (about 40 s on 2 shared cores).
  std::string error;
  const core::Profile p = *core::parse_profile("intended");
  const solver::Version a = *solver::parse_version("listing", p, &error);
  const solver::Version b = *solver::parse_version("stable-roots", p, &error);
  const solver::Equivalence e = solver::equiv(a, b, *solver::find_template("sphere"), kTimeout);
  ASSERT_EQ(e.verdict, solver::Verdict::kSat);
  ASSERT_TRUE(e.vector);
  const core::Output x = solver::run(a, e.vector->input()), y = solver::run(b, e.vector->input());
  bool differ = false;
  for (std::size_t k = 0; k < 8; ++k) differ |= core::bits(x.words[k]) != core::bits(y.words[k]);
  EXPECT_TRUE(differ);
}
