// Small queries (about 10 s in all): goals found on two-word templates are
// replayed by the model and meet their purpose; equivalence proves a pair of
// profiles that differ only where the kernel cannot see it, and separates two
// that differ. A query that times out is unknown, and the test fails.
#include <gtest/gtest.h>

#include "quadcheck/core/kernel.hpp"
#include "quadcheck/solver/solve.hpp"
#include "quadcheck/solver/version.hpp"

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


// ---- Kernel versions: variants and mutants (solver/version.hpp) ---------------

namespace {
solver::Version version(const char* text, const char* arith = "intended") {
  std::string error;
  const auto v = solver::parse_version(text, *core::parse_profile(arith), &error);
  EXPECT_TRUE(v) << error;
  return v ? *v : solver::Version{};
}
}  // namespace

TEST(SolverEquiv, ListingVariantIsTheModelOnTheWholePath) {
  // The model's templates against the variants path: no local shortcut; the
  // whole path on the general template (every word free) is proved the same.
  for (const char* p : {"intended", "hw-ftz", "csim-lp64"}) {
    const solver::Equivalence e =
        solver::equiv(version(p), version("listing", p), *solver::find_template("general"), kTimeout);
    EXPECT_EQ(e.verdict, solver::Verdict::kUnsat) << p;
    EXPECT_EQ(e.stage, "path") << p;
  }
}

TEST(SolverEquiv, EquivalentMutantsAreProvedLocally) {
  // Listed in gate/mutation/equivalent.txt; the solver proves them.
  for (const char* m : {"mutant:L131:lit:17:0.0008->0.0008F", "mutant:L127:ror:15:<-><=", "mutant:L131:ror:15:>->>="}) {
    const solver::Equivalence e =
        solver::equiv(version("listing", "csim-lp64"), version(m, "csim-lp64"), *solver::find_template("sphere"),
                      kTimeout);
    EXPECT_EQ(e.verdict, solver::Verdict::kUnsat) << m;
    EXPECT_EQ(e.stage, "local") << m;
  }
}

TEST(SolverEquiv, MutantThatDiffersGivesAReplayedVector) {
  // `t1 < 0.0008F`: killed by eps_t1; the solver finds t1 = float(0.0008) itself.
  const solver::Version a = version("listing", "csim-lp64");
  const solver::Version b = version("mutant:L127:lit:17:0.0008->0.0008F", "csim-lp64");
  // 6-25 s on 2 shared cores; a generous limit so that a loaded machine is
  // not taken for a failure (the query ends as soon as it is solved).
  const solver::Equivalence e = solver::equiv(a, b, *solver::find_template("sphere"), 240);
  ASSERT_EQ(e.verdict, solver::Verdict::kSat);
  ASSERT_TRUE(e.vector);
  const core::KernelInput in = e.vector->input();
  core::Trace tr;
  const core::Output m = core::evaluate(in, *core::parse_profile("csim-lp64"), &tr);
  EXPECT_EQ(core::bits(tr.quads[0].t1), 0x3A51B717u);
  const core::Output x = solver::run(a, in), y = solver::run(b, in);
  EXPECT_EQ(core::bits(x.words[0]), core::bits(m.words[0]));  // the listing variant is the model here
  EXPECT_NE(core::bits(x.words[0]), core::bits(y.words[0]));
}

TEST(SolverEquiv, TimeOutIsUnknownNeverEquivalent) {
  const solver::Equivalence e =
      solver::equiv(version("listing"), version("stable-roots"), *solver::find_template("general"), 0.001);
  EXPECT_EQ(e.verdict, solver::Verdict::kUnknown);
  EXPECT_FALSE(e.vector);
}

TEST(SolverEquiv, VersionsParse) {
  std::string error;
  const core::Profile p = *core::parse_profile("intended");
  EXPECT_EQ(solver::parse_version("hw-ftz", p, &error)->kind, solver::Version::Kind::kProfile);
  EXPECT_EQ(solver::parse_version("hoist", p, &error)->kind, solver::Version::Kind::kVariant);
  EXPECT_EQ(solver::parse_version("variant:far-root", p, &error)->kind, solver::Version::Kind::kVariant);
  EXPECT_FALSE(solver::parse_version("double", p, &error));  // no symbolic form
  EXPECT_NE(error.find("double"), std::string::npos);
  EXPECT_FALSE(solver::parse_version("mutant:L1:nope", p, &error));
  EXPECT_FALSE(solver::parse_version("mutant:L127:ror:15:<-><=", *core::parse_profile("intended,eps=float"), &error));
  EXPECT_FALSE(solver::parse_version("variant:intended", p, &error));
}

TEST(SolverMutant, ConcreteMutantChangesOnlyItsCompare) {
  // t1 exactly float(0.0008) (0x3A51B717, below the double 0.0008): the
  // listing skips the quadric (t1 < 0.0008); `t1 < 0.0008F` does not.
  quadcheck::vectors::Vector v;
  v.num_quads = 1;
  v.ray = {{0, 0, core::from_bits(0x398C9B16u)}, {0, 0, 1}};  // found by the test above
  v.quads = {{1, 0, 0, 0, 1, 0, 0, 1, 0, core::from_bits(0xB5992511u)}};
  core::Trace tr;
  core::evaluate(v.input(), {}, &tr);
  ASSERT_EQ(core::bits(tr.quads[0].t1), 0x3A51B717u);
  EXPECT_FALSE(solver::versions_differ(version("listing"), version("mutant:L127:ror:15:<-><="), v.input()));
  EXPECT_TRUE(solver::versions_differ(version("listing"), version("mutant:L127:lit:17:0.0008->0.0008F"), v.input()));
  EXPECT_FALSE(solver::versions_differ(version("intended"), version("listing"), v.input()));
}
