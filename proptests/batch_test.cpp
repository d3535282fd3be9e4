// The batch core (core/batch.hpp) against core::evaluate, word for word, on
// random calls under random profiles and random SIMD targets
// (docs/properties.md, "Batch core").
#include "quadcheck/core/batch.hpp"
#include "quadcheck/core/skip.hpp"
#include "quadcheck/vectors/stress.hpp"
#include "support.hpp"

using namespace quadcheck;
using namespace quadcheck::proptest;

namespace {

rc::Gen<core::Profile> gen_profile() {
  return rc::gen::map(rc::gen::tuple(rc::gen::inRange(0, 2), rc::gen::arbitrary<std::uint32_t>(), rc::gen::inRange(0, 2),
                                     rc::gen::inRange(0, 2), rc::gen::inRange(0, 2)),
                      [](const std::tuple<int, std::uint32_t, int, int, int>& t) {
                        core::Profile p;
                        p.read = std::get<0>(t) ? core::InvSqrtRead::kLp64 : core::InvSqrtRead::kInt32;
                        p.beyond = std::get<1>(t);
                        p.sub = std::get<2>(t) ? core::Subnormals::kFlushToZero : core::Subnormals::kIeee;
                        p.nan = std::get<3>(t) ? core::NanMode::kCanonical : core::NanMode::kX86;
                        p.eps = std::get<4>(t) ? core::EpsCompare::kFloat : core::EpsCompare::kDouble;
                        return p;
                      });
}

// A family vector with its coefficients scaled by 2^k and its direction by
// 2^-m, m about 16 for k > 40 and -10 for k < -40 (so that disc stays in
// range while the gradient's squared norm over- or underflows): NaN,
// infinite and subnormal normals, subnormal intermediates under FTZ.
rc::Gen<qv::Vector> gen_scaled_vector() {
  return rc::gen::exec([] {
    qv::Vector v = *gen_family_vector(finite_ray_kinds(), 6);
    const int k = *rc::gen::inRange(-100, 101);
    const int m = (k > 40 ? 16 : k < -40 ? -10 : 0) + *rc::gen::inRange(-2, 3);
    for (auto& q : v.quads)
      for (auto& x : q) x = static_cast<float>(std::ldexp(static_cast<double>(x), k));
    for (auto& x : v.ray.direction) x = static_cast<float>(std::ldexp(static_cast<double>(x), -m));
    return v;
  });
}

// t1 within a few ulps of float(0.0008): planes z = 0 and z = t.
rc::Gen<qv::Vector> gen_epsilon_vector() {
  return rc::gen::map(rc::gen::inRange(-3, 4), [](int k) {
    const float t = core::from_bits(static_cast<std::uint32_t>(static_cast<std::int64_t>(core::bits(core::kEpsilonAsFloat)) + k));
    core::Ray r{{0, 0, 0}, {0, 0, 1}};
    return assemble(r, {qv::Coeffs{0, 0, 0, 0, 0, 0, 0, 1, -t / 2, 0}});
  });
}

rc::Gen<qv::Vector> gen_any_vector() {
  return rc::gen::oneOf(gen_family_vector(all_ray_kinds(), 50), gen_bits_vector(6), gen_int_vector(8),
                        gen_scaled_vector(), gen_epsilon_vector());
}

std::string show(const core::Output& o) {
  std::string s = core::status_name(o.status);
  for (float w : o.words) s += " " + hex(w);
  return s;
}

// Runs on a random target; restores the normal choice.
struct OnTarget {
  explicit OnTarget(std::int64_t t) { core::force_batch_target(t); }
  ~OnTarget() { core::force_batch_target(0); }
};
rc::Gen<std::int64_t> gen_target() { return rc::gen::elementOf(core::batch_targets()); }

void check_equal(const std::vector<core::KernelInput>& in, const std::vector<core::Output>& got, const core::Profile& p) {
  for (std::size_t i = 0; i < in.size(); ++i) {
    const core::Output want = core::evaluate(in[i], p);
    RC_LOG() << "call " << i << " profile " << core::to_spec(p) << " target " << core::batch_target() << "\n";
    RC_ASSERT(show(got[i]) == show(want));
  }
}

}  // namespace

