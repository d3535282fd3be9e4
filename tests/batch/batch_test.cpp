// The batch core (core/batch.hpp) against core::evaluate, word for word:
// every vector of the default set, under the 24 profile corners (read
// int32 | lp64 with an even and an odd word beyond, sub, nan, eps), on every
// SIMD target compiled in and supported here, through both batch paths
// (calls sharing a scene, calls with quadrics of their own) and on threads.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

#include "quadcheck/core/batch.hpp"
#include "quadcheck/core/float_bits.hpp"
#include "quadcheck/vectors/generate.hpp"

namespace qc = quadcheck::core;
namespace qv = quadcheck::vectors;

namespace {

std::vector<qc::Profile> profile_corners() {
  std::vector<qc::Profile> ps;
  for (int r = 0; r < 3; ++r)
    for (auto sub : {qc::Subnormals::kIeee, qc::Subnormals::kFlushToZero})
      for (auto nan : {qc::NanMode::kX86, qc::NanMode::kCanonical})
        for (auto eps : {qc::EpsCompare::kDouble, qc::EpsCompare::kFloat}) {
          qc::Profile p;
          p.read = r == 0 ? qc::InvSqrtRead::kInt32 : qc::InvSqrtRead::kLp64;
          p.beyond = r == 2 ? 1u : 0x3FC00000u;
          p.sub = sub;
          p.nan = nan;
          p.eps = eps;
          ps.push_back(p);
        }
  return ps;
}

std::string hex_words(const qc::Output& o) {
  std::string s = qc::status_name(o.status);
  char b[12];
  for (float w : o.words) std::snprintf(b, sizeof b, " %08X", qc::bits(w)), s += b;
  return s;
}

// Counts the calls whose batch output differs from the scalar one; reports the first few.
std::size_t compare(const std::vector<qc::KernelInput>& in, const std::vector<qc::Output>& got,
                    const qc::Profile& p, const std::vector<std::string>& ids, const char* what) {
  std::size_t bad = 0;
  for (std::size_t i = 0; i < in.size(); ++i) {
    const qc::Output want = qc::evaluate(in[i], p);
    const std::string a = hex_words(want), b = hex_words(got[i]);
    if (a != b && ++bad <= 3)
      ADD_FAILURE() << what << " " << qc::to_spec(p) << " target " << qc::batch_target() << " " << ids[i]
                    << "\n  scalar " << a << "\n  batch  " << b;
  }
  return bad;
}

struct DefaultSet {
  std::vector<qv::Vector> vs;
  std::vector<qc::KernelInput> in;
  std::vector<std::string> ids;
  DefaultSet() {
    qv::families()[0].generate(qv::GenOptions{}, [&](const qv::Vector& v) { vs.push_back(v); });
    for (const auto& v : vs) in.push_back(v.input()), ids.push_back(v.id);
  }
};
const DefaultSet& default_set() {
  static const DefaultSet s;
  return s;
}

class Targets : public ::testing::Test {
 protected:
  void TearDown() override { qc::force_batch_target(0); }
};

}  // namespace

// This CPU runs the best target compiled in; the scalar fallback is always there.
TEST_F(Targets, DispatchAndFallback) {
  const auto ts = qc::batch_targets();
  ASSERT_FALSE(ts.empty());
  bool emu = false;
  for (auto t : ts) emu |= std::string(qc::batch_target_name(t)) == "EMU128" || std::string(qc::batch_target_name(t)) == "SCALAR";
  EXPECT_TRUE(emu) << "the scalar fallback is compiled in";
  EXPECT_EQ(std::string(qc::batch_target()), qc::batch_target_name(ts.front()));
  for (auto t : ts) {
    qc::force_batch_target(t);
    EXPECT_EQ(std::string(qc::batch_target()), qc::batch_target_name(t));
  }
}

// The whole default set, every profile corner, every target, both paths.
TEST_F(Targets, DefaultSetEveryProfileEveryTarget) {
  const auto& ds = default_set();
  ASSERT_GT(ds.in.size(), 2000u);
  std::vector<qc::Output> out(ds.in.size());
  for (auto t : qc::batch_targets()) {
    qc::force_batch_target(t);
    for (const auto& p : profile_corners()) {
      // As the file comes: camera scenes share their quadrics (evaluate_rays), the rest staged.
      qc::evaluate_batch(ds.in, p, out);
      EXPECT_EQ(compare(ds.in, out, p, ds.ids, "batch"), 0u);
      // One call at a time: every call staged, alone in its lanes.
      for (std::size_t i = 0; i < ds.in.size(); ++i) qc::evaluate_batch({&ds.in[i], 1}, p, {&out[i], 1});
      EXPECT_EQ(compare(ds.in, out, p, ds.ids, "single"), 0u);
    }
  }
}

