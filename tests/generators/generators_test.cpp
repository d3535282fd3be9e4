// The generators of vectors/: each family's coefficients describe its surface,
// camera and grazing rays are what they claim, sets are deterministic.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "quadcheck/vectors/generate.hpp"
#include "quadcheck/vectors/io.hpp"

namespace qv = quadcheck::vectors;
namespace core = quadcheck::core;

namespace {
double norm(const qv::Vec3& v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }
double max_abs(const qv::Mat4& m) {
  double b = 0;
  for (const auto& r : m)
    for (double x : r) b = std::max(b, std::fabs(x));
  return b;
}
}  // namespace

TEST(Families, EveryKindIsAFamilyOfGen) {
  for (const auto& k : qv::quadric_kinds()) EXPECT_NE(qv::find_family(k.name), nullptr) << k.name;
  EXPECT_NE(qv::find_family("mixed"), nullptr);
  EXPECT_EQ(qv::families()[0].name, "default");
}

TEST(Families, PointsLieOnTheSurfaceAndInertiaMatches) {
  qv::Rng rng(11);
  for (const auto& info : qv::quadric_kinds()) {
    for (int n = 0; n < 40; ++n) {
      qv::ShapeParams p = qv::random_shape_params(info.kind, rng, -3, 3);
      p.factor = n % 2 ? -3.0 : 1.0;
      const qv::Shape s = qv::make_shape(info.kind, p);
      const double scale = max_abs(s.world);
      qv::Vec3 pt;
      const bool real = qv::surface_point(s, rng.unit(), rng.unit(), pt);
      EXPECT_EQ(real, info.kind != qv::QuadricKind::kImaginary) << info.name;
      if (real) {
        const double mag = 1 + norm(pt) * norm(pt);
        EXPECT_LE(std::fabs(qv::quadric_value(s.world, pt)), 1e-12 * scale * mag) << info.name;
        // The float coefficients too, to float precision.
        EXPECT_LE(std::fabs(qv::quadric_value(qv::matrix_of(s.coeffs), pt)), 1e-5 * scale * mag) << info.name;
      }
      auto want = qv::expected_inertia(info.kind, p.variant);
      if (p.factor < 0) {
        std::swap(want.full.positive, want.full.negative);
        std::swap(want.block.positive, want.block.negative);
      }
      EXPECT_EQ(qv::inertia(s.world, 4, 1e-9), want.full) << info.name << " variant " << p.variant;
      EXPECT_EQ(qv::inertia(s.world, 3, 1e-9), want.block) << info.name << " variant " << p.variant;
    }
  }
}

TEST(Families, ScaleMultipliesEveryCoefficient) {
  qv::ShapeParams p;
  p.centre = {1, 2, 3};
  p.factor = -0x1p-20;
  const auto s = qv::make_shape(qv::QuadricKind::kSphere, p);
  const auto u = qv::sphere(1, 2, 3, 1);
  for (std::size_t k = 0; k < 10; ++k)
    EXPECT_EQ(core::bits(s.coeffs[k]), core::bits(static_cast<float>(-0x1p-20 * u[k]))) << k;
}

TEST(Rays, CameraRaysAreAPinholeCamerasRays) {
  qv::Camera cam;  // eye (0,0,-6) at the origin, up +y: forward +z, right +x
  cam.width = 20;
  cam.height = 10;
  const double half_h = std::tan(cam.fov_y / 2), half_w = half_h * 2;
  for (int row = 0; row < cam.height; ++row)
    for (int col = 0; col < cam.width; ++col) {
      const qv::RayD r = qv::camera_ray(cam, row, col);
      EXPECT_EQ(r.origin, cam.eye);
      EXPECT_NEAR(norm(r.direction), 1.0, 1e-15);
      // Through the pixel centre of the screen at distance 1.
      const double sx = r.direction[0] / r.direction[2], sy = r.direction[1] / r.direction[2];
      EXPECT_NEAR(sx, ((col + 0.5) / cam.width * 2 - 1) * half_w, 1e-14);
      EXPECT_NEAR(sy, (1 - (row + 0.5) / cam.height * 2) * half_h, 1e-14);
    }
  // Row 0 is the top, column 0 the left.
  EXPECT_GT(qv::camera_ray(cam, 0, 0).direction[1], 0);
  EXPECT_LT(qv::camera_ray(cam, 0, 0).direction[0], 0);
}

