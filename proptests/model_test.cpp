// The model's normal length against the inverse square root's error, the
// certified oracle path against the exact path, and the file format's
// round trip. docs/properties.md.
#include "quadcheck/oracle/oracle.hpp"
#include "support.hpp"

namespace qo = quadcheck::oracle;
using namespace quadcheck;
using namespace quadcheck::proptest;

namespace {

// docs/invsqrt.md: the exhaustive check over normal inputs.
constexpr double kInvSqrtLow = -1.7524e-3, kInvSqrtHigh = 1.35e-7;
// Rounding of |n|^2 (3 operations, ~1.5 u on 1/sqrt) and of the three
// products n * y (u on the length); u = 2^-24.
constexpr double kSlack = 4 * 0x1p-24;

// A hit whose gradient is ~2^k: coefficients scaled by 2^k and the direction
// by 2^-m, m = 16 for k > 40, -10 for k < -40, else 0 (disc ~ 2^(2k-2m) stays
// in range while |n|^2 ~ 2^2k over- or underflows; t ~ 2^m stays between the
// epsilon and the cap).
struct Scaled {
  qv::Vector v;
  int k;
};
rc::Gen<Scaled> gen_gradient_scaled() {
  return rc::gen::exec([] {
    Scaled s;
    s.v = *gen_family_vector({qv::RayKind::kGrazing, qv::RayKind::kCamera, qv::RayKind::kEpsilon}, 2);
    s.k = *rc::gen::inRange(-60, 61);  // |n|^2 ~ 4^k normal (outside: NormalLengthOutsideTheRange)
    const int m = s.k > 40 ? 16 : s.k < -40 ? -10 : 0;
    const double f = std::ldexp(1.0, s.k);
    for (auto& q : s.v.quads)
      for (auto& x : q) x = static_cast<float>(static_cast<double>(x) * f);
    for (auto& x : s.v.ray.direction) x = static_cast<float>(std::ldexp(static_cast<double>(x), -m));
    return s;
  });
}

double length(const core::Words8& w) {
  const double x = w[4], y = w[5], z = w[6];
  return std::sqrt(x * x + y * y + z * z);
}

}  // namespace

// For |n|^2 (the float the kernel passes to calcInvSqRoot) normal and finite,
// |normal| - 1 is within the inverse square root's exhaustive error range.
QC_PROP_PRE(KernelModel, NormalLengthWithinInvSqrtError, 5000, 1, ()) {
  const Scaled s = *gen_gradient_scaled();
  core::Trace tr;
  const core::Output o = run(s.v, &tr);
  RC_PRE(tr.index >= 0);
  const float n2 = tr.norm2;
  const double len = length(o.words);
  RC_LOG() << "k=" << s.k << " norm2=" << hex(n2) << " normal " << words_hex(o.words) << " |n|-1=" << std::hexfloat
           << len - 1 << "\n";
  RC_PRE(std::isfinite(n2) && n2 >= 0x1p-126F);
  RC_ASSERT(len - 1 >= kInvSqrtLow - kSlack);
  RC_ASSERT(len - 1 <= kInvSqrtHigh + kSlack);
}

// Outside that range (measured by the sweep below and documented in
// docs/properties.md): |n|^2 overflowing to inf gives a NaN or infinite
// normal; subnormal |n|^2 breaks the bit trick's estimate; |n|^2 == 0 gives
// a zero normal.
TEST(KernelModel, NormalLengthOutsideTheRange) {
  // The unit sphere hit at (0,0,-1) from (0,0,-5) along +z: half gradient
  // (0,0,-1). Coefficients times 2^k, direction times 2^-m as above.
  struct Row { int k; double len; float n2; };
  std::vector<Row> rows;
  for (int k = -90; k <= 90; ++k) {
    const int m = k > 40 ? 16 : k < -40 ? -10 : 0;
    qv::Vector v;
    v.id = "s";
    v.num_quads = 1;
    v.quads = {qv::Coeffs{1, 0, 0, 0, 1, 0, 0, 1, 0, -1}};
    for (auto& x : v.quads[0]) x = static_cast<float>(std::ldexp(static_cast<double>(x), k));
    v.ray.origin = {0, 0, -5};
    v.ray.direction = {0, 0, static_cast<float>(std::ldexp(1.0, -m))};
    core::Trace tr;
    const core::Output o = core::evaluate(v.input(), {}, &tr);
    if (tr.index < 0) continue;
    rows.push_back({k, length(o.words), tr.norm2});
    if (std::getenv("QUADCHECK_SWEEP_PRINT"))
      std::printf("k=%d norm2=%a |n|-1=%a\n", k, static_cast<double>(tr.norm2), length(o.words) - 1);
  }
  ASSERT_FALSE(rows.empty());
  int in_bound_normal = 0, out_subnormal = 0, nonfinite = 0, zero = 0;
  for (const auto& r : rows) {
    const bool ok = r.len - 1 >= kInvSqrtLow - kSlack && r.len - 1 <= kInvSqrtHigh + kSlack;
    if (std::isfinite(r.n2) && r.n2 >= 0x1p-126F) {
      EXPECT_TRUE(ok) << "k=" << r.k;
      ++in_bound_normal;
    } else if (!std::isfinite(r.n2)) {
      EXPECT_FALSE(std::isfinite(r.len) && ok) << "k=" << r.k;
      ++nonfinite;
    } else if (r.n2 == 0) {
      EXPECT_LT(r.len, 0.5) << "k=" << r.k;  // n * invsqrt(0): |n| * 1.98e19, far below 1
      ++zero;
    } else if (!ok) {
      ++out_subnormal;
    }
  }
  // |gradient| = 2^k here: |n|^2 = 2^2k is normal for -63 <= k <= 63.
  EXPECT_GT(in_bound_normal, 100);
  EXPECT_GT(nonfinite, 0);
  EXPECT_GT(out_subnormal, 0);
  std::printf("sweep: %d in bound (normal |n|^2), %d subnormal |n|^2 out of bound, %d non-finite, %d zero\n",
              in_bound_normal, out_subnormal, nonfinite, zero);
}

