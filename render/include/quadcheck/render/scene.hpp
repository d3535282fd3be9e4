// quadcheck render: a scene of the paper's ray caster, and its file format.
//
// A scene is an eye looking at a point through a square-pixel screen, point
// lights, and quadrics (ten coefficients each, in the kernel buffer's order
// a..j, layout.hpp) with a colour. The file format is line-based text
// (docs/reports.md, "Render"):
//
//   # a comment, to the end of the line; blank lines are ignored
//   camera EX EY EZ  LX LY LZ  FOV     eye, point looked at, vertical field of view in degrees
//   light X Y Z                        a white point light (any number; none: one above the eye)
//   quadric A B C D E F G H I J [R G B]  coefficients a..j, optional colour in [0, 1]
//   sphere CX CY CZ RADIUS [R G B]     the quadric of a sphere
//
// Every problem is a vectors::InputError "FILE:LINE: what".
#pragma once

#include <array>
#include <string>
#include <vector>

#include "quadcheck/vectors/vector.hpp"

namespace quadcheck::render {

struct Camera {
  std::array<double, 3> eye{0, 1, 6};
  std::array<double, 3> look_at{0, 0, 0};
  double fov_degrees = 45;
};

struct Object {
  vectors::Coeffs coeffs{};          // a..j as the kernel reads them
  std::array<double, 3> colour{0.8, 0.8, 0.8};
};

struct Scene {
  Camera camera;
  std::vector<std::array<double, 3>> lights;  // empty: one light above and behind the eye
  std::vector<Object> objects;
};

// The coefficients of a sphere and of an axis-aligned ellipsoid.
vectors::Coeffs sphere(double cx, double cy, double cz, double r);
vectors::Coeffs ellipsoid(std::array<double, 3> centre, std::array<double, 3> radii);

// The default scene: three spheres, an ellipsoid, a vertical cylinder and a
// floor plane (a quadric with A == 0 for every ray, which the kernel skips).
Scene default_scene();

// Parses the text of a scene file; `file` names it in errors.
Scene parse_scene(const std::string& text, const std::string& file);
// Reads and parses a file (InputError "FILE:0: cannot open" when unreadable).
Scene read_scene(const std::string& path);

}  // namespace quadcheck::render
