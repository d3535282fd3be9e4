#include "quadcheck/solver/version.hpp"

namespace quadcheck::solver {

std::optional<Version> parse_version(std::string_view text, const core::Profile& arith, std::string* error) {
  Version v;
  v.name = std::string(text);
  v.profile = arith;
  constexpr std::string_view kMutant = "mutant:", kVariant = "variant:";
  if (text.starts_with(kMutant)) {
    v.kind = Version::Kind::kMutant;
    v.mutant = find_mutant(text.substr(kMutant.size()));
    if (!v.mutant) {
      *error = "'" + std::string(text) + "' is not a mutant with a solver form (quadcheck equiv --help lists them)";
      return std::nullopt;
    }
    if (arith.eps != core::EpsCompare::kDouble) {
      *error = "mutant '" + std::string(text) + "' changes the listing's double compare: --profile needs eps=double";
      return std::nullopt;
    }
    return v;
  }
  std::string_view name = text;
  const bool tagged = name.starts_with(kVariant);
  if (tagged) name.remove_prefix(kVariant.size());
  if (const variants::Variant* var = variants::find_variant(name)) {
    if (var->spec.precision != variants::Precision::kFloat) {
      *error = "variant '" + std::string(name) + "' is in double precision: it has no symbolic form (float variants only)";
      return std::nullopt;
    }
    v.kind = Version::Kind::kVariant;
    v.spec = var->spec;
    return v;
  }
  if (!tagged) {
    if (const auto p = core::parse_profile(text)) {
      v.kind = Version::Kind::kProfile;
      v.profile = *p;
      return v;
    }
  }
  *error = "'" + std::string(text) + "' is neither a profile, a float variant nor mutant:ID";
  return std::nullopt;
}

core::Output run(const Version& v, const core::KernelInput& in) {
  switch (v.kind) {
    case Version::Kind::kProfile: return core::evaluate(in, v.profile);
    case Version::Kind::kVariant: return variants::evaluate(in, v.spec, v.profile);
    case Version::Kind::kMutant:
      return core::with_arith(v.profile, [&]<typename A>() {
        MutantScope scope(v.mutant);
        return variants::evaluate_on<MutantOps<variants::FloatOps<A>>>(in, v.spec, v.profile);
      });
  }
  return core::evaluate(in, v.profile);
}

SymOutput run_symbolic(const Version& v, const SymInput& in) {
  if (v.kind == Version::Kind::kProfile) return evaluate(in, v.profile);
  return evaluate_variant(in, v.spec, v.profile, v.mutant);
}

}  // namespace quadcheck::solver
