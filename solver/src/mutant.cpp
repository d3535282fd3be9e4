#include "quadcheck/solver/mutant.hpp"

namespace quadcheck::solver {

const char* cmp_name(Cmp op) {
  switch (op) {
    case Cmp::kLt: return "<";
    case Cmp::kLe: return "<=";
    case Cmp::kGt: return ">";
    case Cmp::kGe: return ">=";
    case Cmp::kNe: return "!=";
  }
  return "?";
}

std::span<const EpsMutant> mutants() {
  constexpr double kF = static_cast<double>(0.0008F);  // the literal 0.0008F
  static const EpsMutant m[] = {
      {"L127:ror:15:<-><=", false, Cmp::kLe, 0.0008, "if (t1 <= 0.0008) {"},
      {"L127:ror:15:<->>", false, Cmp::kGt, 0.0008, "if (t1 > 0.0008) {"},
      {"L127:ror:15:<->!=", false, Cmp::kNe, 0.0008, "if (t1 != 0.0008) {"},
      {"L127:lit:17:0.0008->0.00080008", false, Cmp::kLt, 0.00080008, "if (t1 < 0.00080008) {"},
      {"L127:lit:17:0.0008->0.0008F", false, Cmp::kLt, kF, "if (t1 < 0.0008F) {"},
      {"L131:ror:15:>->>=", true, Cmp::kGe, 0.0008, "if (t0 >= 0.0008) {"},
      {"L131:ror:15:>-><", true, Cmp::kLt, 0.0008, "if (t0 < 0.0008) {"},
      {"L131:ror:15:>->!=", true, Cmp::kNe, 0.0008, "if (t0 != 0.0008) {"},
      {"L131:lit:17:0.0008->0.00080008", true, Cmp::kGt, 0.00080008, "if (t0 > 0.00080008) {"},
      {"L131:lit:17:0.0008->0.0008F", true, Cmp::kGt, kF, "if (t0 > 0.0008F) {"},
  };
  return m;
}

const EpsMutant* find_mutant(std::string_view id) {
  for (const EpsMutant& m : mutants())
    if (m.id == id) return &m;
  return nullptr;
}

namespace {
thread_local const EpsMutant* g_mutant = nullptr;
}
const EpsMutant* current_mutant() { return g_mutant; }
MutantScope::MutantScope(const EpsMutant* m) : saved_(g_mutant) { g_mutant = m; }
MutantScope::~MutantScope() { g_mutant = saved_; }

}  // namespace quadcheck::solver
