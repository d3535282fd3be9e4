#include "quadcheck/reports/profiles.hpp"

#include <cstdio>
#include <nlohmann/json.hpp>

namespace quadcheck::reports {

ProfileComparison::ProfileComparison(std::vector<std::string> names) {
  for (auto& n : names) {
    ProfileTally t;
    t.name = std::move(n);
    tallies_.push_back(std::move(t));
  }
}

void ProfileComparison::add(const std::string& id, std::span<const core::Output> outputs,
                            std::span<const core::Trace> traces) {
  const core::Output& ref = outputs[0];
  for (std::size_t k = 0; k < tallies_.size(); ++k) {
    ProfileTally& t = tallies_[k];
    const core::Output& o = outputs[k];
    ++t.vectors;
    ++t.statuses[static_cast<std::size_t>(o.status)];
    if (o.status == core::Status::kOk || o.status == core::Status::kCountNegative)
      (o.hit() ? t.hits : t.misses) += 1;
    const core::Trace& tr = traces[k];
    for (std::int32_t q = 0; q < tr.evaluated; ++q)
      ++t.branches[static_cast<std::size_t>(tr.quads[static_cast<std::size_t>(q)].branch)];
    bool differs = false;
    for (std::size_t w = 0; w < core::layout::kOutWords; ++w) {
      if (core::bits(o.words[w]) != core::bits(ref.words[w])) {
        ++t.word_differs[w];
        differs = true;
      }
    }
    if (o.hit() != ref.hit()) ++t.hit_differs;
    if (differs) {
      if (t.differ == 0) t.first_differing_id = id;
      ++t.differ;
    }
  }
}

namespace {
constexpr const char* kWordNames[core::layout::kOutWords] = {"t", "px", "py", "pz",
                                                             "nx", "ny", "nz", "index"};
std::string u64(std::uint64_t v) { return std::to_string(v); }
}  // namespace

std::string ProfileComparison::table() const {
  std::string s;
  char line[512];
  std::snprintf(line, sizeof line, "%-18s %8s %8s %8s %9s | %9s %9s %9s %9s %9s\n", "profile", "vectors",
                "hits", "misses", "not-ok", "a_zero", "disc<0", "behind", "near_root", "far_root");
  s += line;
  for (const auto& t : tallies_) {
    const std::uint64_t not_ok = t.vectors - t.statuses[0];
    std::snprintf(line, sizeof line, "%-18s %8s %8s %8s %9s | %9s %9s %9s %9s %9s\n", t.name.c_str(),
                  u64(t.vectors).c_str(), u64(t.hits).c_str(), u64(t.misses).c_str(), u64(not_ok).c_str(),
                  u64(t.branches[0]).c_str(), u64(t.branches[1]).c_str(), u64(t.branches[2]).c_str(),
                  u64(t.branches[3]).c_str(), u64(t.branches[4]).c_str());
    s += line;
  }
  s += "\nWhere each profile's output words differ from " + tallies_.front().name + ":\n";
  std::snprintf(line, sizeof line, "%-18s %8s %8s |", "profile", "vectors", "hit/miss");
  s += line;
  for (const char* w : kWordNames) {
    std::snprintf(line, sizeof line, " %6s", w);
    s += line;
  }
  s += "  first id\n";
  for (std::size_t k = 1; k < tallies_.size(); ++k) {
    const auto& t = tallies_[k];
    std::snprintf(line, sizeof line, "%-18s %8s %8s |", t.name.c_str(), u64(t.differ).c_str(),
                  u64(t.hit_differs).c_str());
    s += line;
    for (auto d : t.word_differs) {
      std::snprintf(line, sizeof line, " %6s", u64(d).c_str());
      s += line;
    }
    s += "  " + (t.differ ? t.first_differing_id : std::string("-")) + "\n";
  }
  return s;
}

std::string ProfileComparison::json() const {
  nlohmann::ordered_json j = nlohmann::ordered_json::array();
  for (const auto& t : tallies_) {
    nlohmann::ordered_json p;
    p["profile"] = t.name;
    p["vectors"] = t.vectors;
    p["hits"] = t.hits;
    p["misses"] = t.misses;
    nlohmann::ordered_json st, br, wd;
    for (std::size_t k = 0; k < t.statuses.size(); ++k)
      st[core::status_name(static_cast<core::Status>(k))] = t.statuses[k];
    for (std::size_t k = 0; k < t.branches.size(); ++k)
      br[core::branch_name(static_cast<core::Branch>(k))] = t.branches[k];
    for (std::size_t k = 0; k < t.word_differs.size(); ++k) wd[kWordNames[k]] = t.word_differs[k];
    p["statuses"] = st;
    p["branches"] = br;
    p["differs_from"] = tallies_.front().name;
    p["vectors_differ"] = t.differ;
    p["hit_differs"] = t.hit_differs;
    p["word_differs"] = wd;
    p["first_differing_id"] = t.first_differing_id;
    j.push_back(p);
  }
  return j.dump(2);
}

}  // namespace quadcheck::reports