// Calls with quadrics of their own, and runs of calls sharing a scene (the
// same quadrics with other rays), in one batch.
QC_PROP(BatchCore, EqualsScalarWordForWord, 1500, ()) {
  const OnTarget target(*gen_target());
  const core::Profile p = *gen_profile();
  auto vs = *rc::gen::container<std::vector<qv::Vector>>(gen_any_vector());
  RC_PRE(!vs.empty());
  const std::size_t share = *rc::gen::inRange<std::size_t>(0, vs.size());
  const int extra = *rc::gen::inRange(0, 40);
  for (int k = 0; k < extra; ++k) {  // more rays through vector `share`'s scene, right after it
    qv::Vector v = vs[share];
    v.ray = (*gen_any_vector()).ray;
    vs.insert(vs.begin() + static_cast<std::ptrdiff_t>(share) + 1, v);
  }
  std::vector<core::KernelInput> in;
  for (const auto& v : vs) in.push_back(v.input());
  std::vector<core::Output> got(in.size());
  core::evaluate_batch(in, p, got, *rc::gen::inRange(1u, 4u));
  check_equal(in, got, p);
}

// One scene and a camera's rays (one origin): hoisting C changes no word.
QC_PROP(BatchCore, HoistingChangesNoWord, 200, ()) {
  const OnTarget target(*gen_target());
  const core::Profile p = *gen_profile();
  const qv::Vector base = *rc::gen::oneOf(gen_family_vector(all_ray_kinds(), 50), gen_scaled_vector(), gen_bits_vector(4));
  const int n = *rc::gen::inRange(1, 70);
  std::vector<core::Ray> rays;
  for (int k = 0; k < n; ++k) {
    core::Ray r = base.ray;
    r.direction = (*gen_any_vector()).ray.direction;
    rays.push_back(r);
  }
  std::vector<core::Output> hoisted(rays.size()), plain(rays.size());
  const core::KernelInput k = base.input();
  core::BatchStats st;
  core::evaluate_rays(k.out_init, k.num_quads, k.coeffs, rays, p, hoisted, core::BatchOptions{true}, &st);
  core::evaluate_rays(k.out_init, k.num_quads, k.coeffs, rays, p, plain, core::BatchOptions{false});
  RC_CLASSIFY(st.hoisted > 0, "hoisted");
  RC_CLASSIFY(st.flushed > 0, "flushing code ran");
  std::vector<core::KernelInput> in;
  for (const auto& r : rays) in.push_back(core::KernelInput{k.out_init, r, k.num_quads, k.coeffs});
  check_equal(in, hoisted, p);
  check_equal(in, plain, p);
}

// ---- Skipping (core/skip.hpp) ------------------------------------------------

