// tests/bounds/hit_certified_test.cpp - the certified checks against the
// exact ones: oracle::check_hit_certified (the judge's hit errors from the
// certified filter's enclosures) against oracle::check_hit, and
// oracle::check_certified (every field; the fuzz target's) against
// oracle::check.
//
// check_hit_certified, on the default set and on 50-quadric camera scenes
// (400 vectors), under every preset profile:
//  * same same_hit, and per field the same `defined` and the same `within`;
//  * the observed error within 2^-10 relative of the exact one (the certified
//    path's documented accuracy), and exactly 0 when the exact one is;
//  * the certified path decides at least 90% of the hits on the default set
//    and 95% on these scenes, so the comparison exercises it rather than
//    the fallback; on these scenes (grazing rays) some hits need its
//    binary128 tier (Counters::hits_tight), which is thus compared too.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "quadcheck/core/kernel.hpp"
#include "quadcheck/core/profile.hpp"
#include "quadcheck/oracle/bounds.hpp"
#include "quadcheck/oracle/oracle.hpp"
#include "quadcheck/vectors/generate.hpp"

namespace qc = quadcheck::core;
namespace qv = quadcheck::vectors;
namespace qo = quadcheck::oracle;

namespace {

void same_field(const qo::FieldCheck& fast, const qo::FieldCheck& exact, float, const std::string& where) {
  EXPECT_EQ(qo::certified_mismatch(fast, exact), "") << where;
}

// `count` camera vectors of the `mixed` family, 50 quadrics each.
std::vector<qv::Vector> camera_scenes(std::int64_t count) {
  const qv::Family* fam = qv::find_family("mixed");
  if (!fam) throw std::runtime_error("no gen family 'mixed'");
  qv::GenOptions opt;
  opt.rays = "camera";
  opt.quads_per_vector = 50;
  opt.count = count;
  std::vector<qv::Vector> vs;
  fam->generate(opt, [&](const qv::Vector& v) { vs.push_back(v); });
  return vs;
}

void compare(const std::vector<qv::Vector>& vs, double min_fast_share, bool want_tight) {
  for (const auto& preset : qc::kPresets) {
    qo::Options opt;
    opt.profile = preset.profile;
    qo::reset_counters();
    std::size_t hits = 0;
    for (const auto& v : vs) {
      qc::Trace tr;
      qc::evaluate(v.input(), opt.profile, &tr);
      if (tr.index < 0) continue;
      const qo::VectorBounds b = qo::bound(v, tr, opt.profile);
      if (!b.defined) continue;
      const qo::Reference ra = qo::reference(v, qo::Which::kExactKernel, opt);
      const qo::HitCheck e = qo::check_hit(v, tr, opt.profile, b, ra);
      const qo::HitCheck f = qo::check_hit_certified(v, tr, opt.profile, b, ra);
      const std::string where = v.id + " under " + std::string(preset.name);
      ASSERT_EQ(f.same_hit, e.same_hit) << where;
      if (!e.same_hit) continue;
      ++hits;
      same_field(f.t, e.t, tr.t_final, where + " t");
      for (std::size_t k = 0; k < 3; ++k) {
        same_field(f.point[k], e.point[k], tr.point[k], where + " point " + std::to_string(k));
        const float kn = qc::with_arith(opt.profile, [&]<typename A>() { return A::mul(tr.gradient[k], tr.mod.result); });
        same_field(f.normal[k], e.normal[k], kn, where + " normal " + std::to_string(k));
      }
    }
    const qo::Counters c = qo::counters();
    EXPECT_GT(hits, 100u) << preset.name;
    const double share = static_cast<double>(c.hits_fast) / static_cast<double>(c.hits_fast + c.hits_exact);
    EXPECT_GE(share, min_fast_share) << preset.name << ": the certified path decided too few hits";
    if (want_tight) {
      EXPECT_GT(c.hits_tight, 0u) << preset.name << ": the binary128 tier was not exercised";
    }
  }
}

TEST(HitCertified, AgreesWithExactOnTheDefaultSet) {
  std::vector<qv::Vector> vs;
  qv::families()[0].generate(qv::GenOptions{}, [&](const qv::Vector& v) { vs.push_back(v); });
  compare(vs, 0.9, false);
}

TEST(HitCertified, AgreesWithExactOn50QuadricScenes) {
  std::vector<qv::Vector> vs = camera_scenes(400);
  compare(vs, 0.95, true);
}

// A root that is exactly a float (the unit sphere from (-3, 0, 0) along +x:
// t = 2, hit (-1, 0, 0)): the kernel's t lies inside the root's enclosure,
// so only an exact test says its error is 0. oracle::check_hit_certified
// decides it in binary128 expansions (fast.hpp, root_is_float), without GMP,
// with the exact check_hit's fields.
TEST(HitCertified, ExactFloatRootWithoutExactArithmetic) {
  qv::Vector v;
  v.id = "float-root";
  v.quads = {qv::Coeffs{1, 0, 0, 0, 1, 0, 0, 1, 0, -1}};
  v.num_quads = 1;
  v.ray.origin = {-3, 0, 0};
  v.ray.direction = {1, 0, 0};
  qo::Options opt;
  qc::Trace tr;
  qc::evaluate(v.input(), opt.profile, &tr);
  ASSERT_EQ(tr.t_final, 2.0F);
  const qo::VectorBounds b = qo::bound(v, tr, opt.profile);
  const qo::Reference ra = qo::reference(v, qo::Which::kExactKernel, opt);
  qo::reset_counters();
  const qo::HitCheck f = qo::check_hit_certified(v, tr, opt.profile, b, ra);
  const qo::Counters c = qo::counters();
  EXPECT_EQ(c.hits_fast, 1u);
  EXPECT_EQ(c.hits_exact, 0u);
  const qo::HitCheck e = qo::check_hit(v, tr, opt.profile, b, ra);
  ASSERT_TRUE(f.same_hit && e.same_hit);
  EXPECT_EQ(f.t.observed, 0.0);
  same_field(f.t, e.t, tr.t_final, "t");
  for (std::size_t k = 0; k < 3; ++k) {
    same_field(f.point[k], e.point[k], tr.point[k], "point " + std::to_string(k));
    same_field(f.normal[k], e.normal[k], 0, "normal " + std::to_string(k));
  }
}

// ---- check_certified against check ------------------------------------------
//
// Per vector: certified_mismatch is empty (the same `defined` and `within`
// for every field, the observed error within 2^-10 relative, 0 exactly where
// it is 0); over the set, at least min_fast of the per-quadric fields came
// without GMP (Counters::fields_fast), and where some went to GMP, the
// fallback was compared too.
struct FieldShares {
  std::uint64_t fast = 0, exact = 0;
};

FieldShares compare_checks(const std::vector<qv::Vector>& vs, const qc::Profile& prof, const std::string& what) {
  qo::Options opt;
  opt.profile = prof;
  qo::reset_counters();
  std::size_t checked = 0;
  for (const auto& v : vs) {
    qc::Trace tr;
    qc::evaluate(v.input(), prof, &tr);
    const qo::VectorBounds b = qo::bound(v, tr, prof);
    if (!b.defined) continue;
    ++checked;
    const qo::Reference ra = qo::reference(v, qo::Which::kExactKernel, opt);
    const qo::BoundsCheck f = qo::check_certified(v, tr, prof, b, ra);
    const qo::BoundsCheck e = qo::check(v, tr, prof, b);
    const std::string d = qo::certified_mismatch(f, e);
    if (!f.defined || !e.defined || !d.empty()) {
      ADD_FAILURE() << v.id << " (" << what << "): " << (d.empty() ? "undefined" : d);
      return {};
    }
  }
  EXPECT_GT(checked, 0u) << what;
  const qo::Counters c = qo::counters();
  std::printf("%s: %zu vectors, %llu fields without GMP, %llu with\n", what.c_str(), checked,
              static_cast<unsigned long long>(c.fields_fast), static_cast<unsigned long long>(c.fields_exact));
  return {c.fields_fast, c.fields_exact};
}

double fast_share(const FieldShares& s) {
  return static_cast<double>(s.fast) / static_cast<double>(s.fast + s.exact);
}

TEST(CheckCertified, AgreesWithExactOnTheDefaultSet) {
  std::vector<qv::Vector> vs;
  qv::families()[0].generate(qv::GenOptions{}, [&](const qv::Vector& v) { vs.push_back(v); });
  for (const auto& preset : qc::kPresets) {
    const FieldShares s = compare_checks(vs, preset.profile, std::string(preset.name));
    EXPECT_GE(fast_share(s), 0.9) << preset.name;
    EXPECT_GT(s.exact, 0u) << preset.name << ": the GMP fallback was not compared";
  }
}

TEST(CheckCertified, AgreesWithExactOn50QuadricScenes) {
  std::vector<qv::Vector> vs = camera_scenes(100);
  const FieldShares s = compare_checks(vs, qc::Profile{}, "mixed, 50 quadrics");
  EXPECT_GE(fast_share(s), 0.99);
}

// Repeated quadrics (check_certified copies the checks of the first one):
// the scenes with every second quadric from the eighth on replaced by
// quadric k % 7, so repeats sit amid other quadrics.
TEST(CheckCertified, RepeatedQuadricsAgreeWithExact) {
  std::vector<qv::Vector> vs = camera_scenes(60);
  for (auto& v : vs)
    for (std::size_t k = 7; k < v.quads.size(); k += 2) v.quads[k] = v.quads[k % 7];
  compare_checks(vs, qc::Profile{}, "mixed, 50 quadrics, repeats");
}

// Every single-surface family with grazing rays (tangent ones among them:
// exact zero discs and roots that are floats), so the binary128 expansions
// and GMP decide fields too.
TEST(CheckCertified, AgreesWithExactOnEveryFamilyWithGrazingRays) {
  FieldShares all;
  for (const qv::Family& fam : qv::families().subspan(1)) {
    qv::GenOptions opt;
    opt.rays = "grazing";
    opt.count = 60;
    opt.quads_per_vector = 3;
    std::vector<qv::Vector> vs;
    fam.generate(opt, [&](const qv::Vector& v) { vs.push_back(v); });
    const FieldShares s = compare_checks(vs, qc::Profile{}, std::string(fam.name));
    all.fast += s.fast, all.exact += s.exact;
  }
  EXPECT_GE(fast_share(all), 0.8);
}

}  // namespace
