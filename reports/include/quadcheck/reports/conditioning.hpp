// quadcheck reports: how ill-conditioned one ray-quadric hit is.
//
// The measures the error analysis (docs/error-analysis.md) says the kernel's
// errors grow with, computed in double from the float inputs, on the listing's
// own A, B, C (core::quadratic, run on doubles): the sine of the grazing
// angle between the ray and the surface, the distance along the ray, the
// closeness of the two roots (|disc| / B^2, 0 at a double root) and |A|
// (0 for a ray along a line of the surface, as for a plane or a cylinder's
// axis). Descriptors only: no kernel result is judged here.
#pragma once

#include <array>

#include "quadcheck/core/kernel.hpp"

namespace quadcheck::reports {

struct Conditioning {
  bool hit = false;            // the double roots give a hit beyond the epsilon
  double A = 0, B = 0, C = 0, disc = 0;
  double t = 0;                // the root the listing's rule takes (near root unless below epsilon)
  double sin_grazing = 0;      // |d . n| / (|d| |n|) at the hit
  double distance = 0;         // t |d|
  double double_root = 0;      // |disc| / B^2
  double abs_a = 0;            // |A|
  std::array<double, 3> point{}, normal{};  // hit point, half gradient there
};

// The quadric at q[0..9] against the ray.
Conditioning conditioning(const core::Ray& ray, const float* q);

}  // namespace quadcheck::reports
