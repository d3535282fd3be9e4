// quadcheck judge: JSON spellings of numbers shared by the record and the summary.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>

#include "quadcheck/judge/judge.hpp"

namespace quadcheck::judge::detail {

// ULPs as JSON: an integer, or null when exactly one side is NaN (kNanUlps).
inline json ulps_json(std::uint64_t u) { return u == core::kNanUlps ? json(nullptr) : json(u); }
inline std::uint64_t ulps_of(const json& j) { return j.is_null() ? core::kNanUlps : j.get<std::uint64_t>(); }

// A bound or ratio as JSON: a number, "inf" (no finite bound), or null (NaN:
// not defined).
inline json num_json(double x) {
  if (x != x) return nullptr;
  if (x == std::numeric_limits<double>::infinity()) return "inf";
  return x;
}
inline double num_of(const json& j) {
  if (j.is_null()) return std::numeric_limits<double>::quiet_NaN();
  if (j.is_string()) return std::numeric_limits<double>::infinity();
  return j.get<double>();
}

}  // namespace quadcheck::judge::detail
