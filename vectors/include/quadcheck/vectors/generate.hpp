// quadcheck vectors: generators of vector sets, by family name.
//
// Each family is a function of its options alone (the seed included), so a
// file is reproducible from its provenance header. Add a family by adding a
// row to the table in generate.cpp; `quadcheck gen --family NAME` finds it.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <string_view>

#include "quadcheck/vectors/vector.hpp"

namespace quadcheck::vectors {

// Options every family understands. Families that take more (a later ray
// count, a vector count) get fields here; a family ignores what it does not
// use and says what it used in params_json().
struct GenOptions {
  std::uint64_t seed = 1;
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

}  // namespace quadcheck::vectors
