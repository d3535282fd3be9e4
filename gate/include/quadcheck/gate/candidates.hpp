// quadcheck gate: the candidate platform profiles a backend may match.
//
// Every composition of the profile options whose behaviour can differ:
// read = int32 | lp64 with an even word beyond y (beyond=0) | lp64 with an
// odd one (beyond=0x1) (only bit 0 of beyond reaches a result, see
// core/invsqrt.hpp), times sub, nan and eps: 24 specs; plus the presets that
// spell one of these differently (csim-lp64, beyond=0x3FC00000, behaves as
// read=lp64,beyond=0x0). `quadcheck identify` matches a result file against
// each; the gate set is built to tell every pair that differs in one option
// apart.
#pragma once

#include <string>
#include <vector>

#include "quadcheck/core/profile.hpp"

namespace quadcheck::gate {

struct Candidate {
  std::string name;  // core::profile_name: the preset's name, or the canonical spec
  core::Profile profile;
};

// The 24 compositions first (read, sub, nan, eps varying slowest to fastest),
// then the presets not among them.
const std::vector<Candidate>& candidates();

// The options a candidate is made of, for "which option separates" reports.
enum class Option { kRead, kSub, kNan, kEps };
inline constexpr Option kOptions[] = {Option::kRead, Option::kSub, Option::kNan, Option::kEps};
const char* option_name(Option o);
// The value of option o in p as its spec text, e.g. "sub=ftz", "read=lp64,beyond=odd".
std::string option_value(const core::Profile& p, Option o);
// Whether p and q differ in option o (read: int32 / lp64 even / lp64 odd).
bool differs_in(const core::Profile& p, const core::Profile& q, Option o);
// Number of options p and q differ in.
int options_apart(const core::Profile& p, const core::Profile& q);

}  // namespace quadcheck::gate
