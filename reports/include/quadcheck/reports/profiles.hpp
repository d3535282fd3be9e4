// quadcheck reports: what the core model does under several profiles on one
// vector set, and where the profiles disagree.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "quadcheck/core/kernel.hpp"
#include "quadcheck/core/profile.hpp"

namespace quadcheck::reports {

struct ProfileTally {
  std::string name;
  std::uint64_t vectors = 0, hits = 0, misses = 0;
  std::array<std::uint64_t, 4> statuses{};                  // by core::Status
  std::array<std::uint64_t, core::kBranchCount> branches{};  // by core::Branch, over evaluated quadrics
  // Against the first profile (the reference column): vectors whose output
  // words differ in any bit, per word, and the first such vector's id.
  std::uint64_t differ = 0;
  std::array<std::uint64_t, core::layout::kOutWords> word_differs{};
  std::uint64_t hit_differs = 0;  // one hits, the other misses
  std::string first_differing_id;
};

// Accumulates one vector at a time: `outputs[k]` and `traces[k]` are the
// model's output and trace under profile k (profile 0 is the reference).
class ProfileComparison {
 public:
  explicit ProfileComparison(std::vector<std::string> names);

  void add(const std::string& id, std::span<const core::Output> outputs,
           std::span<const core::Trace> traces);

  const std::vector<ProfileTally>& tallies() const { return tallies_; }
  // A fixed-width table for people.
  std::string table() const;
  // The same as a JSON object's text.
  std::string json() const;

 private:
  std::vector<ProfileTally> tallies_;
};

}  // namespace quadcheck::reports