TEST(Rays, GrazingRaysHaveTheRequestedAngle) {
  qv::Rng rng(5);
  for (const auto& info : qv::quadric_kinds()) {
    if (info.kind == qv::QuadricKind::kImaginary || info.kind == qv::QuadricKind::kRankDeficient) continue;
    for (double angle : {1.5707963267948966, 0.5, 1e-3, 1e-6, 0.0}) {
      const auto s = qv::make_shape(info.kind, qv::random_shape_params(info.kind, rng, -1, 1));
      qv::Vec3 p;
      ASSERT_TRUE(qv::surface_point(s, rng.unit(), rng.unit(), p));
      const qv::RayD r = qv::grazing_ray(s, p, angle, rng.uniform(0, 6), 3.0);
      const qv::Vec3 n = qv::unit_normal(s, p);
      const double dn = r.direction[0] * n[0] + r.direction[1] * n[1] + r.direction[2] * n[2];
      auto angle_of = [&](const qv::Vec3& d) {  // atan2(normal part, tangential part): well conditioned
        const double a = d[0] * n[0] + d[1] * n[1] + d[2] * n[2];
        const qv::Vec3 t{d[0] - a * n[0], d[1] - a * n[1], d[2] - a * n[2]};
        return std::atan2(-a, norm(t));
      };
      (void)dn;
      EXPECT_NEAR(angle_of(r.direction), angle, 1e-12) << info.name;
      // The float ray (each component rounded once) within float rounding.
      const core::Ray f = qv::to_float(r);
      const qv::Vec3 fd{f.direction[0], f.direction[1], f.direction[2]};
      EXPECT_NEAR(angle_of(fd), angle, 2e-7) << info.name;
      // It passes through p: origin + dist * direction.
      for (std::size_t k = 0; k < 3; ++k) EXPECT_NEAR(r.origin[k] + 3.0 * r.direction[k], p[k], 1e-12);
    }
  }
}

TEST(Rays, AsymptoticDirectionsMakeANearZero) {
  qv::Rng rng(9);
  for (auto kind : {qv::QuadricKind::kCone, qv::QuadricKind::kHyperboloidOneSheet, qv::QuadricKind::kEllipticParaboloid,
                    qv::QuadricKind::kEllipticCylinder}) {
    const auto s = qv::make_shape(kind, qv::random_shape_params(kind, rng, -1, 1));
    bool exists = false;
    const qv::Vec3 d = qv::asymptotic_direction(s.world, exists);
    EXPECT_TRUE(exists);
    double A = 0;
    for (std::size_t r = 0; r < 3; ++r)
      for (std::size_t c = 0; c < 3; ++c) A += d[r] * s.world[r][c] * d[c];
    EXPECT_LE(std::fabs(A), 1e-12 * max_abs(s.world));
  }
}


TEST(Sets, DeterministicPerSeedForEveryRayKind) {
  for (const auto& rk : qv::ray_kinds()) {
    qv::GenOptions opt;
    opt.seed = 3;
    opt.rays = std::string(rk.name);
    opt.count = 60;
    opt.quads_per_vector = 3;
    auto lines = [&](std::uint64_t seed) {
      opt.seed = seed;
      std::vector<std::string> out;
      qv::find_family("mixed")->generate(opt, [&](const qv::Vector& v) { out.push_back(qv::format_vector_line(v)); });
      return out;
    };
    const auto a = lines(3), b = lines(3), c = lines(4);
    EXPECT_EQ(a.size(), 60u) << rk.name;
    EXPECT_EQ(a, b) << rk.name;
    EXPECT_NE(a, c) << rk.name;
  }
}
