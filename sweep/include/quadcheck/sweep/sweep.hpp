// quadcheck sweep: how the kernel's error, its bound and its decisions at
// risk change along one conditioning parameter.
//
// Each kind builds, per parameter value, K vectors of a constructed family
// (one quadric, one ray) whose conditioning is set by the parameter, runs the
// core model, judges each result against the oracle (exact error against the
// exact-arithmetic kernel, rigorous bound, class) and tallies the medians and
// maxima of the relative errors and bounds of t and of the normal, the flip
// rate and the at-risk rate. Families and the growth each should show:
// docs/reports.md ("Sweeps") and docs/error-analysis.md.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "quadcheck/core/profile.hpp"

namespace quadcheck::sweep {

enum class Kind : std::uint8_t { kGrazing, kDistance, kScale, kDoubleRoot, kNearPlanar, kNearEps, kNearCap };
inline constexpr Kind kKinds[] = {Kind::kGrazing,    Kind::kDistance, Kind::kScale,  Kind::kDoubleRoot,
                                  Kind::kNearPlanar, Kind::kNearEps,  Kind::kNearCap};
const char* kind_name(Kind k);  // "grazing", "distance", "scale", "double-root", ...
std::optional<Kind> parse_kind(std::string_view name);
// What the parameter is, for axes and tables.
const char* parameter_name(Kind k);

struct Options {
  Kind kind = Kind::kGrazing;
  int points = 8;        // parameter values
  int per_point = 200;   // vectors per value
  std::uint64_t seed = 1;
  core::Profile profile{};
};

struct Point {
  double parameter = 0;          // the nominal value
  double measure = 0;            // its median as measured on the float inputs (e.g. sin theta)
  int vectors = 0, hits = 0;     // hits: kernel and exact kernel hit the same quadric
  double t_error = 0, t_bound = 0, t_error_max = 0;            // median relative, max relative
  double normal_error = 0, normal_bound = 0, normal_error_max = 0;  // median absolute (unit normal)
  double flip_rate = 0;          // vectors whose rounding class is a flip
  double at_risk_rate = 0;       // vectors with a decision at risk
  std::uint64_t bound_bugs = 0;  // errors above their bound (never, for a sound bound)
};

struct Fit {
  std::string field;  // "t" or "normal"
  double slope = 0;   // of log10(median error) against log10(parameter)
  int from = 0, to = 0;  // the points fitted (indices)
  double expected = 0;   // the exponent docs/error-analysis.md gives
};

struct Result {
  Options options;
  std::vector<Point> points;
  std::vector<Fit> fits;
};

// Runs a sweep; `progress(done, total)` after each vector when given.
Result run(const Options& opt, const std::function<void(std::uint64_t, std::uint64_t)>& progress = {});

// The result as JSON text, and a fixed-width table.
std::string json(const Result& r);
std::string table(const Result& r);

}  // namespace quadcheck::sweep