// Threads change nothing; nor does hoisting C for a shared origin, nor
// skipping quadrics by the certified bound.
TEST(Batch, ThreadsAndHoisting) {
  const auto& ds = default_set();
  const qc::Profile p = *qc::find_preset("hw-ftz");
  std::vector<qc::Output> one(ds.in.size()), three(ds.in.size());
  qc::evaluate_batch(ds.in, p, one);
  qc::evaluate_batch(ds.in, p, three, 3);
  for (std::size_t i = 0; i < ds.in.size(); ++i) EXPECT_EQ(hex_words(one[i]), hex_words(three[i])) << ds.ids[i];

  // scene-a: one origin, one set of quadrics, 400 rays.
  std::vector<qc::Ray> rays;
  std::size_t first = ds.in.size();
  for (std::size_t i = 0; i < ds.in.size(); ++i)
    if (ds.ids[i].rfind("scene-a/", 0) == 0) {
      if (first == ds.in.size()) first = i;
      rays.push_back(ds.in[i].ray);
    }
  ASSERT_EQ(rays.size(), 400u);
  const qc::KernelInput& k = ds.in[first];
  for (const auto& prof : profile_corners())
    for (int mode = 0; mode < 3; ++mode) {  // not hoisted; hoisted; hoisted and skipping
      const bool hoist = mode > 0, skip = mode == 2;
      std::vector<qc::Output> out(rays.size());
      qc::BatchStats st;
      qc::evaluate_rays(k.out_init, k.num_quads, k.coeffs, rays, prof, out, qc::BatchOptions{hoist, true, skip, skip},
                        &st);
      EXPECT_EQ(st.tests, rays.size() * static_cast<std::size_t>(k.num_quads));
      EXPECT_EQ(st.hoisted, hoist ? st.tests : 0u);
      // scene-a's camera misses most of its quadrics with most rays: the bound skips some
      if (skip) EXPECT_GT(st.skipped, 0u) << qc::to_spec(prof);
      else EXPECT_EQ(st.skipped + st.beaten, 0u);
      for (std::size_t i = 0; i < rays.size(); ++i) {
        const qc::Output want = qc::evaluate(qc::KernelInput{k.out_init, rays[i], k.num_quads, k.coeffs}, prof);
        ASSERT_EQ(hex_words(out[i]), hex_words(want)) << qc::to_spec(prof) << " ray " << i << " mode " << mode;
      }
    }
}

// A camera (20x20 rays from the origin) whose every ray hits a sphere
// (quadric 0, t about 5) in front of 49 others: 42 larger ones that every
// ray would also hit (centres 30-71 along z, radii 3/4 of that), which the
// miss bound cannot skip, and 7 small ones. With skipping, each of the 49 is
// left out for each ray, before computing by the miss bound or after A, B
// and disc because its roots cannot beat t = 5 (BatchStats::beaten); the
// words equal the scalar model's, and those without skipping, under every
// profile corner and target. With the front sphere last, the others come
// first and fewer than one test per ray is beaten: the same words again.
// And the staged path (calls with quadrics of their own) beats most tests.
TEST_F(Targets, HiddenQuadricsCannotBeatTheNearestHit) {
  std::vector<float> coeffs{1, 0, 0, 0, 1, 0, 0, 1, -10, 75};  // centre (0, 0, 10), radius 5
  for (int k = 0; k < 49; ++k) {
    const float cx = k < 42 ? 0.0F : static_cast<float>((k - 45) * 2), cz = 30.0F + static_cast<float>(k);
    const float r2 = k < 42 ? 0.5625F * cz * cz : 1.0F;
    for (float w : {1.0F, 0.0F, 0.0F, -cx, 1.0F, 0.0F, 0.0F, 1.0F, -cz, cx * cx + cz * cz - r2}) coeffs.push_back(w);
  }
  std::vector<float> reversed;
  for (int x = 49; x >= 0; --x)
    reversed.insert(reversed.end(), coeffs.begin() + x * 10, coeffs.begin() + x * 10 + 10);
  std::vector<qc::Ray> rays;
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 20; ++j)
      rays.push_back({{0, 0, 0}, {-0.2F + 0.02F * static_cast<float>(j), -0.2F + 0.02F * static_cast<float>(i), 1}});
  const std::size_t rear = rays.size() * 49;
  for (auto t : qc::batch_targets()) {
    qc::force_batch_target(t);
    for (const auto& p : profile_corners())
      for (int order = 0; order < 2; ++order) {
        const std::vector<float>& c = order == 0 ? coeffs : reversed;
        std::vector<qc::Output> on(rays.size()), off(rays.size());
        qc::BatchStats st;
        qc::evaluate_rays({}, 50, c, rays, p, on, {}, &st);
        qc::evaluate_rays({}, 50, c, rays, p, off, qc::BatchOptions{true, true, false, false});
        if (order == 0) {
          EXPECT_GE(st.beaten, rays.size() * 42) << qc::to_spec(p);
          EXPECT_EQ(st.skipped + st.beaten, rear) << qc::to_spec(p) << " target " << qc::batch_target();
        } else {  // the near spheres come last: fewer than one test per ray is beaten
          EXPECT_LT(st.beaten, rays.size()) << qc::to_spec(p) << " target " << qc::batch_target();
        }
        for (std::size_t i = 0; i < rays.size(); ++i) {
          const qc::Output want = qc::evaluate(qc::KernelInput{{}, rays[i], 50, c}, p);
          ASSERT_TRUE(want.hit());
          ASSERT_EQ(hex_words(on[i]), hex_words(want)) << qc::to_spec(p) << " ray " << i << " order " << order;
          ASSERT_EQ(hex_words(off[i]), hex_words(want)) << qc::to_spec(p) << " ray " << i << " order " << order;
        }
      }
    // The staged path: the same rays as calls of their own, the scene and
    // its mirror image (x -> -x) taking turns so that no two neighbours
    // share a scene; 0-49 quadrics each (a lane whose quadrics are done
    // counts as hit).
    std::vector<float> mirrored = coeffs;
    for (std::size_t x = 0; x < 50; ++x) mirrored[x * 10 + 3] = -mirrored[x * 10 + 3];  // d: the x-linear term
    std::vector<qc::KernelInput> calls;
    for (std::size_t i = 0; i < rays.size(); ++i)
      calls.push_back(qc::KernelInput{{}, rays[i], static_cast<std::int32_t>(i % 7 == 6 ? i % 50 : 50),
                                      i % 2 ? mirrored : coeffs});
    for (const auto& p : profile_corners()) {
      std::vector<qc::Output> on(calls.size()), off(calls.size());
      qc::BatchStats st;
      qc::evaluate_batch(calls, p, on, 1, {}, &st);
      qc::evaluate_batch(calls, p, off, 1, qc::BatchOptions{true, true, false, false});
      EXPECT_GT(st.beaten, st.tests / 2) << qc::to_spec(p) << " target " << qc::batch_target();
      for (std::size_t i = 0; i < calls.size(); ++i) {
        const qc::Output want = qc::evaluate(calls[i], p);
        ASSERT_EQ(hex_words(on[i]), hex_words(want)) << qc::to_spec(p) << " staged call " << i;
        ASSERT_EQ(hex_words(off[i]), hex_words(want)) << qc::to_spec(p) << " staged call " << i;
      }
    }
  }
}

