// quadcheck vectors: generators of vector sets, by family name.
//
// Each family is a function of its options alone (the seed included), so a
// file is reproducible from its provenance header. Add a family by adding a
// row to the table in generate.cpp; `quadcheck gen --family NAME` finds it.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <string_view>

#include "quadcheck/core/float_bits.hpp"
#include "quadcheck/vectors/random.hpp"
#include "quadcheck/vectors/vector.hpp"

namespace quadcheck::vectors {

// Options every family understands. Families that take more (a later ray
// count, a vector count) get fields here; a family ignores what it does not
// use and says what it used in params_json().
struct GenOptions {
  std::uint64_t seed = 1;
  // The single-surface families (every family but `default`, which ignores these):
  std::string rays = "camera";   // ray kind, a name of ray_kinds()
  std::int64_t count = 400;      // vectors to write
  int quads_per_vector = 1;      // 1..50: the target surface first, then others of the family
  double scale = 1.0;            // every coefficient multiplied by this (sign included), then rounded
  int width = 20, height = 20;   // camera image (the paper's images are 20 x 20)
};

using VectorSink = std::function<void(const Vector&)>;

struct Family {
  std::string_view name;
  std::string_view what;  // one line for --help
  // Calls sink once per vector, in a fixed order.
  void (*generate)(const GenOptions&, const VectorSink&);
  // The parameters for the provenance header, as a JSON object's text.
  std::string (*params_json)(const GenOptions&);
};

// All families; the first is the default.
std::span<const Family> families();
const Family* find_family(std::string_view name);

// ---- Building blocks (also for tests and later families) -------------------

// A quadric's ten coefficients from its symmetric 4x4 matrix, given in double
// as m[row][col]; each is rounded to the nearest float.
// Order as core::layout::Coef: a=m00 b=m01 c=m02 d=m03 e=m11 f=m12 g=m13 h=m22 i=m23 j=m33.
Coeffs coeffs_from_matrix(const double (&m)[4][4]);

Coeffs sphere(double cx, double cy, double cz, double r);

// ---- Quadric families (families.cpp) ----------------------------------------

using Vec3 = std::array<double, 3>;
using Mat4 = std::array<std::array<double, 4>, 4>;  // m[row][col]

enum class QuadricKind : std::uint8_t {
  kSphere,
  kEllipsoid,              // axis-aligned
  kEllipsoidRotated,
  kEllipticCylinder,
  kParabolicCylinder,
  kHyperbolicCylinder,
  kCone,
  kEllipticParaboloid,
  kHyperbolicParaboloid,
  kHyperboloidOneSheet,
  kHyperboloidTwoSheets,
  kPlane,
  kPlanesCrossing,
  kPlanesParallel,
  kPlanesCoincident,
  kRankDeficient,          // real locus a point (variant 0) or a line (variant 1)
  kImaginary,              // empty: ellipsoid (0), cylinder (1), parallel planes (2)
};

// Inertia of a real symmetric matrix: counts of positive and negative
// eigenvalues (rank = positive + negative).
struct Inertia {
  int positive = 0, negative = 0;
  friend bool operator==(const Inertia&, const Inertia&) = default;
};

struct QuadricKindInfo {
  QuadricKind kind;
  std::string_view name;   // the family name for `quadcheck gen --family`
  std::string_view what;   // one line: the canonical form
  int variants;            // sub-forms chosen by ShapeParams::variant
};
std::span<const QuadricKindInfo> quadric_kinds();
const QuadricKindInfo* find_quadric_kind(std::string_view name);

// The inertia of the canonical matrix (4x4) and of its upper-left 3x3 block,
// for a positive coefficient factor (a negative one swaps the counts).
struct ExpectedInertia {
  Inertia full, block;
};
ExpectedInertia expected_inertia(QuadricKind kind, int variant);

// Geometric parameters. The world transform is X = translate(centre) *
// rotate(axis, angle) * scale(semi_axes * scale); the world matrix is
// factor * X^-T Q0 X^-1 for the canonical Q0 of the kind, in double.
struct ShapeParams {
  Vec3 centre{0, 0, 0};
  Vec3 semi_axes{1, 1, 1};
  Vec3 axis{0, 0, 1};
  double angle = 0;        // radians
  double scale = 1;        // geometric size, multiplies semi_axes
  double factor = 1;       // the whole coefficient set times this (sign included)
  int variant = 0;
};

struct Shape {
  QuadricKind kind = QuadricKind::kSphere;
  ShapeParams params;
  Mat4 local{};     // canonical Q0
  Mat4 to_world{};  // X
  Mat4 world{};     // factor * X^-T Q0 X^-1, symmetric, double
  Coeffs coeffs{};  // each entry of `world` rounded once to float
};

Shape make_shape(QuadricKind kind, const ShapeParams& p);
// Random parameters for a kind: centre in [lo, hi]^3, semi-axes in [0.3, 2]
// (equal for spheres), random rotation unless the kind is axis-aligned.
ShapeParams random_shape_params(QuadricKind kind, Rng& rng, double lo, double hi);

// A point of the real locus from parameters u, v in [0, 1) (world, double);
// false when the locus is empty (imaginary kinds).
bool surface_point(const Shape& s, double u, double v, Vec3& out);
// q(p) = (p,1)^T M (p,1) in double, and half the gradient M (p,1) rows 0-2.
double quadric_value(const Mat4& m, const Vec3& p);
Vec3 half_gradient(const Mat4& m, const Vec3& p);
// The double matrix of float coefficients (exact).
Mat4 matrix_of(const Coeffs& c);

// Eigenvalues of a symmetric n x n matrix (n = 3 or 4, upper-left block of m),
// by cyclic Jacobi rotations; vectors (columns) optional.
std::array<double, 4> symmetric_eigen(const Mat4& m, int n, Mat4* vectors = nullptr);
// Inertia with eigenvalues below rel_tol * max |eigenvalue| counted as zero.
Inertia inertia(const Mat4& m, int n, double rel_tol = 1e-9);

// ---- Rays (rays.cpp) --------------------------------------------------------

enum class RayKind : std::uint8_t {
  kCamera,      // a pinhole camera's rays over width x height pixels
  kGrazing,     // through a surface point at a chosen angle to the tangent plane, down to 0
  kSecondary,   // starting just off (or on) the surface, leaving or entering
  kAsymptotic,  // along or near an asymptotic direction (A near 0)
  kEpsilon,     // the near root within a few ulps of 0.0008
  kScaled,      // huge or tiny origin or direction scales
  kSpecials,    // one ray word or coefficient replaced by a special float or a neighbour
};
struct RayKindInfo {
  RayKind kind;
  std::string_view name;
  std::string_view what;
};
std::span<const RayKindInfo> ray_kinds();
const RayKindInfo* find_ray_kind(std::string_view name);

struct RayD {
  Vec3 origin{}, direction{};
};
core::Ray to_float(const RayD& r);  // each component rounded once

// A pinhole camera at `eye` looking at `target` with `up`, vertical field of
// view fov_y (radians), image width x height, one ray per pixel centre, row 0
// at the top, column 0 at the left: direction = forward + sx * right + sy * up'
// with sx = (2 (col + 0.5) / width - 1) tan(fov_y / 2) width / height and
// sy = (1 - 2 (row + 0.5) / height) tan(fov_y / 2); normalised when asked.
struct Camera {
  Vec3 eye{0, 0, -6}, target{0, 0, 0}, up{0, 1, 0};
  double fov_y = 1.1760052070951352;  // 2 atan(1/1.5): the default set's screen
  int width = 20, height = 20;
  bool normalise = true;
};
RayD camera_ray(const Camera& cam, int row, int col);

// The ray through p (on s) making `angle` radians with the tangent plane
// (0 = tangent, pi/2 = along the normal, entering against the gradient), its
// tangential part along the tangent direction at azimuth phi, starting `dist`
// before p. Where the gradient is zero (a cone's apex) a fixed normal is used.
RayD grazing_ray(const Shape& s, const Vec3& p, double angle, double phi, double dist);
// The unit normal used by grazing_ray at p (gradient direction, or the fallback).
Vec3 unit_normal(const Shape& s, const Vec3& p);
// A real direction d with d^T B d = 0 for the 3x3 block B when one exists
// (null vector, or the mix of a positive and a negative eigenvector), else
// the eigenvector of the eigenvalue smallest in magnitude. Unit length.
Vec3 asymptotic_direction(const Mat4& m, bool& exists);

// One vector set of a single family: the kind's surfaces (all kinds in turn
// when kind is null), rays of opt.rays.
void generate_surfaces(const QuadricKind* kind, const GenOptions& opt, const VectorSink& sink);
std::string surfaces_params_json(const QuadricKind* kind, const GenOptions& opt);

// Special floats, step_ulps and float_from_fields: core/float_bits.hpp.

}  // namespace quadcheck::vectors
