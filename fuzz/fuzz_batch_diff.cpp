// fuzz/fuzz_batch_diff.cpp - the batch core (core/batch.hpp) against the
// scalar model, word for word.
//
// Feeds: one byte choosing an extra profile (vectors/from_bytes.hpp's pick_profile,
// which may read a 32-bit `beyond`), one kernel input decoded by
// vectors/from_bytes.hpp (raw bit patterns or the structure-aware builder, up to 50
// quadrics), then one byte per extra ray: further rays from the same origin
// through the same quadrics, directions stepped by that many ulps.
//
// Asserts (abort on failure), on every SIMD target compiled in and supported
// here, under the 24 profile corners (read int32 | lp64 with an even and an
// odd word beyond, sub, nan, eps) and the extra profile:
//  * evaluate_batch on the call alone (the staged path) == core::evaluate;
//  * evaluate_batch on the call and its extra rays (a run sharing a scene:
//    evaluate_rays, C hoisted for the one origin) == core::evaluate of each;
//  * evaluate_rays without hoisting == the same; so is evaluate_rays
//    hoisted without skipping (evaluate_batch skips: BatchOptions' default);
//  * the skip bound itself (core/skip.hpp): for every ray and quadric it
//    certifies, the kernel takes `A == 0` or `disc < 0`.
//  * the second bound, cannot_beat (core/skip.hpp): walking each ray's
//    scan on the kernel's trace, for every quadric it certifies against the
//    best so far, the quadric's t_finals[x] is 0 or not below that best.
// Seeds (corpus/batch_diff/): the kernel_diff seeds, each behind one
// profile byte (0-7: the five presets and the three kinds of variant).
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "fuzz_check.hpp"
#include "quadcheck/core/float_bits.hpp"
#include "quadcheck/vectors/from_bytes.hpp"
#include "quadcheck/core/batch.hpp"
#include "quadcheck/core/skip.hpp"