namespace {

// A sphere seen from outside and a direction at angle alpha (1 + s) from
// the line to its centre, alpha the tangent's angle, s = +-2^-k, k in
// [4, 40]: rays that graze it from either side, where the skip bound is
// closest to the kernel's disc.
struct Grazing {
  core::Ray ray;
  qv::Coeffs quad;
};
// A sphere (centre, radius) seen from an origin outside it.
struct SphereView {
  double c[3], rad, o[3];
};
rc::Gen<SphereView> gen_sphere_view() {
  return rc::gen::exec([] {
    SphereView v{{*rc::gen::inRange(-40, 41) / 4.0, *rc::gen::inRange(-40, 41) / 4.0, 4 + *rc::gen::inRange(0, 80) / 4.0},
                 0.25 + *rc::gen::inRange(0, 40) / 16.0,
                 {*rc::gen::inRange(-8, 9) / 8.0, *rc::gen::inRange(-8, 9) / 8.0, 0}};
    return v;
  });
}
// The ray from v's origin at angle alpha (1 + s) from the line to the
// centre (alpha: the tangent's), turned by th about that line.
Grazing grazing_ray(const SphereView& v, double s, double th) {
  const double wx = v.c[0] - v.o[0], wy = v.c[1] - v.o[1], wz = v.c[2] - v.o[2];
  const double dist = std::sqrt(wx * wx + wy * wy + wz * wz);
  const double alpha = std::asin(std::min(1.0, v.rad / dist)) * (1 + s);
  double ax = 1, ay = 0, az = 0;  // u, v': unit vectors perpendicular to w
  if (std::fabs(wx) > std::fabs(wz)) ax = 0, az = 1;
  double ux = wy * az - wz * ay, uy = wz * ax - wx * az, uz = wx * ay - wy * ax;
  const double un = std::sqrt(ux * ux + uy * uy + uz * uz);
  ux /= un, uy /= un, uz /= un;
  const double vx = (wy * uz - wz * uy) / dist, vy = (wz * ux - wx * uz) / dist, vz = (wx * uy - wy * ux) / dist;
  const double px = std::cos(th) * ux + std::sin(th) * vx, py = std::cos(th) * uy + std::sin(th) * vy,
               pz = std::cos(th) * uz + std::sin(th) * vz;
  const double ca = std::cos(alpha), sa = std::sin(alpha);
  Grazing g;
  g.ray.origin = {static_cast<float>(v.o[0]), static_cast<float>(v.o[1]), static_cast<float>(v.o[2])};
  g.ray.direction = {static_cast<float>(ca * wx / dist + sa * px), static_cast<float>(ca * wy / dist + sa * py),
                     static_cast<float>(ca * wz / dist + sa * pz)};
  const double cx = v.c[0], cy = v.c[1], cz = v.c[2];
  g.quad = {1, 0, 0, static_cast<float>(-cx), 1, 0, static_cast<float>(-cy), 1, static_cast<float>(-cz),
            static_cast<float>(cx * cx + cy * cy + cz * cz - v.rad * v.rad)};
  return g;
}
// s = +-2^-k, k in [kmin, kmax] (+ only if `outside`), any turn.
rc::Gen<double> gen_tangent_offset(int kmin, int kmax, bool outside) {
  return rc::gen::exec([=] {
    return std::ldexp(outside ? 1.0 : *rc::gen::element(-1.0, 1.0), -*rc::gen::inRange(kmin, kmax + 1));
  });
}
rc::Gen<Grazing> gen_grazing(int kmin = 4, int kmax = 40, bool outside = false) {
  return rc::gen::exec([=] {
    const SphereView v = *gen_sphere_view();
    return grazing_ray(v, *gen_tangent_offset(kmin, kmax, outside), *rc::gen::inRange(0, 628) / 100.0);
  });
}

// What the kernel does with one quadric for one ray under p (its trace, and
// the traced branch).
core::QuadTrace kernel_trace(const qv::Coeffs& q, const core::Ray& r, const core::Profile& p) {
  core::KernelInput in;
  in.ray = r;
  in.num_quads = 1;
  in.coeffs = q;
  core::Trace tr;
  (void)core::evaluate(in, p, &tr);
  return tr.quads[0];
}
core::Branch kernel_branch(const qv::Coeffs& q, const core::Ray& r, const core::Profile& p) {
  return kernel_trace(q, r, p).branch;
}

// skip_certified on one quadric and ray, with the inputs loaded under p and
// C from core::quadratic, as batch.cpp computes them.
bool certified(const qv::Coeffs& q, const core::Ray& r, const core::Profile& p) {
  return core::with_arith(p, [&]<typename A0>() {
    using A = typename A0::ValueOnly;
    qv::Coeffs loaded{};
    for (std::size_t k = 0; k < loaded.size(); ++k) loaded[k] = A::load(q[k]);
    const std::array<float, 3> o{A::load(r.origin[0]), A::load(r.origin[1]), A::load(r.origin[2])};
    const std::array<float, 3> d{A::load(r.direction[0]), A::load(r.direction[1]), A::load(r.direction[2])};
    const core::SkipBound b = core::skip_bound(loaded.data(), o, core::quadratic<A>(q.data(), r).C);
    return core::skip_certified(b, d);
  });
}

// A ray and its quadrics for the bounds' own properties: half of them a
// sphere and a ray grazing it (2^-4 to 2^-40 of the tangent's angle either
// side), half any vector of gen_any_vector.
rc::Gen<std::pair<core::Ray, std::vector<qv::Coeffs>>> gen_bound_case() {
  return rc::gen::exec([] {
    if (*rc::gen::inRange(0, 2) == 0) {
      const Grazing g = *gen_grazing();
      return std::pair{g.ray, std::vector<qv::Coeffs>{g.quad}};
    }
    const qv::Vector v = *gen_any_vector();
    return std::pair{v.ray, v.quads};
  });
}

}  // namespace

