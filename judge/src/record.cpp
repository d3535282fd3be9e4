// quadcheck judge: the judgement record's JSON line (docs/oracle.md,
// "quadcheck judge"). Additive changes only: scripts key on these fields.
#include <cstddef>
#include <limits>
#include <string>

#include "json_util.hpp"
#include "quadcheck/core/kernel.hpp"
#include "quadcheck/judge/judge.hpp"

namespace quadcheck::judge {
namespace {

namespace qo = quadcheck::oracle;

json metrics_json(const qo::Metrics& m) {
  json o;
  o["hit_agrees"] = m.hit_agrees;
  o["index_agrees"] = m.index_agrees;
  json u = json::array(), b = json::array();
  for (const auto& w : m.words) {
    u.push_back(detail::ulps_json(w.ulps));
    b.push_back(w.bits);
  }
  o["ulps"] = std::move(u);
  o["bits"] = std::move(b);
  o["max_bits"] = m.max_bits;
  o["normal_angle"] = m.normal_angle;              // NaN (undefined) is written as null
  o["normal_length_error"] = m.normal_length_error;
  return o;
}

// {"t": x, "point": [..], "normal": [..]} of three getters.
template <typename F>
json fields_json(F&& get) {
  json o;
  o[qo::field_name(qo::Field::kT)] = detail::num_json(get(0, 0));
  json p = json::array(), n = json::array();
  for (std::size_t k = 0; k < 3; ++k) p.push_back(detail::num_json(get(1, k)));
  for (std::size_t k = 0; k < 3; ++k) n.push_back(detail::num_json(get(2, k)));
  o[qo::field_name(qo::Field::kPoint)] = std::move(p);
  o[qo::field_name(qo::Field::kNormal)] = std::move(n);
  return o;
}

// The bound beside the measured error (docs/oracle.md, "quadcheck judge").
void bound_fields(json& o, const qo::Judgement& j) {
  if (!j.bound_applies) {
    o["bound"] = nullptr;
    o["bound_reason"] = j.bound_reason;
    o["error"] = nullptr;
    o["error_to_bound"] = nullptr;
    o["at_risk"] = nullptr;
    o["bound_bug"] = nullptr;
    return;
  }
  const qo::VectorBounds& b = j.bounds;
  if (b.index >= 0) {
    o["bound"] = fields_json([&](int f, std::size_t k) { return f == 0 ? b.t : f == 1 ? b.point[k] : b.normal[k]; });
  } else {
    o["bound"] = json::object();  // a miss: no t, point or normal
  }
  const qo::HitCheck& h = j.hit_errors;
  if (h.same_hit) {
    o["error"] = fields_json([&](int f, std::size_t k) {
      const qo::FieldCheck& c = f == 0 ? h.t : f == 1 ? h.point[k] : h.normal[k];
      return c.defined ? c.observed : std::numeric_limits<double>::quiet_NaN();
    });
    o["error_to_bound"] = fields_json(
        [&](int f, std::size_t k) { return f == 0 ? j.ratio_t : f == 1 ? j.ratio_point[k] : j.ratio_normal[k]; });
  } else {
    o["error"] = nullptr;  // a miss, or the kernel's hit is not (a)'s
    o["error_to_bound"] = nullptr;
  }
  json r = json::array();
  for (const qo::AtRisk& a : b.at_risk) r.push_back({{"decision", qo::decision_name(a.decision)}, {"quad", a.quad}});
  o["at_risk"] = std::move(r);
  o["bound_bug"] = j.bound_bug ? json(j.bound_bug_reason) : json(nullptr);
}

}  // namespace

json judgement_json(const std::string& id, const qo::Judgement& j) {
  json o;
  o["id"] = id;
  o["class"] = qo::class_name(j.cls);
  o["rounding"] = qo::class_name(j.rounding);
  o["geometry"] = qo::class_name(j.geometry);
  o["domain"] = qo::domain_name(j.domain);
  o["backend_matches_model"] = j.backend_matches_model;
  if (j.flip_quad >= 0) {
    const qo::QuadInfo& q = j.quads[static_cast<std::size_t>(j.flip_quad)];
    o["flip_quad"] = {{"index", j.flip_quad},
                      {"kind", qo::class_name(q.flip)},
                      {"kernel_branch", core::branch_name(q.kernel_branch)},
                      {"exact_branch", core::branch_name(q.exact_branch)}};
  } else {
    o["flip_quad"] = nullptr;
  }
  if (j.geometry_quad >= 0) {
    const qo::QuadInfo& q = j.quads[static_cast<std::size_t>(j.geometry_quad)];
    o["geometry_quad"] = {{"index", j.geometry_quad},
                          {"kernel_takes", qo::candidate_name(q.kernel_candidate)},
                          {"truth_takes", qo::candidate_name(q.truth_candidate)}};
  } else {
    o["geometry_quad"] = nullptr;
  }
  o["kernel_index"] = j.kernel_index;
  o["exact_index"] = j.exact_kernel.index;
  o["geometric_index"] = j.geometric.index;
  std::size_t exact_quads = 0;
  for (const auto& q : j.quads) exact_quads += q.exact_path;
  o["exact_quads"] = exact_quads;
  o["vs_exact"] = metrics_json(j.vs_exact);
  o["vs_geometric"] = metrics_json(j.vs_geometric);
  bound_fields(o, j);
  o["explanation"] = j.explanation;
  return o;
}

std::string judgement_line(const std::string& id, const qo::Judgement& j) {
  return judgement_json(id, j).dump(-1, ' ', false, json::error_handler_t::replace);
}

}  // namespace quadcheck::judge
