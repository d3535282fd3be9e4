// quadcheck vectors: the quadric families, from geometric parameters.
//
// Each kind has a canonical matrix Q0 in local coordinates; a shape is placed
// by X = translate(centre) * rotate(axis, angle) * scale(semi_axes * scale),
// its world matrix is factor * X^-T Q0 X^-1 computed in double with GLM, and
// each coefficient is rounded once to float at the end.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "quadcheck/vectors/generate.hpp"
#include "quadcheck/vectors/random.hpp"

namespace quadcheck::vectors {
namespace {

constexpr double kTwoPi = 6.283185307179586;

constexpr QuadricKindInfo kKinds[] = {
    {QuadricKind::kSphere, "sphere", "x^2 + y^2 + z^2 - 1 = 0, radius from semi_axes.x", 1},
    {QuadricKind::kEllipsoid, "ellipsoid", "x^2 + y^2 + z^2 - 1 = 0 with three semi-axes, axis-aligned", 1},
    {QuadricKind::kEllipsoidRotated, "ellipsoid-rotated", "the ellipsoid, rotated", 1},
    {QuadricKind::kEllipticCylinder, "elliptic-cylinder", "x^2 + z^2 - 1 = 0 (axis local y), rotated", 1},
    {QuadricKind::kParabolicCylinder, "parabolic-cylinder", "x^2 - y = 0 (rulings along local z), rotated", 1},
    {QuadricKind::kHyperbolicCylinder, "hyperbolic-cylinder", "x^2 - z^2 - 1 = 0 (rulings along local y), rotated", 1},
    {QuadricKind::kCone, "cone", "x^2 + z^2 - y^2 = 0 (double cone, axis local y), rotated", 1},
    {QuadricKind::kEllipticParaboloid, "elliptic-paraboloid", "x^2 + z^2 - y = 0, rotated", 1},
    {QuadricKind::kHyperbolicParaboloid, "hyperbolic-paraboloid", "x^2 - z^2 - y = 0 (saddle), rotated", 1},
    {QuadricKind::kHyperboloidOneSheet, "hyperboloid-one-sheet", "x^2 + z^2 - y^2 - 1 = 0, rotated", 1},
    {QuadricKind::kHyperboloidTwoSheets, "hyperboloid-two-sheets", "y^2 - x^2 - z^2 - 1 = 0, rotated", 1},
    {QuadricKind::kPlane, "plane", "y = 0 as a quadric (a = e = h = 0: the kernel's A is 0), rotated", 1},
    {QuadricKind::kPlanesCrossing, "planes-crossing", "x y = 0: two planes meeting in a line, rotated", 1},
    {QuadricKind::kPlanesParallel, "planes-parallel", "y^2 - 1 = 0: two parallel planes, rotated", 1},
    {QuadricKind::kPlanesCoincident, "planes-coincident", "y^2 = 0: a double plane (disc is 0 on every ray)", 1},
    {QuadricKind::kRankDeficient, "rank-deficient", "x^2 + y^2 + z^2 = 0 (a point, rank 3) or x^2 + z^2 = 0 (a line, rank 2)", 2},
    {QuadricKind::kImaginary, "imaginary", "empty: x^2+y^2+z^2+1, x^2+z^2+1 or y^2+1 = 0 (rank 4, 3, 2)", 3},
};

bool axis_aligned(QuadricKind k) { return k == QuadricKind::kSphere || k == QuadricKind::kEllipsoid; }

Mat4 diag4(double a, double b, double c, double d) {
  Mat4 m{};
  m[0][0] = a;
  m[1][1] = b;
  m[2][2] = c;
  m[3][3] = d;
  return m;
}

Mat4 canonical(QuadricKind k, int variant) {
  switch (k) {
    case QuadricKind::kSphere:
    case QuadricKind::kEllipsoid:
    case QuadricKind::kEllipsoidRotated: return diag4(1, 1, 1, -1);
    case QuadricKind::kEllipticCylinder: return diag4(1, 0, 1, -1);
    case QuadricKind::kParabolicCylinder: {
      Mat4 m = diag4(1, 0, 0, 0);
      m[1][3] = m[3][1] = -0.5;
      return m;
    }
    case QuadricKind::kHyperbolicCylinder: return diag4(1, 0, -1, -1);
    case QuadricKind::kCone: return diag4(1, -1, 1, 0);
    case QuadricKind::kEllipticParaboloid: {
      Mat4 m = diag4(1, 0, 1, 0);
      m[1][3] = m[3][1] = -0.5;
      return m;
    }
    case QuadricKind::kHyperbolicParaboloid: {
      Mat4 m = diag4(1, 0, -1, 0);
      m[1][3] = m[3][1] = -0.5;
      return m;
    }
    case QuadricKind::kHyperboloidOneSheet: return diag4(1, -1, 1, -1);
    case QuadricKind::kHyperboloidTwoSheets: return diag4(-1, 1, -1, -1);
    case QuadricKind::kPlane: {
      Mat4 m{};
      m[1][3] = m[3][1] = 0.5;
      return m;
    }
    case QuadricKind::kPlanesCrossing: {
      Mat4 m{};
      m[0][1] = m[1][0] = 0.5;
      return m;
    }
    case QuadricKind::kPlanesParallel: return diag4(0, 1, 0, -1);
    case QuadricKind::kPlanesCoincident: return diag4(0, 1, 0, 0);
    case QuadricKind::kRankDeficient: return variant == 0 ? diag4(1, 1, 1, 0) : diag4(1, 0, 1, 0);
    case QuadricKind::kImaginary:
      return variant == 0 ? diag4(1, 1, 1, 1) : variant == 1 ? diag4(1, 0, 1, 1) : diag4(0, 1, 0, 1);
  }
  return {};
}

glm::dmat4 to_glm(const Mat4& m) {
  glm::dmat4 g(0.0);
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) g[c][r] = m[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)];
  return g;
}
Mat4 from_glm(const glm::dmat4& g) {
  Mat4 m{};
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)] = g[c][r];
  return m;
}