// The bound itself: wherever skip_certified says skip, the kernel's float
// computation takes `A == 0` or `disc < 0` for that quadric, under every
// profile; on grazing rays (either side of the tangent, 2^-4 to 2^-40 of
// its angle), family vectors, scaled and raw-bit vectors.
QC_PROP(Skip, CertifiedMeansTheKernelContinues, 3000, ()) {
  const core::Profile p = *gen_profile();
  const auto [ray, quads] = *gen_bound_case();
  int skips = 0;
  for (const auto& q : quads) {
    if (!certified(q, ray, p)) continue;
    ++skips;
    const core::Branch b = kernel_branch(q, ray, p);
    RC_LOG() << "certified, but the kernel took " << core::branch_name(b) << " under " << core::to_spec(p) << "\n";
    RC_ASSERT(b == core::Branch::kAZero || b == core::Branch::kDiscNegative);
  }
  RC_CLASSIFY(skips > 0, "certified");
}

// The bound is not vacuous (a bound that never skips would pass the
// property above): grazing rays that miss the sphere by a relative margin
// of 2^-12 (the exact disc against B^2, in double) are certified.
QC_PROP(Skip, CertifiesClearMisses, 300, ()) {
  const core::Profile p = *gen_profile();
  const Grazing g = *gen_grazing(1, 6, true);
  const auto& o = g.ray.origin;
  const auto& d = g.ray.direction;
  const auto& q = g.quad;
  const double cx = -q[3], cy = -q[6], cz = -q[8];
  const double wx = cx - o[0], wy = cy - o[1], wz = cz - o[2];
  const double dd = double(d[0]) * d[0] + double(d[1]) * d[1] + double(d[2]) * d[2];
  const double wd = wx * d[0] + wy * d[1] + wz * d[2];
  const double ww = wx * wx + wy * wy + wz * wz;
  const double k = (cx * cx + cy * cy + cz * cz) - q[9];  // radius^2
  const double disc4 = wd * wd - dd * (ww - k);            // disc / 4, exact up to double rounding
  RC_PRE(-disc4 > 0x1p-12 * dd * ww);
  RC_LOG() << "disc/4 " << disc4 << " against B^2/4 " << dd * ww << "\n";
  RC_ASSERT(certified(g.quad, g.ray, p));
}

// ---- The second skip: cannot beat the current best --------------------------

namespace {
// The kernel's 2*A (batch.cpp's two_a: an exact scaling, never flushed).
float two_a_of(const core::QuadTrace& t) { return 2.0F * t.A; }
// Candidate bests around a root t: t stepped by -8..8 ulps, t (1 +- 2^-j),
// and any positive float up to the initial t_final.
rc::Gen<float> gen_best_near(float t) {
  return rc::gen::exec([t] {
    switch (*rc::gen::inRange(0, 3)) {
      case 0: return core::from_bits(static_cast<std::uint32_t>(static_cast<std::int64_t>(core::bits(t)) +
                                                                *rc::gen::inRange(-8, 9)));
      case 1: return static_cast<float>(static_cast<double>(t) *
                                        (1 + *rc::gen::element(-1.0, 1.0) * std::ldexp(1.0, -*rc::gen::inRange(1, 30))));
      default: return core::from_bits(*rc::gen::inRange(1u, core::bits(core::kInitialTFinal) + 1));
    }
  });
}
}  // namespace

