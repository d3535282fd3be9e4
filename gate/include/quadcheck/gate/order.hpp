// quadcheck gate: order variants of the listing's sums and products, and the
// model run with one of them in place (the gate set's `order` vectors).
//
// The listing evaluates each sum and product left to right, one rounding per
// operation. A variant recomputes one named value of a one-quadric vector
// another way, from the model's own operands: fused (every add with a product
// operand contracted into one fmaf, as -ffp-contract=fast would), reassociated
// (the sum added right to left), or with the int 2 multiplied last
// ((2*b)*px*py as 2*((b*px)*py)). The values: A, B, C, disc, each coordinate
// of the hit point, each row of the half gradient, and |n|^2.
//
// evaluate_replacing() runs the whole model (core::evaluate_with, the
// intended profile) with that one value replaced by the variant's and
// everything downstream computed by the model: the output a kernel built with
// that one reordering gives (the mutants of gate/mutation/mutate.py).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "quadcheck/core/kernel.hpp"
#include "quadcheck/vectors/vector.hpp"

namespace quadcheck::gate {

enum class OrderSite { kA, kB, kC, kDisc, kPoint, kGradient, kNorm2 };

struct OrderVariant {
  std::string name;        // "<value>_<fused|reassociated|product>", e.g. "gradient_fused"
  OrderSite site;
  std::size_t component;   // the coordinate (kPoint) or row (kGradient); 0 otherwise
  float model;             // the model's value there (the trace's)
  float value;             // the variant's value
};

// Every variant whose value differs from the model's (by encoding) for a
// vector with exactly one quadric; empty for any other vector. Values of the
// hit path only when the model hits; disc only when A != 0.
std::vector<OrderVariant> order_variants(const vectors::Vector& v);

// The model's output under the intended profile with the variant's value in
// place of the model's. Throws std::logic_error when the vector has not
// exactly one quadric or the value replaced is not the model's `model` value
// (the op count that locates it no longer matches the listing's templates).
core::Output evaluate_replacing(const vectors::Vector& v, const OrderVariant& variant);

// True when evaluate_replacing changes the status or some output word.
bool changes_output(const vectors::Vector& v, const OrderVariant& variant);

}  // namespace quadcheck::gate
