// quadcheck judge: what the summary needs of one judgement (computed on the
// worker threads, added in input order).
#pragma once

#include <algorithm>
#include <cstdint>
#include <string>

#include "quadcheck/judge/judge.hpp"

namespace quadcheck::judge::detail {

struct Brief {
  oracle::Class cls = oracle::Class::kUnexplained, rounding = oracle::Class::kUnexplained,
                geometry = oracle::Class::kUnexplained;
  bool both_hit_a = false, both_hit_b = false;
  std::uint64_t t_ulps = 0, point_ulps = 0;
  double bits_a = 0, bits_b = 0;
  bool bound_applies = false, has_ratio = false, at_risk = false, bound_bug = false;
  double worst_ratio = 0;
};

Brief brief_of(const oracle::Judgement& j);
void add_brief(Summary& s, std::uint64_t pos, const std::string& id, const Brief& b);

}  // namespace quadcheck::judge::detail