namespace {

namespace qf = quadcheck::fuzz;
namespace qb = quadcheck::vectors::bytes;
namespace core = quadcheck::core;

constexpr const char* kTarget = "fuzz_batch_diff";

std::string show(const core::Output& o) {
  std::string s = core::status_name(o.status);
  char b[12];
  for (float x : o.words) {
    std::snprintf(b, sizeof b, " %08X", static_cast<unsigned>(core::bits(x)));
    s += b;
  }
  return s;
}

std::vector<core::Profile> profiles(const core::Profile& extra) {
  std::vector<core::Profile> ps{extra};
  for (int r = 0; r < 3; ++r)
    for (int sub = 0; sub < 2; ++sub)
      for (int nan = 0; nan < 2; ++nan)
        for (int eps = 0; eps < 2; ++eps) {
          core::Profile p;
          p.read = r == 0 ? core::InvSqrtRead::kInt32 : core::InvSqrtRead::kLp64;
          p.beyond = r == 2 ? 1u : 0u;
          p.sub = sub ? core::Subnormals::kFlushToZero : core::Subnormals::kIeee;
          p.nan = nan ? core::NanMode::kCanonical : core::NanMode::kX86;
          p.eps = eps ? core::EpsCompare::kFloat : core::EpsCompare::kDouble;
          ps.push_back(p);
        }
  return ps;
}

void expect(const char* what, const core::Profile& p, const quadcheck::vectors::Vector& v, std::size_t ray,
            const core::Output& want, const core::Output& got) {
  if (show(want) != show(got))
    qf::fail(kTarget, std::string(what) + " under " + core::to_spec(p) + " on " + core::batch_target() +
                          ", ray " + std::to_string(ray) + "\n  scalar" + show(want) + "\n  batch " + show(got) +
                          "\n  vector " + qb::describe(v));
}

// The skip bound on each quadric of `call` for each ray, as batch.cpp
// computes it (inputs loaded under p, C by core::quadratic).
void check_skip_bound(const core::Profile& p, const quadcheck::vectors::Vector& v, const core::KernelInput& call,
                      const std::vector<core::Ray>& rays) {
  if (call.num_quads <= 0 || call.num_quads > static_cast<std::int32_t>(core::layout::kMaxQuads)) return;
  core::with_arith(p, [&]<typename A0>() {
    using A = typename A0::ValueOnly;
    for (std::int32_t x = 0; x < call.num_quads; ++x) {
      const float* q = call.coeffs.data() + static_cast<std::size_t>(x) * core::layout::kCoeffsPerQuad;
      float loaded[core::layout::kCoeffsPerQuad];
      for (std::size_t k = 0; k < core::layout::kCoeffsPerQuad; ++k) loaded[k] = A::load(q[k]);
      for (std::size_t i = 0; i < rays.size(); ++i) {
        const core::Ray& r = rays[i];
        const std::array<float, 3> o{A::load(r.origin[0]), A::load(r.origin[1]), A::load(r.origin[2])};
        const std::array<float, 3> d{A::load(r.direction[0]), A::load(r.direction[1]), A::load(r.direction[2])};
        const core::SkipBound b = core::skip_bound(loaded, o, core::quadratic<A>(q, r).C);
        if (!core::skip_certified(b, d)) continue;
        core::KernelInput one = call;
        one.ray = r;
        one.num_quads = 1;
        one.coeffs = call.coeffs.subspan(static_cast<std::size_t>(x) * core::layout::kCoeffsPerQuad,
                                         core::layout::kCoeffsPerQuad);
        core::Trace tr;
        (void)core::evaluate(one, p, &tr);
        const core::Branch br = tr.quads[0].branch;
        if (br != core::Branch::kAZero && br != core::Branch::kDiscNegative)
          qf::fail(kTarget, std::string("skip bound certified quadric ") + std::to_string(x) + " for ray " +
                                std::to_string(i) + " under " + core::to_spec(p) + ", but the kernel took " +
                                core::branch_name(br) + "\n  vector " + qb::describe(v));
      }
    }
  });
}

// The second bound (core/skip.hpp's cannot_beat) for each ray, on the
// kernel's own trace: walking the scan, wherever it certifies quadric x
// against the best so far, neither of x's roots may be below that best.
void check_cannot_beat(const core::Profile& p, const quadcheck::vectors::Vector& v, const core::KernelInput& call,
                       const std::vector<core::Ray>& rays) {
  if (call.num_quads <= 0 || call.num_quads > static_cast<std::int32_t>(core::layout::kMaxQuads)) return;
  for (std::size_t i = 0; i < rays.size(); ++i) {
    core::KernelInput one = call;
    one.ray = rays[i];
    core::Trace tr;
    (void)core::evaluate(one, p, &tr);
    float best = core::kInitialTFinal;
    for (std::int32_t x = 0; x < call.num_quads; ++x) {
      const core::QuadTrace& t = tr.quads[static_cast<std::size_t>(x)];
      if (t.branch != core::Branch::kAZero && t.branch != core::Branch::kDiscNegative &&
          core::cannot_beat_scalar(2.0F * t.A, t.B, t.disc, best) && t.t_final != 0 && t.t_final < best)
        qf::fail(kTarget, "cannot_beat certified quadric " + std::to_string(x) + " for ray " + std::to_string(i) +
                              " against " + std::to_string(best) + " under " + core::to_spec(p) +
                              ", but its candidate t is below it\n  vector " + qb::describe(v));
      if (t.t_final < best && t.t_final != 0) best = t.t_final;  // the scan's update
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  qb::Bytes in(data, size);
  const core::Profile extra = qb::pick_profile(in);
  const quadcheck::vectors::Vector v = qb::build_vector(in, core::layout::kMaxQuads);
  const core::KernelInput call = v.input();

  std::vector<core::KernelInput> run{call};
  for (int k = 0; k < 20 && in.left() > 0; ++k) {
    core::KernelInput c = call;
    const int step = in.s8();
    for (auto& x : c.ray.direction) x = core::step_ulps(x, step * (k + 1));
    run.push_back(c);
  }
  std::vector<core::Ray> rays;
  for (const auto& c : run) rays.push_back(c.ray);

  std::vector<core::Output> got(run.size()), plain(run.size()), unskipped(run.size());
  for (const auto target : core::batch_targets()) {
    core::force_batch_target(target);
    for (const auto& p : profiles(extra)) {
      std::vector<core::Output> want;
      for (const auto& c : run) want.push_back(core::evaluate(c, p));
      core::evaluate_batch({&call, 1}, p, {got.data(), 1});
      expect("staged", p, v, 0, want[0], got[0]);
      core::evaluate_batch(run, p, got);
      core::evaluate_rays(call.out_init, call.num_quads, call.coeffs, rays, p, plain, core::BatchOptions{false});
      core::evaluate_rays(call.out_init, call.num_quads, call.coeffs, rays, p, unskipped,
                          core::BatchOptions{true, true, false, false});
      for (std::size_t i = 0; i < run.size(); ++i) {
        expect("batch", p, v, i, want[i], got[i]);
        expect("rays, not hoisted", p, v, i, want[i], plain[i]);
        expect("rays, hoisted, not skipped", p, v, i, want[i], unskipped[i]);
      }
    }
  }
  core::force_batch_target(0);
  for (const auto& p : profiles(extra)) {
    check_skip_bound(p, v, call, rays);
    check_cannot_beat(p, v, call, rays);
  }
  return 0;
}
