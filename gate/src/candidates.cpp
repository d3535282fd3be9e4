// The candidate profiles (candidates.hpp).
#include "quadcheck/gate/candidates.hpp"

namespace quadcheck::gate {
namespace {

// 0 int32, 1 lp64 with an even word beyond y, 2 lp64 with an odd one.
int read_kind(const core::Profile& p) {
  if (p.read == core::InvSqrtRead::kInt32) return 0;
  return (p.beyond & 1u) ? 2 : 1;
}

}  // namespace

const std::vector<Candidate>& candidates() {
  static const std::vector<Candidate> all = [] {
    std::vector<Candidate> c;
    using core::Profile;
    for (int r = 0; r < 3; ++r)
      for (auto sub : {core::Subnormals::kIeee, core::Subnormals::kFlushToZero})
        for (auto nan : {core::NanMode::kX86, core::NanMode::kCanonical})
          for (auto eps : {core::EpsCompare::kDouble, core::EpsCompare::kFloat}) {
            Profile p;
            p.read = r == 0 ? core::InvSqrtRead::kInt32 : core::InvSqrtRead::kLp64;
            p.beyond = r == 2 ? 1u : 0u;
            p.sub = sub;
            p.nan = nan;
            p.eps = eps;
            c.push_back({core::profile_name(p), p});
          }
    for (const auto& preset : core::kPresets) {
      bool known = false;
      for (const auto& x : c) known = known || x.profile == preset.profile;
      if (!known) c.push_back({std::string(preset.name), preset.profile});
    }
    return c;
  }();
  return all;
}

const char* option_name(Option o) {
  switch (o) {
    case Option::kRead: return "read";
    case Option::kSub: return "sub";
    case Option::kNan: return "nan";
    case Option::kEps: return "eps";
  }
  return "?";
}

std::string option_value(const core::Profile& p, Option o) {
  switch (o) {
    case Option::kRead: {
      const int r = read_kind(p);
      return r == 0 ? "read=int32" : r == 1 ? "read=lp64,beyond=even" : "read=lp64,beyond=odd";
    }
    case Option::kSub: return p.sub == core::Subnormals::kIeee ? "sub=ieee" : "sub=ftz";
    case Option::kNan: return p.nan == core::NanMode::kX86 ? "nan=x86" : "nan=canonical";
    case Option::kEps: return p.eps == core::EpsCompare::kDouble ? "eps=double" : "eps=float";
  }
  return "?";
}

bool differs_in(const core::Profile& p, const core::Profile& q, Option o) {
  switch (o) {
    case Option::kRead: return read_kind(p) != read_kind(q);
    case Option::kSub: return p.sub != q.sub;
    case Option::kNan: return p.nan != q.nan;
    case Option::kEps: return p.eps != q.eps;
  }
  return false;
}

int options_apart(const core::Profile& p, const core::Profile& q) {
  int n = 0;
  for (Option o : kOptions) n += differs_in(p, q, o) ? 1 : 0;
  return n;
}

}  // namespace quadcheck::gate
