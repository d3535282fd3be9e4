// quadcheck judge: the summary of a judging job, its merge and its JSON
// (the OUT.summary.json schema: additive changes only).
#include <algorithm>
#include <stdexcept>
#include <string>

#include "brief.hpp"
#include "json_util.hpp"
#include "quadcheck/core/float_bits.hpp"
#include "quadcheck/judge/judge.hpp"

namespace quadcheck::judge {

namespace qo = quadcheck::oracle;

namespace detail {

Brief brief_of(const qo::Judgement& j) {
  Brief b;
  b.cls = j.cls;
  b.rounding = j.rounding;
  b.geometry = j.geometry;
  b.both_hit_a = j.vs_exact.hit_agrees && core::is_hit(j.exact_kernel.words);
  b.both_hit_b = j.vs_geometric.hit_agrees && core::is_hit(j.geometric.words);
  if (b.both_hit_a) {
    b.t_ulps = j.vs_exact.words[0].ulps;
    for (std::size_t k = 1; k < 4; ++k) b.point_ulps = std::max(b.point_ulps, j.vs_exact.words[k].ulps);
    b.bits_a = j.vs_exact.max_bits;
  }
  if (b.both_hit_b) b.bits_b = j.vs_geometric.max_bits;
  b.bound_applies = j.bound_applies;
  b.has_ratio = j.bound_applies && j.hit_errors.same_hit;
  b.worst_ratio = b.has_ratio ? j.worst_ratio : 0.0;
  b.at_risk = j.bound_applies && j.bounds.any_at_risk();
  b.bound_bug = j.bound_bug;
  return b;
}

namespace {

// The one summary of a single vector, so that add() is merge() of it.
Summary single(std::uint64_t pos, const std::string& id, const Brief& b) {
  Summary s;
  s.vectors = 1;
  if (b.bound_bug) s.bound_bugs = 1, s.first_bound_bug = id, s.first_bound_bug_pos = pos;
  s.rounding[static_cast<std::size_t>(b.rounding)] = 1;
  s.geometry[static_cast<std::size_t>(b.geometry)] = 1;
  ClassStats& c = s.cls[static_cast<std::size_t>(b.cls)];
  c.count = 1;
  c.example = id, c.example_pos = pos;
  if (b.both_hit_a) {
    c.with_hit = 1;
    c.worst_bits = b.bits_a, c.worst_id = id, c.worst_pos = pos;
    c.worst_t_ulps = b.t_ulps, c.worst_point_ulps = b.point_ulps;
  }
  if (b.both_hit_b) c.worst_bits_geometric = b.bits_b;
  c.bounded = b.bound_applies;
  if (b.has_ratio) c.with_ratio = 1, c.worst_ratio = b.worst_ratio, c.worst_ratio_id = id, c.worst_ratio_pos = pos;
  c.at_risk = b.at_risk;
  c.bound_bugs = b.bound_bug;
  return s;
}

// The first (lowest position) of two named vectors.
void take_first(std::string& id, std::uint64_t& pos, const std::string& other_id, std::uint64_t other_pos,
                bool mine, bool theirs) {
  if (theirs && (!mine || other_pos < pos)) id = other_id, pos = other_pos;
}

// The larger value; on a tie the lower position's id.
void take_worst(double& v, std::string& id, std::uint64_t& pos, double ov, const std::string& oid,
                std::uint64_t opos, bool mine, bool theirs) {
  if (!theirs) return;
  if (!mine || ov > v || (ov == v && opos < pos)) v = ov, id = oid, pos = opos;
}

}  // namespace

void add_brief(Summary& s, std::uint64_t pos, const std::string& id, const Brief& b) {
  s.merge(single(pos, id, b));
}

}  // namespace detail

void Summary::add(std::uint64_t pos, const std::string& id, const qo::Judgement& j) {
  detail::add_brief(*this, pos, id, detail::brief_of(j));
}

void Summary::merge(const Summary& o) {
  vectors += o.vectors;
  detail::take_first(first_bound_bug, first_bound_bug_pos, o.first_bound_bug, o.first_bound_bug_pos, bound_bugs > 0,
                     o.bound_bugs > 0);
  bound_bugs += o.bound_bugs;
  for (std::size_t k = 0; k < qo::kClassCount; ++k) {
    rounding[k] += o.rounding[k];
    geometry[k] += o.geometry[k];
    ClassStats& a = cls[k];
    const ClassStats& b = o.cls[k];
    detail::take_first(a.example, a.example_pos, b.example, b.example_pos, a.count > 0, b.count > 0);
    a.count += b.count;
    detail::take_worst(a.worst_bits, a.worst_id, a.worst_pos, b.worst_bits, b.worst_id, b.worst_pos, a.with_hit > 0,
                       b.with_hit > 0);
    a.with_hit += b.with_hit;
    a.worst_t_ulps = std::max(a.worst_t_ulps, b.worst_t_ulps);
    a.worst_point_ulps = std::max(a.worst_point_ulps, b.worst_point_ulps);
    a.worst_bits_geometric = std::max(a.worst_bits_geometric, b.worst_bits_geometric);
    a.bounded += b.bounded;
    detail::take_worst(a.worst_ratio, a.worst_ratio_id, a.worst_ratio_pos, b.worst_ratio, b.worst_ratio_id,
                       b.worst_ratio_pos, a.with_ratio > 0, b.with_ratio > 0);
    a.with_ratio += b.with_ratio;
    a.at_risk += b.at_risk;
    a.bound_bugs += b.bound_bugs;
  }
  counters.quads_fast += o.counters.quads_fast;
  counters.quads_exact += o.counters.quads_exact;
  counters.compares_fast += o.counters.compares_fast;
  counters.compares_exact += o.counters.compares_exact;
  counters.outputs_fast += o.counters.outputs_fast;
  counters.outputs_exact += o.counters.outputs_exact;
  counters.midpoints_exact += o.counters.midpoints_exact;
}

bool operator==(const Summary& a, const Summary& b) {
  auto c = [](const qo::Counters& x) {
    return std::array{x.quads_fast, x.quads_exact, x.compares_fast, x.compares_exact,
                      x.outputs_fast, x.outputs_exact, x.midpoints_exact};
  };
  return a.vectors_file == b.vectors_file && a.results_file == b.results_file &&
         a.judgements_file == b.judgements_file && a.backend == b.backend && a.profile == b.profile &&
         a.bound_method == b.bound_method && a.cls == b.cls && a.rounding == b.rounding &&
         a.geometry == b.geometry && a.vectors == b.vectors && a.bound_bugs == b.bound_bugs &&
         a.first_bound_bug == b.first_bound_bug && a.first_bound_bug_pos == b.first_bound_bug_pos &&
         c(a.counters) == c(b.counters);
}

json Summary::to_json() const {
  using detail::num_json;
  using detail::ulps_json;
  json o;
  o["vectors_file"] = vectors_file;
  o["results_file"] = results_file;
  o["judgements_file"] = judgements_file;
  o["backend"] = backend;
  o["profile"] = core::profile_name(profile);
  o["profile_spec"] = core::to_spec(profile);
  o["bound_method"] = qo::method_name(bound_method);
  o["vectors"] = vectors;
  o["unexplained"] = unexplained();
  o["bound_bugs"] = bound_bugs;
  json classes = json::array();
  for (std::size_t k = 0; k < qo::kClassCount; ++k) {
    const ClassStats& cs = cls[k];
    if (cs.count == 0) continue;
    json r;
    r["class"] = qo::class_name(static_cast<qo::Class>(k));
    r["count"] = cs.count;
    r["with_hit"] = cs.with_hit;
    r["worst_t_ulps"] = ulps_json(cs.worst_t_ulps);
    r["worst_point_ulps"] = ulps_json(cs.worst_point_ulps);
    r["worst_bits"] = cs.worst_bits;
    r["worst_bits_geometric"] = cs.worst_bits_geometric;
    r["example"] = cs.example;
    r["worst_id"] = cs.with_hit ? json(cs.worst_id) : json(nullptr);
    r["bounded"] = cs.bounded;
    r["with_error_to_bound"] = cs.with_ratio;
    r["worst_error_to_bound"] = cs.with_ratio ? num_json(cs.worst_ratio) : json(nullptr);
    r["worst_error_to_bound_id"] = cs.with_ratio ? json(cs.worst_ratio_id) : json(nullptr);
    r["at_risk"] = cs.at_risk;
    r["bound_bugs"] = cs.bound_bugs;
    // Positions of the ids in the input (for merging shards).
    r["example_pos"] = cs.example_pos;
    r["worst_pos"] = cs.with_hit ? json(cs.worst_pos) : json(nullptr);
    r["worst_error_to_bound_pos"] = cs.with_ratio ? json(cs.worst_ratio_pos) : json(nullptr);
    classes.push_back(std::move(r));
  }
  o["classes"] = std::move(classes);
  auto parts = [](const std::array<std::uint64_t, qo::kClassCount>& n) {
    json p = json::object();
    for (std::size_t k = 0; k < qo::kClassCount; ++k)
      if (n[k]) p[qo::class_name(static_cast<qo::Class>(k))] = n[k];
    return p;
  };
  o["rounding_parts"] = parts(rounding);
  o["geometry_parts"] = parts(geometry);
  const qo::Counters& c = counters;
  o["counters"] = json{{"quads_fast", c.quads_fast},       {"quads_exact", c.quads_exact},
                       {"compares_fast", c.compares_fast}, {"compares_exact", c.compares_exact},
                       {"outputs_fast", c.outputs_fast},   {"outputs_exact", c.outputs_exact},
                       {"midpoints_exact", c.midpoints_exact}};
  o["first_bound_bug"] = bound_bugs ? json(first_bound_bug) : json(nullptr);
  o["first_bound_bug_pos"] = bound_bugs ? json(first_bound_bug_pos) : json(nullptr);
  return o;
}

namespace {

qo::Class class_of(const std::string& name) {
  for (std::size_t k = 0; k < qo::kClassCount; ++k)
    if (name == qo::class_name(static_cast<qo::Class>(k))) return static_cast<qo::Class>(k);
  throw std::runtime_error("unknown class \"" + name + "\"");
}

const json& at(const json& j, const char* key) {
  if (!j.is_object() || !j.contains(key)) throw std::runtime_error(std::string("missing key \"") + key + "\"");
  return j.at(key);
}

std::uint64_t pos_of(const json& r, const char* key) {
  return r.contains(key) && r.at(key).is_number_unsigned() ? r.at(key).get<std::uint64_t>() : 0;
}

}  // namespace

Summary Summary::from_json(const json& j) {
  Summary s;
  try {
    s.vectors_file = at(j, "vectors_file").get<std::string>();
    s.results_file = at(j, "results_file").get<std::string>();
    s.judgements_file = at(j, "judgements_file").get<std::string>();
    s.backend = at(j, "backend").get<std::string>();
    const auto prof = core::parse_profile(at(j, "profile_spec").get<std::string>());
    if (!prof) throw std::runtime_error("bad \"profile_spec\"");
    s.profile = *prof;
    if (!qo::parse_method(at(j, "bound_method").get<std::string>(), &s.bound_method))
      throw std::runtime_error("bad \"bound_method\"");
    s.vectors = at(j, "vectors").get<std::uint64_t>();
    s.bound_bugs = at(j, "bound_bugs").get<std::uint64_t>();
    if (s.bound_bugs && j.contains("first_bound_bug") && j.at("first_bound_bug").is_string()) {
      s.first_bound_bug = j.at("first_bound_bug").get<std::string>();
      s.first_bound_bug_pos = pos_of(j, "first_bound_bug_pos");
    }
    for (const json& r : at(j, "classes")) {
      ClassStats& c = s.cls[static_cast<std::size_t>(class_of(at(r, "class").get<std::string>()))];
      c.count = at(r, "count").get<std::uint64_t>();
      c.with_hit = at(r, "with_hit").get<std::uint64_t>();
      c.worst_t_ulps = detail::ulps_of(at(r, "worst_t_ulps"));
      c.worst_point_ulps = detail::ulps_of(at(r, "worst_point_ulps"));
      c.worst_bits = at(r, "worst_bits").get<double>();
      c.worst_bits_geometric = at(r, "worst_bits_geometric").get<double>();
      c.example = at(r, "example").get<std::string>();
      c.example_pos = pos_of(r, "example_pos");
      if (c.with_hit) c.worst_id = at(r, "worst_id").get<std::string>(), c.worst_pos = pos_of(r, "worst_pos");
      c.bounded = at(r, "bounded").get<std::uint64_t>();
      c.with_ratio = at(r, "with_error_to_bound").get<std::uint64_t>();
      if (c.with_ratio) {
        c.worst_ratio = detail::num_of(at(r, "worst_error_to_bound"));
        c.worst_ratio_id = at(r, "worst_error_to_bound_id").get<std::string>();
        c.worst_ratio_pos = pos_of(r, "worst_error_to_bound_pos");
      }
      c.at_risk = at(r, "at_risk").get<std::uint64_t>();
      c.bound_bugs = at(r, "bound_bugs").get<std::uint64_t>();
    }
    for (auto [key, arr] : {std::pair{"rounding_parts", &s.rounding}, std::pair{"geometry_parts", &s.geometry}})
      for (const auto& [name, n] : at(j, key).items()) (*arr)[static_cast<std::size_t>(class_of(name))] = n.get<std::uint64_t>();
    const json& c = at(j, "counters");
    s.counters.quads_fast = at(c, "quads_fast").get<std::uint64_t>();
    s.counters.quads_exact = at(c, "quads_exact").get<std::uint64_t>();
    s.counters.compares_fast = at(c, "compares_fast").get<std::uint64_t>();
    s.counters.compares_exact = at(c, "compares_exact").get<std::uint64_t>();
    s.counters.outputs_fast = at(c, "outputs_fast").get<std::uint64_t>();
    s.counters.outputs_exact = at(c, "outputs_exact").get<std::uint64_t>();
    s.counters.midpoints_exact = at(c, "midpoints_exact").get<std::uint64_t>();
  } catch (const json::exception& e) {
    throw std::runtime_error(std::string("not a judge summary: ") + e.what());
  }
  return s;
}

std::string summary_path(const std::string& out) {
  const std::string ext = ".jsonl";
  if (out.size() > ext.size() && out.compare(out.size() - ext.size(), ext.size(), ext) == 0)
    return out.substr(0, out.size() - ext.size()) + ".summary.json";
  return out + ".summary.json";
}

}  // namespace quadcheck::judge
