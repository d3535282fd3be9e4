// Property: oracle::bound() is sound and flags every flipped decision.
//
// On generated vectors (tests/bounds/families.hpp: typical scenes and the
// adversarial families), under five profiles in turn (intended, hw-ftz,
// hw-ftz-float-eps, lp64-odd, csim-lp64):
//  * soundness: for every field the kernel computed and reference (a)
//    defines, |kernel - exact| <= bound, decided exactly (oracle::check);
//  * risk: every kFlip* class the judge gives occurs where bound() said that
//    decision was at risk (kFlipNearest: nearest or cap at risk);
//  * tightness: bound / observed per family and field (median, 99th
//    percentile) printed as a table; the median on the well-conditioned
//    families must stay within 10x.
// For both methods of bound() (BoundMethod): 300k vectors for the enclosure
// (the judge's) and 100k for the running analysis by default (~13 s Release
// on 2 cores); QUADCHECK_SCALE multiplies the counts (>= 4 for the nightly
// 1M+), QUADCHECK_SEED varies them.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <thread>
#include <vector>

#include "quadcheck/vectors/stress.hpp"
#include "quadcheck/oracle/bounds.hpp"
#include "quadcheck/oracle/oracle.hpp"
#include "quadcheck/reports/tightness.hpp"

namespace quadcheck::bounds_test {
namespace {

using namespace vectors::stress;  // Family, Gen, family_name, profile_for

using oracle::Class;
using oracle::Decision;

// Output fields of the table: the 7 per-quadric ones, then t, point, normal.
constexpr int kFields = static_cast<int>(oracle::kFieldCount);
const char* field_label(std::size_t f) { return oracle::field_name(static_cast<oracle::Field>(f)); }
std::vector<std::string> field_names() { return oracle::field_names(); }

// Per worker: the tightness tally (reports/tightness.hpp, as `quadcheck
// bounds` uses it) and the flip counts.
struct Local {
  reports::TightnessReport tally{field_names()};
  std::uint64_t flips[kFamilyCount]{};
  void add(int fam, int field, const oracle::FieldCheck& f) {
    if (f.defined) tally.add(family_name(static_cast<Family>(fam)), static_cast<std::size_t>(field), f.bound, f.observed, f.within);
  }
};

void dump(const vectors::Vector& v, const core::Profile& p, const char* what) {
  std::fprintf(stderr, "%s [%s, profile %s]: ray", what, v.id.c_str(), core::profile_name(p).c_str());
  for (float w : v.ray.origin) std::fprintf(stderr, " %08x", std::bit_cast<std::uint32_t>(w));
  for (float w : v.ray.direction) std::fprintf(stderr, " %08x", std::bit_cast<std::uint32_t>(w));
  for (const auto& q : v.quads) {
    std::fprintf(stderr, " | q");
    for (float w : q) std::fprintf(stderr, " %08x", std::bit_cast<std::uint32_t>(w));
  }
  std::fprintf(stderr, "\n");
}


// `base` vectors at scale 1, bounded by `method`.
void soundness(oracle::BoundMethod method, double base) {
  const char* scale_env = std::getenv("QUADCHECK_SCALE");
  const double scale = scale_env ? std::atof(scale_env) : 1.0;
  const char* seed_env = std::getenv("QUADCHECK_SEED");
  const std::uint64_t seed = seed_env ? std::strtoull(seed_env, nullptr, 0) : 4u;
  const auto total = static_cast<std::uint64_t>(base * scale);
  std::printf("method %s\n", oracle::method_name(method));
  constexpr int kThreads = 2;
  std::mutex merge;
  reports::TightnessReport tally{field_names()};
  std::uint64_t flips_per_family[kFamilyCount]{};
  std::atomic<std::uint64_t> violations{0}, unflagged{0}, flips_total{0}, mismatch_throws{0};
  std::array<std::atomic<std::uint64_t>, 6> flips_by{};
  std::mutex print;
  const auto t_start = std::chrono::steady_clock::now();
  auto work = [&](int tid) {
    Gen g(seed * 1000003u + static_cast<std::uint64_t>(tid));
    Local loc;
    for (std::uint64_t i = static_cast<std::uint64_t>(tid); i < total; i += kThreads) {
      const auto fam = static_cast<Family>(i % kFamilyCount);
      const int fi = static_cast<int>(fam);
      const core::Profile& prof = profile_for(i / kFamilyCount);
      const vectors::Vector v = g.make(fam);
      core::Trace tr;
      const core::Output out = core::evaluate(v.input(), prof, &tr);
      oracle::VectorBounds b;
      try {
        b = oracle::bound(v, tr, prof, method);
      } catch (const std::exception& e) {
        mismatch_throws.fetch_add(1);
        std::lock_guard<std::mutex> lk(print);
        dump(v, prof, e.what());
        continue;
      }
      if (!b.defined) continue;
      loc.tally.add_vector(family_name(fam), b.any_at_risk());
      const oracle::BoundsCheck c = oracle::check(v, tr, prof, b);
      if (!c.all_within() && violations.fetch_add(1) < 10) {
        std::lock_guard<std::mutex> lk(print);
        dump(v, prof, "BOUND VIOLATED");
        for (std::size_t x = 0; x < c.quads.size(); ++x)
          for (std::size_t f = 0; f < oracle::kQuadFields; ++f)
            if (c.quads[x][f].defined && !c.quads[x][f].within)
              std::fprintf(stderr, "  quad %zu %s: bound %.17g observed %.17g\n", x, field_label(f),
                           c.quads[x][f].bound, c.quads[x][f].observed);
        auto rep = [](const char* n, const oracle::FieldCheck& f) {
          if (f.defined && !f.within) std::fprintf(stderr, "  %s: bound %.17g observed %.17g\n", n, f.bound, f.observed);
        };
        rep("t", c.t);
        for (std::size_t k = 0; k < 3; ++k) rep("point", c.point[k]), rep("normal", c.normal[k]);
      }
      for (const auto& q : c.quads)
        for (std::size_t f = 0; f < oracle::kQuadFields; ++f) loc.add(fi, static_cast<int>(f), q[f]);
      if (c.same_hit) {
        loc.add(fi, 7, c.t);
        for (std::size_t k = 0; k < 3; ++k) loc.add(fi, 8, c.point[k]), loc.add(fi, 9, c.normal[k]);
      }
      // Decisions: judge the core model's own words.
      const vectors::Result res = vectors::core_result(v.id, out);
      oracle::Options opt;
      opt.profile = prof;
      const oracle::Judgement j = oracle::judge(v, res, opt);
      if (oracle::is_flip(j.rounding)) {
        flips_total.fetch_add(1);
        ++loc.flips[fi];
        flips_by[static_cast<std::size_t>(j.rounding) - static_cast<std::size_t>(Class::kFlipAZero)].fetch_add(1);
        if (!oracle::flip_flagged(j, b) && unflagged.fetch_add(1) < 10) {
          std::lock_guard<std::mutex> lk(print);
          dump(v, prof, (std::string("FLIP NOT FLAGGED: ") + oracle::class_name(j.rounding) + " -- " + b.describe()).c_str());
        }
      }
    }
    std::lock_guard<std::mutex> lk(merge);
    tally.merge(loc.tally);
    for (int f = 0; f < kFamilyCount; ++f) flips_per_family[f] += loc.flips[f];
  };
  std::vector<std::thread> th;
  for (int t = 0; t < kThreads; ++t) th.emplace_back(work, t);
  for (auto& t : th) t.join();
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();

  std::printf("vectors %llu in %.1f s (%d threads); bound violations %llu; flips %llu (a_zero %llu disc %llu t1 %llu "
              "t0 %llu nearest %llu cap %llu), not flagged %llu\n",
              static_cast<unsigned long long>(total), secs, kThreads,
              static_cast<unsigned long long>(violations.load()), static_cast<unsigned long long>(flips_total.load()),
              static_cast<unsigned long long>(flips_by[0].load()), static_cast<unsigned long long>(flips_by[1].load()),
              static_cast<unsigned long long>(flips_by[2].load()), static_cast<unsigned long long>(flips_by[3].load()),
              static_cast<unsigned long long>(flips_by[4].load()), static_cast<unsigned long long>(flips_by[5].load()),
              static_cast<unsigned long long>(unflagged.load()));
  std::printf("\nbound / observed error per family and field (reports/tightness.hpp, as `quadcheck bounds`\n"
              "prints it); n = samples with observed > 0, exact = observed 0, inf = no finite bound\n\n%s",
              tally.table().c_str());
  for (int f = 0; f < kFamilyCount; ++f) {
    const auto fam = static_cast<Family>(f);
    if (!well_conditioned(fam)) continue;
    for (int k = 0; k < kFields; ++k) {
      const reports::TightnessCell* c = tally.cell(family_name(fam), static_cast<std::size_t>(k));
      if (!c || c->ratios.size() <= 100) continue;
      const double med = reports::quantile(c->ratios, 0.5);
      EXPECT_LT(med, 10.0) << family_name(fam) << " " << field_label(static_cast<std::size_t>(k));
      // The enclosure's half width is a few 2^-50 of the terms' magnitudes,
      // the typical error a fraction of 2^-24 of them.
      if (method == oracle::BoundMethod::kEnclosure) {
        EXPECT_LT(med, 1.0 + 1e-6) << family_name(fam) << " " << field_label(static_cast<std::size_t>(k));
      }
    }
  }
  std::printf("\n%-15s %9s %12s %8s\n", "family", "vectors", "any at risk", "flips");
  for (int f = 0; f < kFamilyCount; ++f) {
    const std::string name = family_name(static_cast<Family>(f));
    const double n = static_cast<double>(tally.vectors(name));
    std::printf("%-15s %9.0f %11.2f%% %8llu\n", name.c_str(), n,
                100.0 * static_cast<double>(tally.at_risk(name)) / std::max(1.0, n),
                static_cast<unsigned long long>(flips_per_family[f]));
  }
  EXPECT_EQ(tally.violations(), violations.load());
  EXPECT_EQ(mismatch_throws.load(), 0u);
  EXPECT_EQ(violations.load(), 0u);
  EXPECT_EQ(unflagged.load(), 0u);
  EXPECT_GT(flips_total.load(), 0u);  // the adversarial families do reach flips
}

// The judge's method (the default): 300k vectors.
TEST(BoundsSoundness, GeneratedVectorsEnclosure) { soundness(oracle::BoundMethod::kEnclosure, 300'000); }
// The running error analysis: 100k (its check is the same exact comparison).
TEST(BoundsSoundness, GeneratedVectorsRunning) { soundness(oracle::BoundMethod::kRunning, 100'000); }

}  // namespace
}  // namespace quadcheck::bounds_test