glm::dvec3 g3(const Vec3& v) { return {v[0], v[1], v[2]}; }

}  // namespace

std::span<const QuadricKindInfo> quadric_kinds() { return kKinds; }

const QuadricKindInfo* find_quadric_kind(std::string_view name) {
  for (const auto& k : kKinds)
    if (k.name == name) return &k;
  return nullptr;
}

ExpectedInertia expected_inertia(QuadricKind k, int variant) {
  switch (k) {
    case QuadricKind::kSphere:
    case QuadricKind::kEllipsoid:
    case QuadricKind::kEllipsoidRotated: return {{3, 1}, {3, 0}};
    case QuadricKind::kEllipticCylinder: return {{2, 1}, {2, 0}};
    case QuadricKind::kParabolicCylinder: return {{2, 1}, {1, 0}};
    case QuadricKind::kHyperbolicCylinder: return {{1, 2}, {1, 1}};
    case QuadricKind::kCone: return {{2, 1}, {2, 1}};
    case QuadricKind::kEllipticParaboloid: return {{3, 1}, {2, 0}};
    case QuadricKind::kHyperbolicParaboloid: return {{2, 2}, {1, 1}};
    case QuadricKind::kHyperboloidOneSheet: return {{2, 2}, {2, 1}};
    case QuadricKind::kHyperboloidTwoSheets: return {{1, 3}, {1, 2}};
    case QuadricKind::kPlane: return {{1, 1}, {0, 0}};
    case QuadricKind::kPlanesCrossing: return {{1, 1}, {1, 1}};
    case QuadricKind::kPlanesParallel: return {{1, 1}, {1, 0}};
    case QuadricKind::kPlanesCoincident: return {{1, 0}, {1, 0}};
    case QuadricKind::kRankDeficient: return variant == 0 ? ExpectedInertia{{3, 0}, {3, 0}} : ExpectedInertia{{2, 0}, {2, 0}};
    case QuadricKind::kImaginary:
      return variant == 0 ? ExpectedInertia{{4, 0}, {3, 0}}
             : variant == 1 ? ExpectedInertia{{3, 0}, {2, 0}}
                            : ExpectedInertia{{2, 0}, {1, 0}};
  }
  return {};
}

