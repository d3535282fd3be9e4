// proptests: RapidCheck properties of the oracle, the core model and the
// vector format (docs/properties.md).
//
// QC_PROP(Suite, Name, Cases, (args)) defines a GoogleTest test that checks a
// RapidCheck property with Cases * QUADCHECK_SCALE cases (unless RC_PARAMS
// sets max_success itself). A failure message carries RapidCheck's minimal
// counterexample (vectors shown as their file line, every float in hex bits
// and %a) and the line to reproduce it: RC_PARAMS="reproduce=...".
//
// QUADCHECK_PROP_UNGUARDED=1 drops the guards of the kernel-invariance
// properties (which exclude the inputs where the kernel is known not to be
// invariant), so the search finds and shrinks those counterexamples again.
#pragma once

#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/detail/TestListenerAdapter.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iomanip>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include "quadcheck/core/float_bits.hpp"
#include "quadcheck/core/kernel.hpp"
#include "quadcheck/vectors/generate.hpp"
#include "quadcheck/vectors/io.hpp"
#include "quadcheck/vectors/vector.hpp"

namespace quadcheck::vectors {
// RapidCheck finds this by argument-dependent lookup: a vector is shown as its
// line in the vector format (exact bits) and every float as %a.
inline void showValue(const Vector& v, std::ostream& os) {
  os << format_vector_line(v) << "\n    ray (%a):";
  char buf[40];
  for (float x : v.ray.origin) std::snprintf(buf, sizeof buf, " %a", static_cast<double>(x)), os << buf;
  for (float x : v.ray.direction) std::snprintf(buf, sizeof buf, " %a", static_cast<double>(x)), os << buf;
  for (std::size_t q = 0; q < v.quads.size(); ++q) {
    os << "\n    quad " << q << " (%a):";
    for (float x : v.quads[q]) std::snprintf(buf, sizeof buf, " %a", static_cast<double>(x)), os << buf;
  }
}
}  // namespace quadcheck::vectors

