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

#include "families.hpp"
#include "quadcheck/oracle/bounds.hpp"
#include "quadcheck/oracle/oracle.hpp"

namespace quadcheck::bounds_test {
namespace {

using oracle::Class;
using oracle::Decision;

// Output fields of the table: the 7 per-quadric ones, then t, point, normal.
constexpr int kFields = 10;
const char* kFieldNames[kFields] = {"A", "B", "C", "disc", "ds", "t0", "t1", "t", "point", "normal"};

struct Cell {
  std::vector<double> ratios;  // bound / observed, observed > 0, bound finite
  std::uint64_t zero_observed = 0, unbounded = 0, checked = 0;
};

struct Stats {
  std::mutex m;
  Cell cells[kFamilyCount][kFields];
  std::uint64_t vectors[kFamilyCount]{}, flagged[kFamilyCount]{}, flips[kFamilyCount]{};
};

constexpr std::size_t kMaxRatios = 60000;  // per cell, enough for a 99th percentile

struct Local {
  std::vector<double> ratios[kFamilyCount][kFields];
  std::uint64_t zero[kFamilyCount][kFields]{}, unb[kFamilyCount][kFields]{}, chk[kFamilyCount][kFields]{};
  std::uint64_t vectors[kFamilyCount]{}, flagged[kFamilyCount]{}, flips[kFamilyCount]{};
  void add(int fam, int field, const oracle::FieldCheck& f) {
    if (!f.defined) return;
    ++chk[fam][field];
    if (!(f.bound < INFINITY)) {
      ++unb[fam][field];
    } else if (f.observed == 0) {
      ++zero[fam][field];
    } else if (ratios[fam][field].size() < kMaxRatios) {
      ratios[fam][field].push_back(f.bound / f.observed);
    }
  }
};

double quantile(std::vector<double>& v, double q) {
  if (v.empty()) return NAN;
  const auto k = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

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

bool flagged_for(const oracle::Judgement& j, const oracle::VectorBounds& b) {
  const auto q = j.flip_quad;
  auto quad_flag = [&](bool oracle::QuadBounds::*m) {
    return q >= 0 && static_cast<std::size_t>(q) < b.quads.size() && b.quads[static_cast<std::size_t>(q)].*m;
  };
  switch (j.rounding) {
    case Class::kFlipAZero: return quad_flag(&oracle::QuadBounds::at_risk_a_zero);
    case Class::kFlipDiscSign: return quad_flag(&oracle::QuadBounds::at_risk_disc_sign);
    case Class::kFlipEpsT1: return quad_flag(&oracle::QuadBounds::at_risk_t1_eps);
    case Class::kFlipEpsT0: return quad_flag(&oracle::QuadBounds::at_risk_t0_eps);
    case Class::kFlipNearest: return b.at_risk_nearest || b.at_risk_cap;
    case Class::kFlipCap: return b.at_risk_cap;
    default: return true;
  }
}

bool is_flip(Class c) {
  return c == Class::kFlipAZero || c == Class::kFlipDiscSign || c == Class::kFlipEpsT1 || c == Class::kFlipEpsT0 ||
         c == Class::kFlipNearest || c == Class::kFlipCap;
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
  Stats st;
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
      ++loc.vectors[fi];
      if (b.any_at_risk()) ++loc.flagged[fi];
      const oracle::BoundsCheck c = oracle::check(v, tr, prof, b);
      if (!c.all_within() && violations.fetch_add(1) < 10) {
        std::lock_guard<std::mutex> lk(print);
        dump(v, prof, "BOUND VIOLATED");
        for (std::size_t x = 0; x < c.quads.size(); ++x)
          for (std::size_t f = 0; f < oracle::kQuadFields; ++f)
            if (c.quads[x][f].defined && !c.quads[x][f].within)
              std::fprintf(stderr, "  quad %zu %s: bound %.17g observed %.17g\n", x, kFieldNames[f],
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
      vectors::Result res;
      res.words = out.words;
      res.status = out.status;
      oracle::Options opt;
      opt.profile = prof;
      const oracle::Judgement j = oracle::judge(v, res, opt);
      if (is_flip(j.rounding)) {
        flips_total.fetch_add(1);
        ++loc.flips[fi];
        flips_by[static_cast<std::size_t>(j.rounding) - static_cast<std::size_t>(Class::kFlipAZero)].fetch_add(1);
        if (!flagged_for(j, b) && unflagged.fetch_add(1) < 10) {
          std::lock_guard<std::mutex> lk(print);
          dump(v, prof, (std::string("FLIP NOT FLAGGED: ") + oracle::class_name(j.rounding) + " -- " + b.describe()).c_str());
        }
      }
    }
    std::lock_guard<std::mutex> lk(st.m);
    for (int f = 0; f < kFamilyCount; ++f) {
      st.vectors[f] += loc.vectors[f], st.flagged[f] += loc.flagged[f], st.flips[f] += loc.flips[f];
      for (int k = 0; k < kFields; ++k) {
        Cell& cell = st.cells[f][k];
        cell.zero_observed += loc.zero[f][k], cell.unbounded += loc.unb[f][k], cell.checked += loc.chk[f][k];
        cell.ratios.insert(cell.ratios.end(), loc.ratios[f][k].begin(), loc.ratios[f][k].end());
      }
    }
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
  std::printf("\nbound / observed error (median, p99) per family and field; n = samples with observed > 0;\n"
              "'exact' = fields where the kernel's value was exact (observed 0), 'inf' = no finite bound\n\n");
  std::printf("%-15s %-7s %10s %10s %9s %8s %7s\n", "family", "field", "median", "p99", "n", "exact", "inf");
  for (int f = 0; f < kFamilyCount; ++f) {
    for (int k = 0; k < kFields; ++k) {
      Cell& c = st.cells[f][k];
      if (c.checked == 0) continue;
      const double med = quantile(c.ratios, 0.5), p99 = quantile(c.ratios, 0.99);
      std::printf("%-15s %-7s %10.4g %10.4g %9zu %8llu %7llu\n", family_name(static_cast<Family>(f)), kFieldNames[k],
                  med, p99, c.ratios.size(), static_cast<unsigned long long>(c.zero_observed),
                  static_cast<unsigned long long>(c.unbounded));
      if (well_conditioned(static_cast<Family>(f)) && c.ratios.size() > 100) {
        EXPECT_LT(med, 10.0) << family_name(static_cast<Family>(f)) << " " << kFieldNames[k];
        // The enclosure's half width is a few 2^-50 of the terms' magnitudes,
        // the typical error a fraction of 2^-24 of them.
        if (method == oracle::BoundMethod::kEnclosure) {
          EXPECT_LT(med, 1.0 + 1e-6) << family_name(static_cast<Family>(f)) << " " << kFieldNames[k];
        }
      }
    }
  }
  std::printf("\n%-15s %9s %12s %8s\n", "family", "vectors", "any at risk", "flips");
  for (int f = 0; f < kFamilyCount; ++f)
    std::printf("%-15s %9llu %11.2f%% %8llu\n", family_name(static_cast<Family>(f)),
                static_cast<unsigned long long>(st.vectors[f]),
                100.0 * static_cast<double>(st.flagged[f]) / static_cast<double>(std::max<std::uint64_t>(1, st.vectors[f])),
                static_cast<unsigned long long>(st.flips[f]));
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