Shape make_shape(QuadricKind kind, const ShapeParams& p) {
  Shape s;
  s.kind = kind;
  s.params = p;
  s.local = canonical(kind, p.variant);
  glm::dmat4 x = glm::translate(glm::dmat4(1.0), g3(p.centre));
  if (p.angle != 0.0) x = glm::rotate(x, p.angle, glm::normalize(g3(p.axis)));
  x = glm::scale(x, g3(p.semi_axes) * p.scale);
  s.to_world = from_glm(x);
  const glm::dmat4 inv = glm::inverse(x);
  const Mat4 w = from_glm(glm::transpose(inv) * to_glm(s.local) * inv);
  for (std::size_t r = 0; r < 4; ++r)
    for (std::size_t c = 0; c < 4; ++c) s.world[r][c] = p.factor * 0.5 * (w[r][c] + w[c][r]);
  double m[4][4];
  for (std::size_t r = 0; r < 4; ++r)
    for (std::size_t c = 0; c < 4; ++c) m[r][c] = s.world[r][c];
  s.coeffs = coeffs_from_matrix(m);
  return s;
}

ShapeParams random_shape_params(QuadricKind kind, Rng& rng, double lo, double hi) {
  ShapeParams p;
  p.centre = {rng.uniform(lo, hi), rng.uniform(lo, hi), rng.uniform(lo, hi)};
  const double r0 = rng.uniform(0.3, 2.0);
  p.semi_axes = {r0, rng.uniform(0.3, 2.0), rng.uniform(0.3, 2.0)};
  if (kind == QuadricKind::kSphere) p.semi_axes = {r0, r0, r0};
  if (!axis_aligned(kind)) {
    for (;;) {
      const Vec3 a{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)};
      const double l = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
      if (l > 1e-3 && l <= 1) {
        p.axis = {a[0] / l, a[1] / l, a[2] / l};
        break;
      }
    }
    p.angle = rng.uniform(0, kTwoPi);
  }
  const auto* info = &kKinds[static_cast<std::size_t>(kind)];
  p.variant = static_cast<int>(rng.below(static_cast<std::uint64_t>(info->variants)));
  return p;
}

bool surface_point(const Shape& s, double u, double v, Vec3& out) {
  const double th = kTwoPi * u;
  const double u2 = 2 * u - std::floor(2 * u);  // u stretched over each half
  const double side = u < 0.5 ? 1.0 : -1.0;
  glm::dvec3 l{0, 0, 0};
  switch (s.kind) {
    case QuadricKind::kSphere:
    case QuadricKind::kEllipsoid:
    case QuadricKind::kEllipsoidRotated: {
      const double z = 2 * v - 1, r = std::sqrt(std::max(0.0, 1 - z * z));
      l = {r * std::cos(th), r * std::sin(th), z};
      break;
    }
    case QuadricKind::kEllipticCylinder: l = {std::cos(th), 4 * v - 2, std::sin(th)}; break;
    case QuadricKind::kParabolicCylinder: l = {4 * u - 2, (4 * u - 2) * (4 * u - 2), 4 * v - 2}; break;
    case QuadricKind::kHyperbolicCylinder: {
      const double t = 4 * u2 - 2;
      l = {side * std::cosh(t), 4 * v - 2, std::sinh(t)};
      break;
    }
    case QuadricKind::kCone: {
      const double y = 4 * v - 2;
      l = {y * std::cos(th), y, y * std::sin(th)};
      break;
    }
    case QuadricKind::kEllipticParaboloid: {
      const double r = 2 * v;
      l = {r * std::cos(th), r * r, r * std::sin(th)};
      break;
    }
    case QuadricKind::kHyperbolicParaboloid: {
      const double x = 4 * u - 2, z = 4 * v - 2;
      l = {x, x * x - z * z, z};
      break;
    }
    case QuadricKind::kHyperboloidOneSheet: {
      const double y = 4 * v - 2, r = std::sqrt(1 + y * y);
      l = {r * std::cos(th), y, r * std::sin(th)};
      break;
    }
    case QuadricKind::kHyperboloidTwoSheets: {
      const double r = 2 * v, t2 = kTwoPi * u2;
      l = {r * std::cos(t2), side * std::sqrt(1 + r * r), r * std::sin(t2)};
      break;
    }
    case QuadricKind::kPlane:
    case QuadricKind::kPlanesCoincident: l = {4 * u - 2, 0, 4 * v - 2}; break;
    case QuadricKind::kPlanesCrossing:
      l = u < 0.5 ? glm::dvec3{0, 4 * u2 - 2, 4 * v - 2} : glm::dvec3{4 * u2 - 2, 0, 4 * v - 2};
      break;
    case QuadricKind::kPlanesParallel: l = {4 * u2 - 2, side, 4 * v - 2}; break;
    case QuadricKind::kRankDeficient: l = s.params.variant == 0 ? glm::dvec3{0, 0, 0} : glm::dvec3{0, 4 * v - 2, 0}; break;
    case QuadricKind::kImaginary: return false;
  }
  const glm::dvec4 w = to_glm(s.to_world) * glm::dvec4(l, 1.0);
  out = {w.x, w.y, w.z};
  return true;
}

