// quadcheck vectors: the generator families.
//
// Geometry is built in double with GLM and each coefficient, origin and
// direction is rounded once to the nearest float at the end.
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <nlohmann/json.hpp>

#include "quadcheck/core/float_bits.hpp"
#include "quadcheck/vectors/generate.hpp"
#include "quadcheck/vectors/io.hpp"
#include "quadcheck/vectors/random.hpp"

namespace quadcheck::vectors {
namespace {

using glm::dmat4;
using glm::dvec3;
using glm::dvec4;

float f32(double x) { return static_cast<float>(x); }

// splitmix64: independent-looking seeds for the parts of a set.
std::uint64_t mix(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// World quadric from a canonical one (local coordinates) and the local->world
// transform X: p^T (X^-1)^T Q0 X^-1 p.
Coeffs transformed(const dmat4& q0, const dmat4& x) {
  const dmat4 inv = glm::inverse(x);
  const dmat4 w = glm::transpose(inv) * q0 * inv;
  double m[4][4];
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m[r][c] = 0.5 * (w[c][r] + w[r][c]);  // symmetrise rounding noise
  return coeffs_from_matrix(m);
}

dmat4 diag(double a, double b, double c, double d) {
  dmat4 m(0.0);
  m[0][0] = a;
  m[1][1] = b;
  m[2][2] = c;
  m[3][3] = d;
  return m;
}

dmat4 place(dvec3 centre, dvec3 axis, double angle, dvec3 scale) {
  dmat4 x = glm::translate(dmat4(1.0), centre);
  if (angle != 0.0) x = glm::rotate(x, angle, glm::normalize(axis));
  return glm::scale(x, scale);
}

Coeffs ellipsoid(dvec3 c, dvec3 radii, dvec3 axis = {0, 0, 1}, double angle = 0) {
  return transformed(diag(1, 1, 1, -1), place(c, axis, angle, radii));
}
// Infinite circular cylinder along the local y axis.
Coeffs cylinder(dvec3 c, double r, dvec3 axis = {0, 0, 1}, double angle = 0) {
  return transformed(diag(1, 0, 1, -1), place(c, axis, angle, {r, 1, r}));
}
// Double cone along local y, apex at c: x^2 + z^2 = (slope y)^2.
Coeffs cone(dvec3 c, double slope, dvec3 axis = {0, 0, 1}, double angle = 0) {
  return transformed(diag(1, -slope * slope, 1, 0), place(c, axis, angle, {1, 1, 1}));
}
// Hyperboloid of one sheet along local y.
Coeffs hyperboloid(dvec3 c, dvec3 radii, dvec3 axis = {0, 0, 1}, double angle = 0) {
  return transformed(diag(1, -1, 1, -1), place(c, axis, angle, radii));
}
// Paraboloid y = x^2 + z^2 (local), opening towards local +y.
Coeffs paraboloid(dvec3 c, double width, dvec3 axis = {0, 0, 1}, double angle = 0) {
  dmat4 q = diag(1, 0, 1, 0);
  q[1][3] = q[3][1] = -0.5;
  return transformed(q, place(c, axis, angle, {width, width * width, width}));
}
// Plane n.p + k = 0: degenerate (a = e = h = 0), so the kernel's A is 0.
Coeffs plane(dvec3 n, double k) {
  const double m[4][4] = {{0, 0, 0, n.x / 2}, {0, 0, 0, n.y / 2}, {0, 0, 0, n.z / 2},
                          {n.x / 2, n.y / 2, n.z / 2, k}};
  return coeffs_from_matrix(m);
}

Vector make(std::string id, dvec3 origin, dvec3 dir, std::vector<Coeffs> quads) {
  Vector v;
  v.id = std::move(id);
  for (int k = 0; k < 3; ++k) {
    v.ray.origin[static_cast<std::size_t>(k)] = f32(origin[k]);
    v.ray.direction[static_cast<std::size_t>(k)] = f32(dir[k]);
  }
  v.num_quads = static_cast<std::int32_t>(quads.size());
  v.quads = std::move(quads);
  return v;
}

std::string pixel_id(std::string_view scene, int row, int col) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "/r%02dc%02d", row, col);
  return std::string(scene) + buf;
}

// ---- The default set -----------------------------------------------------------

constexpr int kImage = 20;  // 20 x 20 pixels, as in the paper's benchmark
constexpr int kRandom = 1500;
constexpr int kBits = 200;

// A pinhole camera at `eye` looking along +z, screen [-1,1]^2 at distance
// `focal`; ray through each pixel centre, row 0 at the top.
template <typename Sink>
void camera(std::string_view scene, dvec3 eye, double focal, bool normalise,
            const std::vector<Coeffs>& quads, Sink&& sink) {
  for (int row = 0; row < kImage; ++row)
    for (int col = 0; col < kImage; ++col) {
      const double sx = (col + 0.5) / kImage * 2.0 - 1.0;
      const double sy = 1.0 - (row + 0.5) / kImage * 2.0;
      dvec3 d{sx, sy, focal};
      if (normalise) d = glm::normalize(d);
      sink(make(pixel_id(scene, row, col), eye, d, quads));
    }
}

std::vector<Coeffs> scene_a() {
  constexpr double kPi = 3.14159265358979323846;
  return {
      sphere(0, 0, 0, 1),
      sphere(-2, 0.5, 1.5, 0.75),
      ellipsoid({2, 0, 1}, {0.5, 1.2, 0.8}, {0, 0, 1}, kPi / 6),
      cylinder({1.2, 0, 3.5}, 0.4),
      cone({-1.2, 1.5, 3}, 0.4),
      plane({0, 1, 0}, 1),  // the floor y = -1
      paraboloid({0, -1, 5}, 1.5),
      hyperboloid({-2.5, 0, 4}, {0.5, 1, 0.5}, {1, 0, 0}, kPi / 8),
  };
}

dvec3 random_unit(Rng& rng) {
  for (;;) {
    const dvec3 v{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)};
    const double l = glm::length(v);
    if (l > 1e-3 && l <= 1.0) return v / l;
  }
}