// ---- Certified path == exact path -------------------------------------------------

namespace {
bool same_reference(const qo::Reference& a, const qo::Reference& b) {
  if (a.defined != b.defined || a.index != b.index || a.candidate != b.candidate || a.normal_defined != b.normal_defined)
    return false;
  for (std::size_t k = 0; k < 8; ++k)
    if (core::bits(a.words[k]) != core::bits(b.words[k])) return false;
  return true;
}
}  // namespace

QC_PROP(Oracle, CertifiedPathEqualsExactPath, 4000, ()) {
  const qv::Vector v = *rc::gen::oneOf(gen_family_vector(all_ray_kinds(), 4), gen_bits_vector(3), gen_int_vector(4));
  qo::Options exact;
  exact.force_exact = true;
  const qo::Analysis f = qo::analyze(v), e = qo::analyze(v, exact);
  RC_LOG() << "fast (a) " << words_hex(f.exact_kernel.words) << "\nexact (a) " << words_hex(e.exact_kernel.words)
           << "\nfast (b) " << words_hex(f.geometric.words) << "\nexact (b) " << words_hex(e.geometric.words) << "\n";
  RC_ASSERT(f.domain == e.domain);
  RC_ASSERT(same_reference(f.exact_kernel, e.exact_kernel));
  RC_ASSERT(same_reference(f.geometric, e.geometric));
  RC_ASSERT(f.quads.size() == e.quads.size());
  for (std::size_t q = 0; q < f.quads.size(); ++q) {
    const auto &x = f.quads[q], &y = e.quads[q];
    RC_ASSERT(x.sign_a == y.sign_a && x.sign_disc == y.sign_disc && x.smaller_vs_eps == y.smaller_vs_eps &&
              x.larger_vs_eps == y.larger_vs_eps && x.sign_b == y.sign_b && x.sign_c == y.sign_c &&
              x.linear_vs_eps == y.linear_vs_eps && x.exact_branch == y.exact_branch &&
              x.kernel_candidate == y.kernel_candidate && x.truth_candidate == y.truth_candidate &&
              x.geometry == y.geometry && x.ray_in_surface == y.ray_in_surface);
  }
}

// ---- Round trip of the file format -----------------------------------------------

QC_PROP(VectorFormat, VectorLinesRoundTripExactly, 5000, ()) {
  qv::Vector v = *rc::gen::oneOf(gen_bits_vector(4), gen_family_vector(all_ray_kinds(), 3));
  v.id = *rc::gen::nonEmpty(rc::gen::container<std::string>(rc::gen::element('a', 'Z', '0', '/', '-', '_', '.', '=', ' ',
                                                                              '"', '\\', '\t', 'e')));
  for (auto& x : v.out_init) x = *gen_float_any();
  if (*rc::gen::element(0, 0, 0, 1) == 1) {  // a negative count, no quadrics
    v.quads.clear();
    v.num_quads = *rc::gen::inRange(std::numeric_limits<std::int32_t>::min(), 0);
  }
  const std::string line = qv::format_vector_line(v);
  RC_LOG() << line << "\n";
  qv::Vector back;
  qv::parse_vector_line(line, back);
  RC_ASSERT(back.id == v.id);
  RC_ASSERT(back.num_quads == v.num_quads);
  RC_ASSERT(back.quads.size() == v.quads.size());
  for (std::size_t k = 0; k < 3; ++k) {
    RC_ASSERT(core::bits(back.ray.origin[k]) == core::bits(v.ray.origin[k]));
    RC_ASSERT(core::bits(back.ray.direction[k]) == core::bits(v.ray.direction[k]));
  }
  for (std::size_t q = 0; q < v.quads.size(); ++q)
    for (std::size_t k = 0; k < 10; ++k) RC_ASSERT(core::bits(back.quads[q][k]) == core::bits(v.quads[q][k]));
  for (std::size_t k = 0; k < 8; ++k) RC_ASSERT(core::bits(back.out_init[k]) == core::bits(v.out_init[k]));
  RC_ASSERT(qv::format_vector_line(back) == line);
}

QC_PROP(VectorFormat, ResultLinesRoundTripExactly, 3000, ()) {
  qv::Result r;
  r.id = "r" + std::to_string(*rc::gen::arbitrary<std::uint32_t>());
  for (auto& x : r.words) x = *gen_float_any();
  r.status = *rc::gen::element(core::Status::kOk, core::Status::kCountNegative, core::Status::kCountTooLarge,
                               core::Status::kCoeffsMissing);
  r.backend = *rc::gen::element(std::string("core"), std::string("oracle"), std::string("board"));
  r.profile = *rc::gen::element(std::string(""), std::string("intended"), std::string("read=lp64,beyond=0x1"));
  const std::string line = qv::format_result_line(r);
  RC_LOG() << line << "\n";
  qv::Result back;
  qv::parse_result_line(line, back);
  RC_ASSERT(back.id == r.id && back.status == r.status && back.backend == r.backend && back.profile == r.profile);
  for (std::size_t k = 0; k < 8; ++k) RC_ASSERT(core::bits(back.words[k]) == core::bits(r.words[k]));
}