double quadric_value(const Mat4& m, const Vec3& p) {
  const double h[4] = {p[0], p[1], p[2], 1.0};
  double s = 0;
  for (std::size_t r = 0; r < 4; ++r)
    for (std::size_t c = 0; c < 4; ++c) s += h[r] * m[r][c] * h[c];
  return s;
}

Vec3 half_gradient(const Mat4& m, const Vec3& p) {
  Vec3 g{};
  for (std::size_t r = 0; r < 3; ++r) g[r] = m[r][0] * p[0] + m[r][1] * p[1] + m[r][2] * p[2] + m[r][3];
  return g;
}

Mat4 matrix_of(const Coeffs& c) {
  const auto d = [&](std::size_t k) { return static_cast<double>(c[k]); };
  return {{{d(0), d(1), d(2), d(3)}, {d(1), d(4), d(5), d(6)}, {d(2), d(5), d(7), d(8)}, {d(3), d(6), d(8), d(9)}}};
}

std::array<double, 4> symmetric_eigen(const Mat4& m, int n, Mat4* vectors) {
  const auto N = static_cast<std::size_t>(n);
  Mat4 a = m, v{};
  for (std::size_t k = 0; k < 4; ++k) v[k][k] = 1;
  for (int sweep = 0; sweep < 60; ++sweep) {
    double off = 0, diag = 0;
    for (std::size_t p = 0; p < N; ++p) {
      diag += a[p][p] * a[p][p];
      for (std::size_t q = p + 1; q < N; ++q) off += a[p][q] * a[p][q];
    }
    if (off == 0 || off <= 1e-34 * diag) break;
    for (std::size_t p = 0; p < N; ++p)
      for (std::size_t q = p + 1; q < N; ++q) {
        if (a[p][q] == 0) continue;
        const double theta = (a[q][q] - a[p][p]) / (2 * a[p][q]);
        const double t = (theta >= 0 ? 1.0 : -1.0) / (std::fabs(theta) + std::sqrt(theta * theta + 1));
        const double c = 1 / std::sqrt(t * t + 1), s = t * c;
        for (std::size_t k = 0; k < N; ++k) {  // columns p, q
          const double akp = a[k][p], akq = a[k][q];
          a[k][p] = c * akp - s * akq;
          a[k][q] = s * akp + c * akq;
        }
        for (std::size_t k = 0; k < N; ++k) {  // rows p, q
          const double apk = a[p][k], aqk = a[q][k];
          a[p][k] = c * apk - s * aqk;
          a[q][k] = s * apk + c * aqk;
        }
        for (std::size_t k = 0; k < N; ++k) {
          const double vkp = v[k][p], vkq = v[k][q];
          v[k][p] = c * vkp - s * vkq;
          v[k][q] = s * vkp + c * vkq;
        }
      }
  }
  std::array<double, 4> e{};
  for (std::size_t k = 0; k < N; ++k) e[k] = a[k][k];
  if (vectors) *vectors = v;
  return e;
}

Inertia inertia(const Mat4& m, int n, double rel_tol) {
  const auto e = symmetric_eigen(m, n);
  double big = 0;
  for (int k = 0; k < n; ++k) big = std::max(big, std::fabs(e[static_cast<std::size_t>(k)]));
  Inertia in;
  for (int k = 0; k < n; ++k) {
    const double x = e[static_cast<std::size_t>(k)];
    if (std::fabs(x) <= rel_tol * big) continue;
    (x > 0 ? in.positive : in.negative) += 1;
  }
  return in;
}

}  // namespace quadcheck::vectors