// The bound itself: wherever cannot_beat certifies a quadric against a best
// t, the kernel's t_finals[x] is 0 or >= best (so the scan's strict `<`
// cannot take it), under every profile, and without FTZ neither root is
// below best; on grazing rays (near a double root, where ds is least
// accurate), family, scaled and raw-bit vectors, with bests a few ulps
// around the smaller root.
QC_PROP(Skip, CannotBeatMeansTheScanCannotTakeIt, 3000, ()) {
  const core::Profile p = *gen_profile();
  const auto [ray, quads] = *gen_bound_case();
  int certified_count = 0;
  for (const auto& q : quads) {
    const core::QuadTrace t = kernel_trace(q, ray, p);
    if (t.branch == core::Branch::kAZero || t.branch == core::Branch::kDiscNegative) continue;
    const float lo = std::isnan(t.t0) ? t.t1 : std::isnan(t.t1) ? t.t0 : std::min(t.t0, t.t1);
    for (int k = 0; k < 8; ++k) {
      const float best = *gen_best_near(std::isfinite(lo) && lo > 0 ? lo : core::kInitialTFinal);
      if (!(best > 0 && best <= core::kInitialTFinal)) continue;
      if (!core::cannot_beat_scalar(two_a_of(t), t.B, t.disc, best)) continue;
      ++certified_count;
      RC_LOG() << "certified against " << hex(best) << ", roots " << hex(t.t0) << " " << hex(t.t1) << " (A "
               << hex(t.A) << " B " << hex(t.B) << " disc " << hex(t.disc) << ") under " << core::to_spec(p) << "\n";
      RC_ASSERT(t.t_final == 0 || !(t.t_final < best));
      if (p.sub == core::Subnormals::kIeee) {
        RC_ASSERT(!(t.t0 < best));
        RC_ASSERT(!(t.t1 < best));
      }
    }
  }
  RC_CLASSIFY(certified_count > 0, "certified");
}

// Not vacuous: a sphere in front of the origin (centre at 2-1000 along the
// z axis, radius 0.01-0.9 of that), hit near its axis, is certified against
// any best below its near root by a relative 2^-8.
QC_PROP(Skip, CannotBeatCertifiesClearCases, 300, ()) {
  const core::Profile p = *gen_profile();
  const double dist = *rc::gen::inRange(2, 1001);
  const double rad = dist * *rc::gen::inRange(1, 90) / 100.0;
  const double dz = *rc::gen::inRange(1, 9) / 4.0, off = rad / dist * dz / 200;  // within half the tangent's angle
  const core::Ray ray{{0, 0, 0},
                      {static_cast<float>(*rc::gen::inRange(-100, 101) * off),
                       static_cast<float>(*rc::gen::inRange(-100, 101) * off), static_cast<float>(dz)}};
  const qv::Coeffs q{1, 0, 0, 0, 1, 0, 0, 1, static_cast<float>(-dist), static_cast<float>(dist * dist - rad * rad)};
  const core::QuadTrace t = kernel_trace(q, ray, p);
  RC_LOG() << "branch " << core::branch_name(t.branch) << " t0 " << t.t0 << " t1 " << t.t1 << "\n";
  RC_ASSERT(t.branch == core::Branch::kNearRoot);
  const float best = static_cast<float>(static_cast<double>(t.t0) * (1 - 0x1p-8));
  RC_ASSERT(core::cannot_beat_scalar(two_a_of(t), t.B, t.disc, best));
}

