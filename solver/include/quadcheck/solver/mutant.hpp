// quadcheck solver: mutants of the gate's mutation run as kernel versions.
//
// gate/mutation/mutate.py mutates the listing's source text; a mutant that
// no gate vector kills is either equivalent or a hole of the gate set. For
// `quadcheck equiv` to decide, a mutant must be a version the model and the
// solver can run. The ones given that form here are the mutants of the two
// epsilon tests (`if (t1 < 0.0008)`, `if (t0 > 0.0008)`): another compare
// operator or another literal. They run as the listing variant
// (variants::Spec{}) on MutantOps, which replaces the one compare: in the
// listing under eps=double, Ops::lt_double is the t1 test and
// Ops::gt_double the t0 test, and nothing else calls them.
// docs/solver.md, "`quadcheck equiv`".
#pragma once

#include <cstdint>
#include <span>
#include <string_view>

namespace quadcheck::solver {

enum class Cmp : std::uint8_t { kLt, kLe, kGt, kGe, kNe };
const char* cmp_name(Cmp op);

// One mutant of an epsilon test: the t0 test (`t0 > 0.0008`) or the t1 test
// (`t1 < 0.0008`) with operator `op` and the binary64 `literal` (a float
// literal such as 0.0008F is its float's value: the C compare of two floats
// is the compare of their exact values).
struct EpsMutant {
  std::string_view id;  // mutate.py's id, e.g. "L131:lit:17:0.0008->0.0008F"
  bool t0;              // the t0 test; else the t1 test
  Cmp op;
  double literal;
  std::string_view text;  // the mutated line, as mutate.py --list prints it
};

// Every mutant with a solver form (tests/solver checks each id is one that
// mutate.py --list prints, with the same text).
std::span<const EpsMutant> mutants();
const EpsMutant* find_mutant(std::string_view id);

// The float compare of the mutated test, on a concrete float.
inline bool compare_double(float t, Cmp op, double c) {
  const double x = t;
  switch (op) {
    case Cmp::kLt: return x < c;
    case Cmp::kLe: return x <= c;
    case Cmp::kGt: return x > c;
    case Cmp::kGe: return x >= c;
    case Cmp::kNe: return x != c;
  }
  return false;
}

// The mutant in force on this thread (nullptr: none), set by a MutantScope.
const EpsMutant* current_mutant();
class MutantScope {
 public:
  explicit MutantScope(const EpsMutant* m);
  ~MutantScope();
  MutantScope(const MutantScope&) = delete;
  MutantScope& operator=(const MutantScope&) = delete;

 private:
  const EpsMutant* saved_;
};

// An Ops policy (variants::FloatOps<...> or solver::SymVariantOps) whose
// epsilon compares are the current mutant's. compare_double is found for
// floats here and for solver::Sym terms by argument-dependent lookup.
template <typename Base>
struct MutantOps : Base {
  using V = typename Base::Value;
  using ValueOnly = MutantOps<typename Base::ValueOnly>;
  static auto lt_double(const V& t, double c) {  // the t1 test
    const EpsMutant* m = current_mutant();
    if (m && !m->t0) return compare_double(t, m->op, m->literal);
    return Base::lt_double(t, c);
  }
  static auto gt_double(const V& t, double c) {  // the t0 test
    const EpsMutant* m = current_mutant();
    if (m && m->t0) return compare_double(t, m->op, m->literal);
    return Base::gt_double(t, c);
  }
};

}  // namespace quadcheck::solver