// t1 at and around float(0.0008), where eps=double and eps=float differ: the
// planes z = 0 and z = t (z^2 - t z = 0) seen from the origin along +z give
// A = 1, B = -t, C = 0, so t0 = 0 and t1 = t exactly.
TEST_F(Targets, EpsilonEdgeOfTheFarRoot) {
  std::vector<std::vector<float>> coeffs;
  std::vector<qc::KernelInput> in;
  for (int k = -3; k <= 3; ++k) {
    const float t = qc::from_bits(static_cast<std::uint32_t>(static_cast<std::int64_t>(qc::bits(qc::kEpsilonAsFloat)) + k));
    coeffs.push_back({0, 0, 0, 0, 0, 0, 0, 1, -t / 2, 0});
  }
  for (int rep = 0; rep < 2; ++rep)  // staged (one each) and shared (runs of 4+)
    for (const auto& c : coeffs)
      for (int r = 0; r < (rep ? 5 : 1); ++r) in.push_back(qc::KernelInput{{}, {{0, 0, 0}, {0, 0, 1}}, 1, c});
  std::vector<std::string> ids(in.size(), "epsilon-edge");
  std::vector<qc::Output> out(in.size());
  std::size_t hits = 0;
  for (auto t : qc::batch_targets()) {
    qc::force_batch_target(t);
    for (const auto& p : profile_corners()) {
      qc::evaluate_batch(in, p, out);
      EXPECT_EQ(compare(in, out, p, ids, "epsilon"), 0u);
      for (const auto& o : out) hits += o.hit();
    }
  }
  EXPECT_GT(hits, 0u);
}

// A hit whose normal is NaN: the unit sphere at (0, 0, 0) scaled by 1e21,
// seen from (0, 0, -5) along (0, 0, 1e-5): t = 4e5, the half gradient
// (0, 0, -1e21), its squared norm overflows, 0 * -inf. The NaN's encoding is
// the profile's (0x7FC00000 under nan=canonical, not the host's).
TEST_F(Targets, NanNormalTakesTheProfilesEncoding) {
  const float s = 1e21F;
  const std::vector<float> c{s, 0, 0, 0, s, 0, 0, s, 0, -s};
  std::vector<qc::KernelInput> in(6, qc::KernelInput{{}, {{0, 0, -5}, {0, 0, 1e-5F}}, 1, c});
  std::vector<std::string> ids(in.size(), "nan-normal");
  std::vector<qc::Output> out(in.size());
  for (auto t : qc::batch_targets()) {
    qc::force_batch_target(t);
    for (const auto& p : profile_corners()) {
      const qc::Output want = qc::evaluate(in[0], p);
      ASSERT_TRUE(want.hit());
      ASSERT_TRUE(qc::is_nan(want.words[4]));
      qc::evaluate_batch(in, p, out);  // shared
      EXPECT_EQ(compare(in, out, p, ids, "nan-normal shared"), 0u);
      qc::evaluate_batch({in.data(), 1}, p, {out.data(), 1});  // staged
      EXPECT_EQ(compare({in[0]}, {out[0]}, p, ids, "nan-normal staged"), 0u);
    }
  }
}