// Skipped against unskipped evaluation, word for word, on every target:
// camera scenes (one origin, many rays) of family, scaled and raw-bit
// quadrics and of the stress families, with grazing rays among them; and
// grazing cameras, every ray near the tangent of one sphere.
QC_PROP(Skip, ChangesNoWord, 300, ()) {
  const OnTarget target(*gen_target());
  const core::Profile p = *gen_profile();
  qv::Vector base;
  std::vector<core::Ray> rays;
  const int kind = *rc::gen::element(0, 1, 2, 3);
  if (kind == 3) {
    // a stacked camera: a sphere, copies of it scaled by other factors (the
    // same surface, roots a few ulps apart: bests at the bound's edge), and
    // spheres behind it; rays through it and grazing it
    const SphereView v = *gen_sphere_view();
    const Grazing g0 = grazing_ray(v, 0, 0);
    base = assemble(g0.ray, {g0.quad});
    const int copies = *rc::gen::inRange(1, 8);
    for (int c = 0; c < copies; ++c) {
      qv::Coeffs q = g0.quad;
      const double f = *rc::gen::element(3.0, 0.7, 1.0 / 3, 1.1, -1.0, -2.5);
      for (auto& x : q) x = static_cast<float>(x * f);
      base.quads.push_back(q);
    }
    const int behind = *rc::gen::inRange(0, 6);
    for (int c = 0; c < behind; ++c) {
      SphereView w = v;
      for (std::size_t i = 0; i < 3; ++i) w.c[i] = v.o[i] + (v.c[i] - v.o[i]) * (1.5 + c);
      base.quads.push_back(grazing_ray(w, 0, 0).quad);
    }
    if (*rc::gen::inRange(0, 2) == 0) std::reverse(base.quads.begin(), base.quads.end());
    base.num_quads = static_cast<std::int32_t>(base.quads.size());
    const int n = *rc::gen::inRange(1, 65);
    for (int k = 0; k < n; ++k)
      rays.push_back(grazing_ray(v, *rc::gen::element(-0.9, -0.5, -0.1, 0.0) + *gen_tangent_offset(4, 40, false),
                                 *rc::gen::inRange(0, 628) / 100.0).ray);
  } else if (kind == 0) {
    // a grazing camera: spheres seen from one origin, up to 64 rays grazing
    // one of them within 2^-4 to 2^-40 of the tangent (whole vectors of lanes
    // near the bound's edge)
    const SphereView v = *gen_sphere_view();
    const int n = *rc::gen::inRange(1, 65);
    const double th0 = *rc::gen::inRange(0, 628) / 100.0;
    for (int k = 0; k < n; ++k) {
      const Grazing g = grazing_ray(v, *gen_tangent_offset(4, 40, false), th0 + 0.001 * k);
      if (k == 0) base = assemble(g.ray, {g.quad});
      rays.push_back(g.ray);
    }
    const int extra = *rc::gen::inRange(0, 4);
    for (int k = 0; k < extra; ++k) {
      SphereView w = *gen_sphere_view();
      for (std::size_t i = 0; i < 3; ++i) w.o[i] = v.o[i];
      base.quads.push_back(grazing_ray(w, 0, 0).quad);
      ++base.num_quads;
    }
  } else {
    if (kind == 1) {
      base = *rc::gen::oneOf(gen_family_vector(all_ray_kinds(), 50), gen_scaled_vector(), gen_bits_vector(4));
    } else {  // the stress families of vectors/stress.hpp
      qv::stress::Gen sg(*rc::gen::arbitrary<std::uint64_t>());
      base = sg.make(static_cast<qv::stress::Family>(*rc::gen::inRange(0, qv::stress::kFamilyCount)));
      base.num_quads = static_cast<std::int32_t>(base.quads.size());
    }
    const int n = *rc::gen::inRange(1, 70);
    for (int k = 0; k < n; ++k) {
      core::Ray r = base.ray;
      r.direction = (*rc::gen::inRange(0, 4) == 0 ? (*gen_grazing()).ray : (*gen_any_vector()).ray).direction;
      rays.push_back(r);
    }
  }
  const core::KernelInput k = base.input();
  std::vector<core::Output> skipped(rays.size()), plain(rays.size());
  core::BatchStats st;
  core::evaluate_rays(k.out_init, k.num_quads, k.coeffs, rays, p, skipped, core::BatchOptions{true, true, true}, &st);
  core::evaluate_rays(k.out_init, k.num_quads, k.coeffs, rays, p, plain, core::BatchOptions{true, true, false, false});
  RC_CLASSIFY(st.skipped > 0, "skipped some");
  RC_CLASSIFY(st.beaten > 0, "roots left out");
  RC_TAG(kind == 0 ? "grazing camera" : kind == 1 ? "generated scene" : kind == 2 ? "stress scene" : "stacked camera");
  for (std::size_t i = 0; i < rays.size(); ++i) {
    RC_LOG() << "ray " << i << " profile " << core::to_spec(p) << " target " << core::batch_target() << "\n";
    RC_ASSERT(show(skipped[i]) == show(plain[i]));
  }
  std::vector<core::KernelInput> in;
  for (const auto& r : rays) in.push_back(core::KernelInput{k.out_init, r, k.num_quads, k.coeffs});
  check_equal(in, skipped, p);
}
