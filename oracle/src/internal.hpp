// quadcheck oracle, internal: shared between the analysis and the judge.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <iterator>

#include "quadcheck/core/float_bits.hpp"

#include "quadcheck/oracle/oracle.hpp"

namespace quadcheck::oracle::detail {

// The only shared state: relaxed atomic counters.
struct CounterCells {
  std::atomic<std::uint64_t> quads_fast{0}, quads_exact{0}, compares_fast{0}, compares_exact{0},
      outputs_fast{0}, outputs_exact{0}, midpoints_exact{0}, hits_fast{0}, hits_exact{0}, quads_tight{0},
      outputs_tight{0}, hits_tight{0}, fields_fast{0}, fields_exact{0};
};
CounterCells& cells();

// The first earlier quadric of a vector with the same coefficient words,
// through a small open-addressing table of their hashes (n <= 50 < 64
// slots). A quadric repeated word for word has the same exact values along
// the ray, so analyze() and check_certified() take the first one's results
// (fuzz inputs repeat quadrics often: the mutator duplicates them, and
// crossover and short raw inputs repeat them too).
struct RepeatTable {
  static constexpr std::size_t kSlots = 64;
  std::uint64_t hash[kSlots];
  std::int32_t index[kSlots];
  RepeatTable() { std::fill(std::begin(index), std::end(index), -1); }
  static std::uint64_t hash_of(const float* q) {
    std::uint64_t h = 0xcbf29ce484222325ULL;  // FNV-1a over the ten words
    for (std::size_t k = 0; k < core::layout::kCoeffsPerQuad; ++k) h = (h ^ core::bits(q[k])) * 0x100000001b3ULL;
    return h;
  }
  // The earlier quadric with these words, or -1 after recording x.
  std::int32_t find_or_add(const vectors::Vector& v, std::size_t x) {
    const std::uint64_t h = hash_of(v.quads[x].data());
    for (std::size_t s = h % kSlots;; s = (s + 1) % kSlots) {
      if (index[s] < 0) {
        hash[s] = h, index[s] = static_cast<std::int32_t>(x);
        return -1;
      }
      if (hash[s] == h && core::same_words(v.quads[static_cast<std::size_t>(index[s])], v.quads[x])) return index[s];
    }
  }
};

// Fills exact_branch, the candidates and the per-quadric geometry kind from
// the exact decisions; false when the case analysis misses a case (a bug).
bool derive(QuadInfo& qi);
Domain domain_of(const vectors::Vector& v);
Analysis analyze_impl(const vectors::Vector& v, const Options& opt, bool want_a, bool want_b);

}  // namespace quadcheck::oracle::detail
