// quadcheck oracle, internal: shared between the analysis and the judge.
#pragma once

#include <atomic>
#include <cstdint>

#include "quadcheck/oracle/oracle.hpp"

namespace quadcheck::oracle::detail {

// The only shared state: relaxed atomic counters.
struct CounterCells {
  std::atomic<std::uint64_t> quads_fast{0}, quads_exact{0}, compares_fast{0}, compares_exact{0},
      outputs_fast{0}, outputs_exact{0}, midpoints_exact{0}, hits_fast{0}, hits_exact{0}, quads_tight{0},
      outputs_tight{0}, hits_tight{0}, fields_fast{0}, fields_exact{0};
};
CounterCells& cells();

// Fills exact_branch, the candidates and the per-quadric geometry kind from
// the exact decisions; false when the case analysis misses a case (a bug).
bool derive(QuadInfo& qi);
Domain domain_of(const vectors::Vector& v);
Analysis analyze_impl(const vectors::Vector& v, const Options& opt, bool want_a, bool want_b);

}  // namespace quadcheck::oracle::detail
