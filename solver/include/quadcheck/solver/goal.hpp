// quadcheck solver: the goals of `quadcheck solve` and their purpose check.
//
// A goal is a condition on one quadric's trace or the call's words; meets()
// checks it on the model's replay (core::evaluate with a trace). This part
// has no solver in it (library quadcheck::solver_goals, without z3), so the
// gate set can check the solver's vectors it carries (gate/solver-vectors/).
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include "quadcheck/core/profile.hpp"
#include "quadcheck/vectors/vector.hpp"

namespace quadcheck::solver {

// ---- Goals -------------------------------------------------------------------

enum class Goal : std::uint8_t {
  kT0At,           // t0 of quadric 0 computed and exactly `value`
  kT1At,           // t1 of quadric 0 computed and exactly `value`
  kDiscZero,       // A != 0 and disc is a zero
  kTinyAHit,       // 0 < |A| < threshold, and the ray hits
  kTUnderInitial,  // a hit at the float just under the initial t (1000000.0625)
  kTAtInitial,     // candidate t exactly the initial t (1000000.125): not taken, a miss
  kProfileDiff,    // the 8 words differ between profiles a and b
};

struct GoalInfo {
  Goal goal;
  std::string_view name;
  std::string_view what;
};
const std::vector<GoalInfo>& goals();
std::optional<Goal> find_goal(std::string_view name);

struct GoalSpec {
  Goal goal = Goal::kT1At;
  std::uint32_t value = 0x3A51B717u;      // float(0.0008), for t0-at / t1-at
  std::uint32_t threshold = 0x0C000000u;  // 2^-103 ~ 9.9e-32, for tiny-a-hit
  core::Profile profile{};                // the profile the goal is stated in (a)
  core::Profile other{};                  // b, for profile-diff
};

// Whether the model, replaying `v`, meets the goal (the purpose check).
bool meets(const GoalSpec& g, const vectors::Vector& v);

}  // namespace quadcheck::solver
