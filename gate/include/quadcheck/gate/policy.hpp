// quadcheck gate: what a release must meet, per vector.
//
// The default policy is bitwise: status and all 8 output words equal to the
// model's under the gate's profile (NaN words too: the model encodes each
// NaN by the profile's rule). A policy file (TOML, docs/gate.md) can instead
// allow named divergence classes with limits, for a redesigned or tolerant
// release:
//
//   [gate]
//   compare = "classes"          # "bitwise" (default) or "classes"
//   nan = "bits"                 # "bits" (default) or "any": any NaN matches any NaN
//   [classes]
//   allow = ["rounding_only"]    # oracle class names (the judge's rounding class)
//   [limits]                     # only with compare = "classes"; each optional
//   max_ulps_t = 4
//   max_ulps_point = 8
//   max_ulps_normal = 64
//
// In "classes" mode a vector whose words are not the model's passes when its
// status is the model's, its class against the oracle's exact reference (a)
// is allowed (agrees_exactly: the words are (a)'s; rounding_only: the hit and
// the index are (a)'s; anything else is backend_mismatch),
// its geometry class is the model's own (no geometry divergence beyond the
// model's), and each field's distance from the model's words is within its
// limit. Unknown keys, tables or values are errors.
#pragma once

#include <cstdint>
#include <optional>
#include <set>
#include <string>

namespace quadcheck::gate {

struct Policy {
  enum class Compare { kBitwise, kClasses } compare = Compare::kBitwise;
  bool any_nan = false;
  std::set<std::string> allow;  // oracle::class_name values
  std::optional<std::uint64_t> max_ulps_t, max_ulps_point, max_ulps_normal;
  std::string source = "default (bitwise)";  // the file it came from, for reports
};

// Reads a policy file; throws vectors::InputError "FILE:LINE: what" on any
// problem (syntax, unknown key, wrong type, unknown class name).
Policy read_policy(const std::string& path);

}  // namespace quadcheck::gate