namespace quadcheck::proptest {

namespace qv = quadcheck::vectors;

inline double scale_factor() {
  const char* s = std::getenv("QUADCHECK_SCALE");
  if (!s || !*s) return 1.0;
  const double x = std::strtod(s, nullptr);
  return x > 0 ? x : 1.0;
}
inline bool unguarded() {
  const char* s = std::getenv("QUADCHECK_PROP_UNGUARDED");
  return s && std::strcmp(s, "1") == 0;
}

// Runs the property until `cases` cases pass. A case that fails an RC_PRE
// is discarded and does not count; RapidCheck gives up, and the test fails,
// once the discards exceed max_discard_ratio times `cases`: at least
// 1 / (1 + max_discard_ratio) of the generated cases reach the assertions.
// The share that did is printed ("N cases passed, D discarded").
template <typename Fn>
void run_property(Fn&& fn, int cases, int max_discard_ratio = 10) {
  using namespace rc::detail;
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  TestMetadata md;
  md.id = std::string(info->test_suite_name()) + "/" + info->name();
  md.description = info->name();
  const Configuration& cfg = configuration();
  TestParams params = cfg.testParams;
  const char* env = std::getenv("RC_PARAMS");
  if (!(env && std::strstr(env, "max_success")))
    params.maxSuccess = std::max(1, static_cast<int>(std::lround(cases * scale_factor())));
  params.maxDiscardRatio = max_discard_ratio;
  TestListenerAdapter listener;
  long calls = 0;  // every generated case, discarded or not (no shrinking on success)
  const TestResult result = checkTestable([&]() { ++calls; fn(); }, md, params, listener, cfg.reproduce);
  std::ostringstream ss;
  printResultMessage(result, ss);
  if (result.template is<SuccessResult>()) {
    const int n = result.template get<SuccessResult>().numSuccess;
    ::testing::Test::RecordProperty("cases", n);
    const long discarded = calls - n;
    ::testing::Test::RecordProperty("discarded", static_cast<int>(discarded));
    std::printf("%s: %d cases passed, %ld discarded (%.1f%% reached the assertions)\n", md.id.c_str(), n, discarded,
                100.0 * n / static_cast<double>(std::max(1L, calls)));
    // The RC_TAG / RC_CLASSIFY distribution, most frequent first.
    const auto& dist = result.template get<SuccessResult>().distribution;
    std::vector<std::pair<int, std::string>> rows;
    for (const auto& [tags, count] : dist) {
      if (tags.empty()) continue;
      std::string t;
      for (const auto& tag : tags) t += (t.empty() ? "" : ", ") + tag;
      rows.emplace_back(count, t);
    }
    std::sort(rows.rbegin(), rows.rend());
    for (const auto& [count, t] : rows) std::printf("  %6.2f%% %s\n", 100.0 * count / std::max(1, n), t.c_str());
    return;
  }
  if (result.template is<FailureResult>()) {
    Configuration rep;
    rep.reproduce[md.id] = result.template get<FailureResult>().reproduce;
    ss << "\nReproduce with: RC_PARAMS=\"" << configToMinimalString(rep) << "\"";
  }
  FAIL() << ss.str();
}

#define QC_PROP(Suite, Name, Cases, ArgList)                                              \
  void qc_prop_##Suite##_##Name ArgList;                                                  \
  TEST(Suite, Name) { ::quadcheck::proptest::run_property(&qc_prop_##Suite##_##Name, Cases); } \
  void qc_prop_##Suite##_##Name ArgList

// The same with a stricter bound on discards (RC_PRE): the property fails
// unless at least 1 / (1 + MaxDiscardRatio) of its cases reach the assertions.
#define QC_PROP_PRE(Suite, Name, Cases, MaxDiscardRatio, ArgList)                                           \
  void qc_prop_##Suite##_##Name ArgList;                                                                   \
  TEST(Suite, Name) {                                                                                      \
    ::quadcheck::proptest::run_property(&qc_prop_##Suite##_##Name, Cases, MaxDiscardRatio);                \
  }                                                                                                        \
  void qc_prop_##Suite##_##Name ArgList

// ---- Exact values in logs ------------------------------------------------------

inline std::string hex(float x) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "0x%08X (%a)", core::bits(x), static_cast<double>(x));
  return buf;
}
inline std::string words_hex(const core::Words8& w) {
  std::string s;
  for (float x : w) s += qv::format_bits(core::bits(x)) + " ";
  return s;
}

// ---- Generators ----------------------------------------------------------------

// One float: a special value, a neighbour of one, a random bit pattern, or a
// short dyadic (most shrink towards +0).
inline rc::Gen<float> gen_float_any() {
  const auto specials = core::special_floats();
  return rc::gen::oneOf(
      rc::gen::map(rc::gen::inRange<std::size_t>(0, specials.size()),
                   [specials](std::size_t k) { return core::from_bits(specials[k].bits); }),
      rc::gen::map(rc::gen::pair(rc::gen::inRange<std::size_t>(0, specials.size()), rc::gen::inRange(-4, 5)),
                   [specials](const std::pair<std::size_t, int>& p) {
                     return core::step_ulps(core::from_bits(specials[p.first].bits), p.second);
                   }),
      rc::gen::map(rc::gen::arbitrary<std::uint32_t>(), [](std::uint32_t u) { return core::from_bits(u); }),
      rc::gen::map(rc::gen::inRange(-64, 65), [](int k) { return static_cast<float>(k) / 8.0F; }));
}

// Small integer coefficients: random integer matrices or spheres with an
// integer centre and r^2 (so scaling and translating them stays exact).
inline rc::Gen<qv::Coeffs> gen_int_quadric() {
  auto raw = rc::gen::map(rc::gen::container<std::vector<int>>(10, rc::gen::inRange(-4, 5)), [](const std::vector<int>& k) {
    qv::Coeffs c{};
    for (std::size_t i = 0; i < 10; ++i) c[i] = static_cast<float>(k[i]);
    return c;
  });
  auto sph = rc::gen::map(rc::gen::container<std::vector<int>>(4, rc::gen::inRange(-3, 4)), [](const std::vector<int>& k) {
    const int r2 = k[3] * k[3] + 1;
    return qv::Coeffs{1, 0, 0, static_cast<float>(-k[0]), 1, 0, static_cast<float>(-k[1]), 1, static_cast<float>(-k[2]),
                      static_cast<float>(k[0] * k[0] + k[1] * k[1] + k[2] * k[2] - r2)};
  });
  return rc::gen::oneOf(sph, raw);
}

// A ray with origin components k/8 (|k| <= 64) and small integer directions.
inline rc::Gen<core::Ray> gen_dyadic_ray() {
  return rc::gen::map(
      rc::gen::pair(rc::gen::container<std::vector<int>>(3, rc::gen::inRange(-64, 65)),
                    rc::gen::suchThat(rc::gen::container<std::vector<int>>(3, rc::gen::inRange(-4, 5)),
                                      [](const std::vector<int>& d) { return d[0] != 0 || d[1] != 0 || d[2] != 0; })),
      [](const std::pair<std::vector<int>, std::vector<int>>& p) {
        core::Ray r;
        for (std::size_t k = 0; k < 3; ++k) {
          r.origin[k] = static_cast<float>(p.first[k]) / 8.0F;
          r.direction[k] = static_cast<float>(p.second[k]);
        }
        return r;
      });
}

inline qv::Vector assemble(const core::Ray& r, std::vector<qv::Coeffs> q) {
  qv::Vector v;
  v.id = "p";
  v.ray = r;
  v.num_quads = static_cast<std::int32_t>(q.size());
  v.quads = std::move(q);
  return v;
}

inline rc::Gen<qv::Vector> gen_int_vector(int max_quads) {
  return rc::gen::mapcat(rc::gen::inRange(1, max_quads + 1), [](int n) {
    return rc::gen::map(rc::gen::pair(gen_dyadic_ray(), rc::gen::container<std::vector<qv::Coeffs>>(
                                                            static_cast<std::size_t>(n), gen_int_quadric())),
                        [](const std::pair<core::Ray, std::vector<qv::Coeffs>>& p) { return assemble(p.first, p.second); });
  });
}

// One vector of the vectors/ generators: family (or mixed), ray kind, seed,
// quadrics per vector. Shrinks towards sphere, the first ray kind, seed 0.
inline rc::Gen<qv::Vector> gen_family_vector(std::vector<qv::RayKind> kinds, int max_quads = 4) {
  const auto nk = static_cast<int>(qv::quadric_kinds().size());
  return rc::gen::map(
      rc::gen::tuple(rc::gen::inRange(0, nk + 1), rc::gen::inRange<std::size_t>(0, kinds.size()),
                     rc::gen::arbitrary<std::uint64_t>(), rc::gen::inRange(1, max_quads + 1)),
      [kinds, nk](const std::tuple<int, std::size_t, std::uint64_t, int>& t) {
        qv::GenOptions opt;
        opt.seed = std::get<2>(t);
        opt.rays = std::string(qv::ray_kinds()[static_cast<std::size_t>(kinds[std::get<1>(t)])].name);
        opt.count = 1;
        opt.quads_per_vector = std::get<3>(t);
        const int k = std::get<0>(t);
        const auto kind = static_cast<qv::QuadricKind>(k);
        qv::Vector out;
        qv::generate_surfaces(k < nk ? &kind : nullptr, opt, [&](const qv::Vector& v) { out = v; });
        return out;
      });
}

inline std::vector<qv::RayKind> finite_ray_kinds() {
  using K = qv::RayKind;
  return {K::kGrazing, K::kSecondary, K::kAsymptotic, K::kEpsilon, K::kScaled, K::kCamera};
}
inline std::vector<qv::RayKind> all_ray_kinds() {
  using K = qv::RayKind;
  return {K::kGrazing, K::kSecondary, K::kAsymptotic, K::kEpsilon, K::kScaled, K::kCamera, K::kSpecials};
}

// Every float of a vector from gen_float_any (domain corners, NaN, inf).
inline rc::Gen<qv::Vector> gen_bits_vector(int max_quads) {
  return rc::gen::mapcat(rc::gen::inRange(0, max_quads + 1), [](int n) {
    return rc::gen::map(rc::gen::container<std::vector<float>>(static_cast<std::size_t>(6 + 10 * n), gen_float_any()),
                        [n](const std::vector<float>& f) {
                          core::Ray r;
                          for (std::size_t k = 0; k < 3; ++k) r.origin[k] = f[k], r.direction[k] = f[3 + k];
                          std::vector<qv::Coeffs> q(static_cast<std::size_t>(n));
                          for (std::size_t i = 0; i < q.size(); ++i)
                            for (std::size_t k = 0; k < 10; ++k) q[i][k] = f[6 + 10 * i + k];
                          return assemble(r, std::move(q));
                        });
  });
}

// ---- Helpers -------------------------------------------------------------------

inline bool all_finite(const qv::Vector& v) {
  for (float x : v.ray.origin) if (!std::isfinite(x)) return false;
  for (float x : v.ray.direction) if (!std::isfinite(x)) return false;
  for (const auto& q : v.quads) for (float x : q) if (!std::isfinite(x)) return false;
  return true;
}

// Multiplies every coefficient by f; false unless every product is exact in
// float (no rounding, overflow or underflow to a subnormal).
inline bool scale_coefficients_exactly(qv::Vector& v, double f) {
  for (auto& q : v.quads)
    for (auto& x : q) {
      const double p = static_cast<double>(x) * f;
      const float r = static_cast<float>(p);
      if (static_cast<double>(r) != p || !std::isfinite(r) || (r != 0 && std::fabs(r) < 0x1p-126F)) return false;
      x = r;
    }
  return true;
}

inline bool normal_or_zero(float x) { return x == 0 || (std::isfinite(x) && std::fabs(x) >= 0x1p-126F); }

// Two traced kernel runs of related inputs (one a power-of-two scaling of the
// other): every intermediate of both is 0 or a normal finite float, and zero
// in one exactly where it is zero in the other (no underflow to 0, no
// overflow, no subnormal). Then power-of-two scalings commute with every
// rounding.
inline bool both_in_normal_range(const core::Trace& ta, const core::Output& a, const core::Trace& tb,
                                 const core::Output& b) {
  // Traced values in [2^-60, 2^60] (or 0 in both), so that the untraced
  // products of two of them (B*B, 4*A*C, n_x*n_x) stay normal too.
  auto in = [](float x) { return x == 0 || (std::fabs(x) >= 0x1p-60F && std::fabs(x) <= 0x1p60F); };
  auto ok = [&](float x, float y) { return in(x) && in(y) && ((x == 0) == (y == 0)); };
  if (ta.evaluated != tb.evaluated) return false;
  for (std::size_t x = 0; x < static_cast<std::size_t>(ta.evaluated); ++x) {
    const auto &p = ta.quads[x], &q = tb.quads[x];
    if (!ok(p.A, q.A) || !ok(p.B, q.B) || !ok(p.C, q.C) || !ok(p.disc, q.disc) || !ok(p.ds, q.ds) ||
        !ok(p.t0, q.t0) || !ok(p.t1, q.t1))
      return false;
  }
  if ((ta.index >= 0) != (tb.index >= 0)) return true;  // decided differently: let the assertion see it
  if (ta.index >= 0) {
    for (std::size_t k = 0; k < 3; ++k)
      if (!ok(ta.point[k], tb.point[k]) || !ok(ta.gradient[k], tb.gradient[k])) return false;
    if (!ok(ta.norm2, tb.norm2)) return false;
    for (std::size_t k = 0; k < 8; ++k)
      if (!ok(a.words[k], b.words[k])) return false;
  }
  return true;
}

// Every nonzero input float in [2^-40, 2^40]: products of three stay normal.
inline bool inputs_moderate(const qv::Vector& v) {
  auto in = [](float x) { return x == 0 || (std::fabs(x) >= 0x1p-40F && std::fabs(x) <= 0x1p40F); };
  for (float x : v.ray.origin) if (!in(x)) return false;
  for (float x : v.ray.direction) if (!in(x)) return false;
  for (const auto& q : v.quads) for (float x : q) if (!in(x)) return false;
  return true;
}

inline core::Output run(const qv::Vector& v, core::Trace* tr = nullptr) { return core::evaluate(v.input(), {}, tr); }

}  // namespace quadcheck::proptest