Coeffs random_quadric(Rng& rng, dvec3 lo, dvec3 hi) {
  const dvec3 c{rng.uniform(lo.x, hi.x), rng.uniform(lo.y, hi.y), rng.uniform(lo.z, hi.z)};
  const dvec3 axis = random_unit(rng);
  const double angle = rng.uniform(0, 6.283185307179586);
  auto radius = [&] { return rng.uniform(0.2, 2.0); };
  switch (rng.below(7)) {
    case 0: return sphere(c.x, c.y, c.z, radius());
    case 1: return ellipsoid(c, {radius(), radius(), radius()}, axis, angle);
    case 2: return cylinder(c, radius(), axis, angle);
    case 3: return cone(c, rng.uniform(0.1, 2.0), axis, angle);
    case 4: return hyperboloid(c, {radius(), radius(), radius()}, axis, angle);
    case 5: return paraboloid(c, radius(), axis, angle);
    default: {
      // Function arguments are evaluated in an order the compiler chooses:
      // each draw is its own statement so every compiler draws alike.
      const double offset = rng.uniform(-5, 5);
      const dvec3 normal = random_unit(rng);
      return plane(normal, offset);
    }
  }
}

std::vector<Coeffs> scene_b(Rng& rng) {
  std::vector<Coeffs> q;
  const auto n = rng.between(6, 12);
  for (std::int64_t k = 0; k < n; ++k) q.push_back(random_quadric(rng, {-3, -2, -1}, {3, 2, 6}));
  return q;
}

void random_vectors(Rng& rng, const VectorSink& sink) {
  for (int k = 0; k < kRandom; ++k) {
    const dvec3 origin{rng.uniform(-8, 8), rng.uniform(-8, 8), rng.uniform(-8, 8)};
    const double length = std::exp2(rng.uniform(-3, 3));  // drawn first, in its own statement
    const dvec3 dir = random_unit(rng) * length;
    std::vector<Coeffs> quads;
    const auto n = rng.between(1, 50);
    for (std::int64_t q = 0; q < n; ++q) {
      if (rng.coin(0.7)) {
        quads.push_back(random_quadric(rng, {-6, -6, -6}, {6, 6, 6}));
      } else {
        Coeffs c{};
        for (auto& x : c) x = f32(rng.uniform(-1, 1));
        quads.push_back(c);
      }
    }
    char id[24];
    std::snprintf(id, sizeof id, "random/%04d", k);
    Vector v = make(id, origin, dir, std::move(quads));
    if (rng.coin(0.2))
      for (auto& w : v.out_init) w = f32(rng.uniform(-100, 100));
    sink(v);
  }
}

