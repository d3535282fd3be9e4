#include "quadcheck/reports/conditioning.hpp"

#include <cmath>

namespace quadcheck::reports {
namespace {

// The listing's order of operations on doubles (no rounding to float).
struct DoubleOps {
  static double load(float x) { return x; }
  static double constant(float c) { return c; }
  static double add(double a, double b) { return a + b; }
  static double mul(double a, double b) { return a * b; }
};

}  // namespace

Conditioning conditioning(const core::Ray& ray, const float* q) {
  Conditioning c;
  const auto abc = core::quadratic<DoubleOps>(q, ray);
  c.A = abc.A;
  c.B = abc.B;
  c.C = abc.C;
  c.abs_a = std::fabs(c.A);
  c.disc = c.B * c.B - 4 * c.A * c.C;
  c.double_root = c.B != 0 ? std::fabs(c.disc) / (c.B * c.B) : (c.disc == 0 ? 0.0 : INFINITY);
  if (c.A == 0 || !(c.disc >= 0) || !std::isfinite(c.disc)) return c;
  const double s = std::sqrt(c.disc);
  const double t0 = (-c.B - s) / (2 * c.A), t1 = (-c.B + s) / (2 * c.A);
  if (t0 > core::kEpsilon) c.t = t0;
  else if (t1 > core::kEpsilon) c.t = t1;
  else return c;
  c.hit = std::isfinite(c.t);
  double dd = 0, nn = 0, dn = 0;
  for (std::size_t k = 0; k < 3; ++k) c.point[k] = ray.origin[k] + c.t * double(ray.direction[k]);
  for (std::size_t r = 0; r < 3; ++r) {
    const auto& m = core::layout::kGradientRows[r];
    c.normal[r] = q[m[0]] * c.point[0] + q[m[1]] * c.point[1] + q[m[2]] * c.point[2] + double(q[m[3]]);
    dd += double(ray.direction[r]) * ray.direction[r];
    nn += c.normal[r] * c.normal[r];
    dn += double(ray.direction[r]) * c.normal[r];
  }
  c.distance = c.t * std::sqrt(dd);
  c.sin_grazing = dd > 0 && nn > 0 ? std::fabs(dn) / std::sqrt(dd * nn) : 0.0;
  return c;
}

}  // namespace quadcheck::reports
