// quadcheck solver: goals, templates, queries (`quadcheck solve`, `quadcheck equiv`).
//
// A template fixes a quadric's structure and a ray and leaves a few input
// words free; a goal is a condition on the model's terms (symbolic.hpp). A
// query asks z3 for free words meeting the goal, under a time limit; every
// vector found is replayed through the model (core::evaluate) and its purpose
// checked before it is returned.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "quadcheck/core/profile.hpp"
#include "quadcheck/solver/goal.hpp"
#include "quadcheck/vectors/vector.hpp"

namespace quadcheck::solver {

struct Version;

// ---- Templates ---------------------------------------------------------------

// One input word of a template: fixed to a float, or a free variable (slots
// naming the same variable share it).
struct Slot {
  std::optional<float> fixed;
  std::string var;
};

// Words in buffer order: px py pz dx dy dz, then a b c d e f g h i j.
inline constexpr std::size_t kTemplateWords = 16;

struct Template {
  std::string_view name;
  std::string_view what;
  std::array<Slot, kTemplateWords> slots;
};

const std::vector<Template>& templates();
const Template* find_template(std::string_view name);
std::vector<std::string> free_vars(const Template& t);

// ---- Queries -----------------------------------------------------------------

enum class Verdict : std::uint8_t { kSat, kUnsat, kUnknown };
constexpr const char* verdict_name(Verdict v) {
  switch (v) {
    case Verdict::kSat: return "sat";
    case Verdict::kUnsat: return "unsat";
    case Verdict::kUnknown: return "unknown";
  }
  return "?";
}

struct Found {
  Verdict verdict = Verdict::kUnknown;
  double seconds = 0;
  std::string reason;                    // why unknown (z3's reason), or what was checked
  std::optional<vectors::Vector> vector; // with kSat: replayed and checked
};

// The solver's name and version, for provenance ("z3 4.8.12").
std::string solver_name();

// Finds a vector of template `t` meeting `g` within `timeout_s` seconds. A sat
// answer whose vector fails the replay check throws std::logic_error (the
// symbolic path and the model disagree: a bug).
Found solve(const GoalSpec& g, const Template& t, double timeout_s);

// ---- Equivalence -------------------------------------------------------------

struct Equivalence {
  Verdict verdict = Verdict::kUnknown;  // kUnsat: equivalent; kSat: a distinguishing vector
  std::string stage;                    // "local" or "path"
  std::vector<std::string> steps;       // one line per check, with its time
  double seconds = 0;
  std::optional<vectors::Vector> vector;
};

// Proves that profiles a and b give the same 8 words on every input of `t`,
// or finds a vector where they differ. First the sub-expressions the profiles
// change, over all their inputs (if each is the same function, so is the
// path); then the whole path on the template. A time-out is kUnknown.
Equivalence equiv(const core::Profile& a, const core::Profile& b, const Template& t, double timeout_s);

// The same for two kernel versions (version.hpp): profiles, float variants,
// mutants. Local sub-expressions are compared only between versions of the
// same code (two profiles of the model; variants and mutants under one
// profile); the model against a variant or mutant goes to the whole path.
// Each local query gets min(timeout_s, 5) seconds; a distinguishing vector
// is replayed on floats (solver::run) and must give other words or status.
Equivalence equiv(const Version& a, const Version& b, const Template& t, double timeout_s);

// Whether a and b give other words (or status) on `in`, on floats.
bool versions_differ(const Version& a, const Version& b, const core::KernelInput& in);

}  // namespace quadcheck::solver
