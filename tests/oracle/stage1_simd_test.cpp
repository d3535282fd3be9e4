// The filter's stage 1 on SIMD lanes (oracle/src/stage1_simd.cpp) against
// the scalar stage1<double> (oracle/src/fast.hpp), bit for bit, on every
// Highway target this machine runs: generated scenes (every family, 1 to 50
// quadrics, so every lane position and the padding are exercised) and
// random finite bit patterns over the whole float range, subnormals
// included. A lane that differed in one bit would change a bound, a
// decision or a reported QuadInfo value.
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <random>
#include <vector>

#include "fast.hpp"
#include "hwy/targets.h"
#include "internal.hpp"
#include "quadcheck/vectors/generate.hpp"

namespace qo = quadcheck::oracle;
namespace qd = quadcheck::oracle::detail;
namespace qv = quadcheck::vectors;

namespace {

class Stage1Simd : public ::testing::Test {
 protected:
  void TearDown() override { hwy::SetSupportedTargetsForTest(0); }
};

std::uint64_t bits(double x) { return std::bit_cast<std::uint64_t>(x); }

// Every lane of stage1_lanes against the scalar sums; the count of lanes checked.
std::size_t check(const qv::Vector& v) {
  const std::size_t n = static_cast<std::size_t>(v.num_quads);
  if (n == 0) return 0;
  qd::Stage1Lanes lanes;
  qd::stage1_lanes(v.quads.front().data(), n, v.ray, &lanes);
  for (std::size_t x = 0; x < n; ++x) {
    const qd::Stage1<double> s = qd::stage1<double>(v.quads[x].data(), v.ray);
    const qd::Stage1<double> l = lanes.at(x);
    const double want[] = {s.A, s.MA, s.B, s.MB, s.C, s.MC, s.D, s.X};
    const double got[] = {l.A, l.MA, l.B, l.MB, l.C, l.MC, l.D, l.X};
    for (int k = 0; k < 8; ++k)
      if (bits(want[k]) != bits(got[k])) {
        ADD_FAILURE() << v.id << " quadric " << x << " sum " << k << ": lanes " << std::hexfloat << got[k]
                      << ", scalar " << want[k];
        return 0;
      }
  }
  return n;
}

std::vector<qv::Vector> generated() {
  std::vector<qv::Vector> out;
  for (const qv::Family& fam : qv::families()) {
    for (int per : {1, 7, 50}) {
      qv::GenOptions opt;
      opt.count = 60;
      opt.quads_per_vector = per;
      fam.generate(opt, [&](const qv::Vector& v) {
        if (qd::domain_of(v) == qo::Domain::kOk) out.push_back(v);
      });
      if (fam.name == qv::families()[0].name) break;  // the default set ignores the options
    }
  }
  return out;
}

// n quadrics (1..50) and a ray of random finite floats: exponents over the
// whole range, subnormals and zeros included.
qv::Vector random_bits(std::mt19937_64& rng) {
  auto word = [&] {
    for (;;) {
      const std::uint32_t u = static_cast<std::uint32_t>(rng());
      if ((u & 0x7F800000U) != 0x7F800000U) return std::bit_cast<float>(rng() % 8 == 0 ? u & 0x807FFFFFU : u);
    }
  };
  qv::Vector v;
  v.id = "bits";
  v.num_quads = static_cast<std::int32_t>(1 + rng() % 50);
  v.quads.resize(static_cast<std::size_t>(v.num_quads));
  for (auto& q : v.quads)
    for (auto& c : q) c = word();
  for (std::size_t k = 0; k < 3; ++k) v.ray.origin[k] = word(), v.ray.direction[k] = word();
  return v;
}

TEST_F(Stage1Simd, LanesEqualScalarOnEveryTarget) {
  const std::vector<qv::Vector> vs = generated();
  ASSERT_GT(vs.size(), 500U);
  const std::vector<std::int64_t> targets = hwy::SupportedAndGeneratedTargets();
  ASSERT_GE(targets.size(), 2U) << "expected a SIMD target and the scalar fallback";
  for (const std::int64_t t : targets) {
    hwy::SetSupportedTargetsForTest(t);
    std::size_t lanes = 0;
    for (const auto& v : vs) lanes += check(v);
    std::mt19937_64 rng(static_cast<std::uint64_t>(t));
    for (int k = 0; k < 3000; ++k) lanes += check(random_bits(rng));
    EXPECT_GT(lanes, 50000U) << hwy::TargetName(t);
    if (HasFailure()) FAIL() << "target " << hwy::TargetName(t);
  }
}

}  // namespace
