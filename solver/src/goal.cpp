#include "quadcheck/solver/goal.hpp"

#include <cmath>

#include "quadcheck/core/kernel.hpp"

namespace quadcheck::solver {
namespace {
const float kJustUnderInitial = std::nextafter(core::kInitialTFinal, 0.0F);
}

const std::vector<GoalInfo>& goals() {
  static const std::vector<GoalInfo> k{
      {Goal::kT0At, "t0-at", "t0 of the quadric computed and exactly --value (default float(0.0008))"},
      {Goal::kT1At, "t1-at", "t1 of the quadric computed and exactly --value (default float(0.0008))"},
      {Goal::kDiscZero, "disc-zero", "A != 0 and disc = 0 (one root)"},
      {Goal::kTinyAHit, "tiny-a-hit", "0 < |A| < --threshold (default 2^-103), and a hit"},
      {Goal::kTUnderInitial, "t-under-initial", "a hit at t = 1000000.0625, the float just under the initial t"},
      {Goal::kTAtInitial, "t-at-initial", "the candidate t is exactly the initial t 1000000.125: not taken (miss)"},
      {Goal::kProfileDiff, "profile-diff", "the 8 words differ between --profile and --other"},
  };
  return k;
}

std::optional<Goal> find_goal(std::string_view name) {
  for (const auto& g : goals())
    if (g.name == name) return g.goal;
  return std::nullopt;
}

bool meets(const GoalSpec& g, const vectors::Vector& v) {
  core::Trace tr;
  const core::Output o = core::evaluate(v.input(), g.profile, &tr);
  if (tr.quads.empty()) return false;  // no quadric evaluated (num_quads outside 1..50)
  const core::QuadTrace& q = tr.quads[0];
  const bool computed = q.branch != core::Branch::kAZero && q.branch != core::Branch::kDiscNegative;
  switch (g.goal) {
    case Goal::kT0At: return computed && core::bits(q.t0) == g.value;
    case Goal::kT1At: return computed && core::bits(q.t1) == g.value;
    case Goal::kDiscZero: return q.branch != core::Branch::kAZero && q.disc == 0.0F;
    case Goal::kTinyAHit:
      return o.hit() && q.A != 0.0F && std::fabs(q.A) < core::from_bits(g.threshold);
    case Goal::kTUnderInitial: return o.hit() && core::same_bits(o.words[0], kJustUnderInitial);
    case Goal::kTAtInitial: return !o.hit() && core::same_bits(q.t_final, core::kInitialTFinal);
    case Goal::kProfileDiff: {
      const core::Output p = core::evaluate(v.input(), g.other);
      for (std::size_t k = 0; k < o.words.size(); ++k)
        if (!core::same_bits(o.words[k], p.words[k])) return true;
      return false;
    }
  }
  return false;
}

}  // namespace quadcheck::solver