void bit_vectors(Rng& rng, const VectorSink& sink) {
  auto any = [&] { return core::from_bits(rng.next_u32()); };
  for (int k = 0; k < kBits; ++k) {
    Vector v;
    char id[24];
    std::snprintf(id, sizeof id, "bits/%04d", k);
    v.id = id;
    for (auto& x : v.ray.origin) x = any();
    for (auto& x : v.ray.direction) x = any();
    v.num_quads = static_cast<std::int32_t>(rng.between(0, 50));
    v.quads.resize(static_cast<std::size_t>(v.num_quads));
    for (auto& q : v.quads)
      for (auto& x : q) x = any();
    for (auto& x : v.out_init) x = any();
    sink(v);
  }
}


// A unit sphere at the origin and a ray from z = -5 along +z: hits at t = 4.
Vector base_hit(std::string id) { return make(std::move(id), {0, 0, -5}, {0, 0, 1}, {sphere(0, 0, 0, 1)}); }

void special_vectors(const VectorSink& sink) {
  static constexpr const char* kRayNames[6] = {"px", "py", "pz", "dx", "dy", "dz"};
  static constexpr const char* kCoefNames[10] = {"a", "b", "c", "d", "e", "f", "g", "h", "i", "j"};
  for (const auto& s : core::float_class_specials()) {  // every class of float value
    const std::string hex = format_bits(s.bits);
    for (std::size_t k = 0; k < 6; ++k) {
      Vector v = base_hit(std::string("special/ray.") + kRayNames[k] + "=" + hex);
      (k < 3 ? v.ray.origin[k] : v.ray.direction[k - 3]) = core::from_bits(s.bits);
      sink(v);
    }
    for (std::size_t k = 0; k < 10; ++k) {
      Vector v = base_hit(std::string("special/quad.") + kCoefNames[k] + "=" + hex);
      v.quads[0][k] = core::from_bits(s.bits);
      sink(v);
    }
  }
  // Output words kept on a miss: every special value in out_init.
  Vector miss = make("special/out_init-miss", {0, 0, -5}, {0, 1, 0}, {sphere(0, 0, 0, 1)});
  // (word 0 is overwritten by the miss; words 1-7 must come back bit for bit)
  constexpr std::string_view kKept[8] = {"+inf", "-0", "min subnormal", "-max subnormal",
                                         "quiet NaN, payload", "-quiet NaN (x86 default)",
                                         "signalling NaN, payload 1", "-signalling NaN, payload"};
  for (std::size_t k = 0; k < 8; ++k)
    for (const auto& s : core::float_class_specials())
      if (s.what == kKept[k]) miss.out_init[k] = core::from_bits(s.bits);
  sink(miss);
}

