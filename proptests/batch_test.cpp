// The batch core (core/batch.hpp) against core::evaluate, word for word, on
// random calls under random profiles and random SIMD targets
// (docs/properties.md, "Batch core").
#include "quadcheck/core/batch.hpp"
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
