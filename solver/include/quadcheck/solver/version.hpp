// quadcheck solver: a kernel version, what `quadcheck equiv X Y` compares.
//
// A version is one of
//   a profile      the model (core::evaluate, solver::evaluate) under it;
//   a variant      variants::evaluate of a named float variant (variants.hpp)
//                  under an arithmetic profile;
//   a mutant       a mutant of the gate's mutation run with a solver form
//                  (mutant.hpp), run as the listing variant with its compare.
// Each runs on floats (the replay) and on terms (the query) from the same
// templates.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "quadcheck/core/kernel.hpp"
#include "quadcheck/core/profile.hpp"
#include "quadcheck/solver/mutant.hpp"
#include "quadcheck/solver/symbolic.hpp"
#include "quadcheck/variants/variants.hpp"

namespace quadcheck::solver {

struct Version {
  enum class Kind : std::uint8_t { kProfile, kVariant, kMutant };
  Kind kind = Kind::kProfile;
  std::string name;                 // as given
  core::Profile profile{};          // the profile, or the arithmetic of a variant or mutant
  variants::Spec spec{};            // kVariant: the variant's; kMutant: the listing's (Spec{})
  const EpsMutant* mutant = nullptr;  // kMutant
  // The variants path (variant or mutant) rather than the model's templates.
  bool on_variants_path() const { return kind != Kind::kProfile; }
};

// `text` is a profile (name or spec), a float variant's name (`listing`,
// `hoist`, ...; `variant:NAME` also), or `mutant:ID`; a variant or mutant runs
// under `arith`. nullopt with *error set when it is none of them (or a
// variant without a symbolic form: double precision).
std::optional<Version> parse_version(std::string_view text, const core::Profile& arith, std::string* error);

// The version on floats (the replay): core::evaluate, variants::evaluate, or
// the listing variant on MutantOps.
core::Output run(const Version& v, const core::KernelInput& in);

// The version on terms.
SymOutput run_symbolic(const Version& v, const SymInput& in);

}  // namespace quadcheck::solver
