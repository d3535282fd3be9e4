// quadcheck gate: the gate vector set (`quadcheck gen --set gate`).
//
// A compact, seeded, bit-reproducible set of vectors, each built to
// discriminate one thing, named by its id: "gate/<purpose>/<detail>". The
// purposes (docs/gate.md lists them with their constructions):
//   num_quads, slot, tie, zero_candidate       the count, slots and the scan
//   a_zero, disc_zero, eps_t0, eps_t1, cap     each decision at its boundary, +-1 float
//   sep_nan, sep_sub (and eps_t1, a_zero, ...)  platform options told apart
//   word_ray, word_coef, word_out              every input word observably used
//   order                                      a fused or reassociated value changes an output word (order.hpp)
//   hard                                       hard cases of the existing families
//   solver                                     found by `quadcheck solve` (gate/solver-vectors/)
// Every vector is replayed through the model before it is kept: a vector
// that does not discriminate what its purpose claims is dropped (counted).
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "quadcheck/solver/goal.hpp"
#include "quadcheck/vectors/vector.hpp"

namespace quadcheck::gate {

inline constexpr std::size_t kGateSetMax = 20000;

// "gate/<purpose>/..." -> "<purpose>"; another id -> "other".
std::string purpose_of(std::string_view id);

struct GateSet {
  std::vector<vectors::Vector> vectors;
  std::map<std::string, std::size_t> per_purpose;
  std::size_t dropped = 0;  // candidates whose claim the model did not confirm
  // Candidate profile pairs (one option apart) no vector separates; empty
  // when every pair is told apart.
  std::vector<std::string> unseparated;
};

GateSet make_gate_set(std::uint64_t seed);

// The solver's vectors the set carries (gate/solver-vectors/*.jsonl, compiled
// in): id gate/solver/<detail>, the goal they were found for (from the
// file's provenance header) and that header's params (goal, template,
// solver, seconds, ...). Throws on a malformed file (naming it).
struct SolverVector {
  std::string detail;
  solver::GoalSpec goal;
  std::string params;
  vectors::Vector vector;
};
std::vector<SolverVector> solver_vectors();
// Parameters for the provenance header (seed, purposes and counts).
std::string gate_set_params_json(const GateSet& set, std::uint64_t seed);

}  // namespace quadcheck::gate