void edge_vectors(const VectorSink& sink) {
  const core::Words8 marks = [] {
    core::Words8 w{};
    for (std::size_t k = 0; k < w.size(); ++k) w[k] = static_cast<float>(k) + 0.5F;
    return w;
  }();
  {
    Vector v = make("edge/count-0", {0, 0, -5}, {0, 0, 1}, {});
    v.out_init = marks;
    sink(v);
  }
  {
    Vector v = base_hit("edge/out_init-hit");
    v.out_init = marks;
    sink(v);
  }
  {
    Vector v = make("edge/out_init-miss", {0, 0, -5}, {1, 0, 0}, {sphere(0, 0, 0, 1)});
    v.out_init = marks;
    sink(v);
  }
  for (const std::int32_t n : {-1, -50, std::numeric_limits<std::int32_t>::min()}) {
    Vector v = make("edge/count" + std::to_string(n), {0, 0, -5}, {0, 0, 1}, {});
    v.num_quads = n;
    v.out_init = marks;
    sink(v);
  }
  // 50 spheres along the ray; the nearest is the last (index 49) or the first.
  for (const bool last_nearest : {true, false}) {
    std::vector<Coeffs> q;
    for (int k = 0; k < 50; ++k) {
      const double z = last_nearest ? 3.0 * (50 - k) : 3.0 * (k + 1);
      q.push_back(sphere(0, 0, z, 1));
    }
    sink(make(last_nearest ? "edge/count-50-nearest-last" : "edge/count-50-nearest-first", {0, 0, -5},
              {0, 0, 1}, q));
    if (!last_nearest) {
      q.push_back(sphere(0, 0, -2, 1));
      Vector v = make("edge/count-51", {0, 0, -5}, {0, 0, 1}, q);
      v.out_init = marks;
      sink(v);
    }
  }
  sink(make("edge/tie-equal-t", {0, 0, -5}, {0, 0, 1}, {sphere(0, 0, 0, 1), sphere(0, 0, 0, 1)}));
  sink(make("edge/tangent", {-5, 1, 0}, {1, 0, 0}, {sphere(0, 0, 0, 1)}));
  sink(make("edge/inside", {0, 0, 0}, {0, 0, 1}, {sphere(0, 0, 0, 1)}));
  sink(make("edge/behind", {0, 0, 5}, {0, 0, 1}, {sphere(0, 0, 0, 1)}));
  sink(make("edge/plane-only", {0, 0, -5}, {0, -1, 1}, {plane({0, 1, 0}, 1)}));
  sink(make("edge/zero-direction", {0, 0, -5}, {0, 0, 0}, {sphere(0, 0, 0, 1)}));
  sink(make("edge/unnormalised-long", {0, 0, -5}, {0, 0, 1000}, {sphere(0, 0, 0, 1)}));
  sink(make("edge/unnormalised-short", {0, 0, -5}, {0, 0, 1e-3}, {sphere(0, 0, 0, 1)}));
  sink(make("edge/far-sphere", {0, 0, -5}, {0, 0, 1}, {sphere(0, 0, 2e6, 1)}));
  {
    Vector v = base_hit("edge/max-coefficients");
    for (auto& x : v.quads[0]) x = core::from_bits(0x7F7FFFFFu);
    sink(v);
  }
  // The near root around the 0.0008 epsilon: the origin stepped ulp by ulp
  // around z = -1.0008 in front of the unit sphere.
  const std::uint32_t z0 = core::bits(-1.0008F);
  for (int k = -4; k <= 4; ++k) {
    Vector v = make("edge/epsilon" + std::string(k < 0 ? "" : "+") + std::to_string(k), {0, 0, 0}, {0, 0, 1},
                    {sphere(0, 0, 0, 1)});
    v.ray.origin[2] = core::from_bits(static_cast<std::uint32_t>(static_cast<std::int64_t>(z0) + k));
    sink(v);
  }
}

void default_set(const GenOptions& opt, const VectorSink& sink) {
  const auto a = scene_a();
  camera("scene-a", {0, 0.5, -6}, 1.5, true, a, sink);
  camera("scene-a-unnormalised", {0, 0.5, -6}, 3.0, false, a, sink);
  Rng scene_rng(mix(opt.seed ^ 0x5CE7E0B0ull));
  const auto b = scene_b(scene_rng);
  const dvec3 eye{scene_rng.uniform(-0.5, 0.5), scene_rng.uniform(-0.5, 0.5), scene_rng.uniform(-7, -5)};
  camera("scene-b", eye, 2.0, false, b, sink);
  Rng random_rng(mix(opt.seed ^ 0x4A4D0Bull));
  random_vectors(random_rng, sink);
  Rng bits_rng(mix(opt.seed ^ 0xB175ull));
  bit_vectors(bits_rng, sink);
  special_vectors(sink);
  edge_vectors(sink);
}

std::string default_params(const GenOptions&) {
  nlohmann::ordered_json p;
  p["image"] = {kImage, kImage};
  p["parts"] = {
      {"scene-a", "fixed scene of 8 quadrics, normalised directions"},
      {"scene-a-unnormalised", "the same scene, directions pixel - eye (unnormalised)"},
      {"scene-b", "seeded scene of 6-12 random quadrics, unnormalised directions"},
      {"random", std::to_string(kRandom) + " seeded random rays over 1-50 quadrics"},
      {"bits", std::to_string(kBits) + " seeded vectors of uniformly random bit patterns"},
      {"special", "every float class in each ray word and coefficient, out_init kept on a miss"},
      {"edge", "num_quads 0, 50, 51, negative; ties, tangent, inside, epsilon, non-zero out_init"},
  };
  return p.dump();
}

template <QuadricKind K>
void one_kind(const GenOptions& opt, const VectorSink& sink) {
  constexpr QuadricKind k = K;
  generate_surfaces(&k, opt, sink);
}
template <QuadricKind K>
std::string one_kind_params(const GenOptions& opt) {
  constexpr QuadricKind k = K;
  return surfaces_params_json(&k, opt);
}
void mixed(const GenOptions& opt, const VectorSink& sink) { generate_surfaces(nullptr, opt, sink); }
std::string mixed_params(const GenOptions& opt) { return surfaces_params_json(nullptr, opt); }

#define QUADCHECK_KIND(K, NAME, WHAT) {NAME, WHAT, &one_kind<QuadricKind::K>, &one_kind_params<QuadricKind::K>}
constexpr Family kFamilies[] = {
    {"default", "the built-in set: a 20x20 ray-cast scene, random, special values and edge cases",
     &default_set, &default_params},
    QUADCHECK_KIND(kSphere, "sphere", "spheres"),
    QUADCHECK_KIND(kEllipsoid, "ellipsoid", "axis-aligned ellipsoids"),
    QUADCHECK_KIND(kEllipsoidRotated, "ellipsoid-rotated", "rotated ellipsoids"),
    QUADCHECK_KIND(kEllipticCylinder, "elliptic-cylinder", "elliptic cylinders"),
    QUADCHECK_KIND(kParabolicCylinder, "parabolic-cylinder", "parabolic cylinders (x^2 - y = 0)"),
    QUADCHECK_KIND(kHyperbolicCylinder, "hyperbolic-cylinder", "hyperbolic cylinders (x^2 - z^2 - 1 = 0)"),
    QUADCHECK_KIND(kCone, "cone", "double cones (x^2 + z^2 - y^2 = 0)"),
    QUADCHECK_KIND(kEllipticParaboloid, "elliptic-paraboloid", "elliptic paraboloids (x^2 + z^2 - y = 0)"),
    QUADCHECK_KIND(kHyperbolicParaboloid, "hyperbolic-paraboloid", "hyperbolic paraboloids, saddles (x^2 - z^2 - y = 0)"),
    QUADCHECK_KIND(kHyperboloidOneSheet, "hyperboloid-one-sheet", "hyperboloids of one sheet (x^2 + z^2 - y^2 - 1 = 0)"),
    QUADCHECK_KIND(kHyperboloidTwoSheets, "hyperboloid-two-sheets", "hyperboloids of two sheets (y^2 - x^2 - z^2 - 1 = 0)"),
    QUADCHECK_KIND(kPlane, "plane", "single planes (a = e = h = 0: the kernel's A is 0, it never hits them)"),
    QUADCHECK_KIND(kPlanesCrossing, "planes-crossing", "pairs of crossing planes (x y = 0)"),
    QUADCHECK_KIND(kPlanesParallel, "planes-parallel", "pairs of parallel planes (y^2 - 1 = 0)"),
    QUADCHECK_KIND(kPlanesCoincident, "planes-coincident", "coincident plane pairs, a double plane (y^2 = 0)"),
    QUADCHECK_KIND(kRankDeficient, "rank-deficient", "real locus a point (x^2+y^2+z^2 = 0) or a line (x^2+z^2 = 0)"),
    QUADCHECK_KIND(kImaginary, "imaginary", "empty (imaginary) quadrics: x^2+y^2+z^2+1, x^2+z^2+1, y^2+1"),
    {"mixed", "every quadric family above in turn, at random", &mixed, &mixed_params},
};
#undef QUADCHECK_KIND

}  // namespace

Coeffs coeffs_from_matrix(const double (&m)[4][4]) {
  return {f32(m[0][0]), f32(m[0][1]), f32(m[0][2]), f32(m[0][3]), f32(m[1][1]),
          f32(m[1][2]), f32(m[1][3]), f32(m[2][2]), f32(m[2][3]), f32(m[3][3])};
}

Coeffs sphere(double cx, double cy, double cz, double r) {
  const double m[4][4] = {{1, 0, 0, -cx}, {0, 1, 0, -cy}, {0, 0, 1, -cz},
                          {-cx, -cy, -cz, cx * cx + cy * cy + cz * cz - r * r}};
  return coeffs_from_matrix(m);
}

std::span<const Family> families() { return kFamilies; }

const Family* find_family(std::string_view name) {
  for (const auto& f : kFamilies)
    if (f.name == name) return &f;
  return nullptr;
}

}  // namespace quadcheck::vectors
