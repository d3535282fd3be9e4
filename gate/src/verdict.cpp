// The gate's verdict (verdict.hpp): pairing, per-vector checks, reports.
#include "quadcheck/gate/verdict.hpp"

#include <algorithm>
#include <cstdio>
#include <unordered_map>

#include <nlohmann/json.hpp>

#include "quadcheck/gate/gate_set.hpp"
#include "quadcheck/oracle/oracle.hpp"
#include "quadcheck/vectors/digest.hpp"
#include "quadcheck/vectors/io.hpp"

namespace quadcheck::gate {
namespace {

namespace qv = quadcheck::vectors;
using core::bits;

std::string param(const std::optional<qv::Provenance>& p, const char* key) {
  if (!p) return {};
  const auto j = nlohmann::json::parse(p->params, nullptr, false);
  if (!j.is_object() || !j.contains(key) || !j[key].is_string()) return {};
  return j[key].get<std::string>();
}

bool word_equal(float a, float b, bool any_nan) {
  if (any_nan && core::is_nan(a) && core::is_nan(b)) return true;
  return bits(a) == bits(b);
}

std::string words_text(const core::Words8& w) {
  std::string s;
  for (std::size_t k = 0; k < w.size(); ++k) s += (k ? " " : "") + qv::format_bits(bits(w[k]));
  return s;
}

// The per-vector check. Returns an empty string when the result passes.
std::string check(const qv::Vector& v, const qv::Result& r, const core::Output& model, const GateRequest& req,
                  Verdict& out) {
  const std::string st_model = core::status_name(model.status), st_r = core::status_name(r.status);
  if (st_model != st_r) return "status " + st_r + ", expected " + st_model;
  std::size_t first = 8;
  for (std::size_t k = 0; k < 8 && first == 8; ++k)
    if (!word_equal(r.words[k], model.words[k], req.policy.any_nan)) first = k;
  if (first == 8) return {};
  const std::string differs = "word " + std::to_string(first) + " is " + qv::format_bits(bits(r.words[first])) +
                              ", expected " + qv::format_bits(bits(model.words[first]));
  if (req.policy.compare == Policy::Compare::kBitwise) return differs;

  // The judge classes a result whose words are not the model's as
  // backend_mismatch; its rounding class here is decided against the exact
  // reference (a): agrees_exactly when its words are (a)'s, rounding_only
  // when its hit and index are (a)'s, else backend_mismatch.
  oracle::Options opt;
  opt.profile = req.profile;
  const oracle::Judgement j = oracle::judge(v, r, opt);
  const qv::Result mine = qv::core_result(r.id, model, core::profile_name(req.profile));
  const oracle::Judgement jm = oracle::judge(v, mine, opt);
  bool exact = true;
  for (std::size_t k = 0; k < 8; ++k) exact = exact && bits(r.words[k]) == bits(j.exact_kernel.words[k]);
  const std::string rounding = exact ? oracle::class_name(oracle::Class::kAgreesExactly)
                               : j.vs_exact.hit_agrees && j.vs_exact.index_agrees
                                   ? oracle::class_name(oracle::Class::kRoundingOnly)
                                   : oracle::class_name(oracle::Class::kBackendMismatch);
  ++out.per_class[rounding];
  if (!req.policy.allow.count(rounding)) return differs + "; class " + rounding + " not allowed";
  if (j.geometry != jm.geometry)
    return differs + "; geometry class " + oracle::class_name(j.geometry) + ", the model's is " +
           oracle::class_name(jm.geometry);
  auto limit = [&](std::size_t lo, std::size_t hi, const std::optional<std::uint64_t>& max,
                   const char* field) -> std::string {
    if (!max) return {};
    for (std::size_t k = lo; k < hi; ++k) {
      const auto m = oracle::word_metric(r.words[k], model.words[k]);
      if (m.ulps > *max)
        return differs + "; " + field + " " + (m.ulps == oracle::kNanUlps ? std::string("NaN") : std::to_string(m.ulps)) +
               " ulps from the model, limit " + std::to_string(*max);
    }
    return {};
  };
  for (const auto& s : {limit(0, 1, req.policy.max_ulps_t, "t"), limit(1, 4, req.policy.max_ulps_point, "point"),
                        limit(4, 7, req.policy.max_ulps_normal, "normal")})
    if (!s.empty()) return s;
  if (bits(r.words[7]) != bits(model.words[7])) return differs + "; index differs";
  return {};
}

std::string xml_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}

std::string gate_command(const GateRequest& req) {
  return "quadcheck gate --in " + req.vectors + " --results " + req.results + " --profile " +
         core::to_spec(req.profile) + (req.policy.source.rfind("default", 0) == 0 ? "" : " --policy " + req.policy.source);
}

}  // namespace

Verdict run_gate(const GateRequest& req) {
  Verdict out;
  out.profile_name = core::profile_name(req.profile);
  out.policy_source = req.policy.source;
  out.vectors_digest = qv::file_digest(req.vectors);

  std::vector<qv::Vector> vecs;
  std::unordered_map<std::string, std::size_t> index;
  {
    qv::VectorReader in(req.vectors);
    if (in.provenance()) out.vectors_generator = in.provenance()->generator;
    qv::Vector v;
    while (in.next(v)) {
      index.emplace(v.id, vecs.size());
      vecs.push_back(v);
    }
  }
  out.vectors = vecs.size();
  for (const auto& v : vecs) ++out.per_purpose[purpose_of(v.id)].total;

  qv::ResultReader rr(req.results);
  if (const auto& p = rr.provenance()) {
    out.results_generator = p->generator;
    out.results_date = p->date;
    out.results_tool_version = p->tool_version;
    out.results_digest = param(p, "input_digest");
    out.results_backend = param(p, "backend");
  }
  if (!out.results_digest.empty() && out.results_digest != out.vectors_digest)
    out.structure_problem = "results made from another vector file (header input_digest " + out.results_digest +
                            ", " + req.vectors + " is " + out.vectors_digest + ")";

  std::vector<bool> seen(vecs.size(), false);
  qv::Result r;
  std::size_t n = 0, next = 0;  // next: the vector the next result should be
  auto structure = [&](const std::string& what) {
    if (out.structure_problem.empty()) out.structure_problem = what;
  };
  while (rr.next(r)) {
    const std::size_t pos = n++;
    if (out.results_backend.empty()) out.results_backend = r.backend;
    const auto it = index.find(r.id);
    if (it == index.end()) {
      structure(req.results + ":" + std::to_string(rr.line()) + ": extra id \"" + r.id + "\" (not in " + req.vectors + ")");
      continue;
    }
    const std::size_t k = it->second;
    // A jump ahead (k > next) is either a missing id (found at the end) or
    // the first half of a reordering (found when the skipped id comes).
    if (k < next)
      structure(req.results + ":" + std::to_string(rr.line()) + ": id \"" + r.id + "\" out of order (vector " +
                std::to_string(k + 1) + " of " + req.vectors + ", result " + std::to_string(pos + 1) + ")");
    next = std::max(next, k + 1);
    seen[k] = true;
    const qv::Vector& v = vecs[k];
    const core::Output model = core::evaluate(v.input(), req.profile);
    const std::string what = check(v, r, model, req, out);
    if (!what.empty()) {
      ++out.failures;
      ++out.per_purpose[purpose_of(v.id)].failed;
      if (out.first_failures.size() < kMaxListed)
        out.first_failures.push_back(
            {v.id, purpose_of(v.id), what, model.words, r.words, core::status_name(model.status), core::status_name(r.status)});
    }
  }
  out.results = n;
  std::size_t missing = 0;
  std::string first_missing;
  for (std::size_t k = 0; k < vecs.size(); ++k)
    if (!seen[k]) {
      if (missing++ == 0) first_missing = vecs[k].id;
      ++out.per_purpose[purpose_of(vecs[k].id)].failed;
    }
  if (missing)
    structure(std::to_string(missing) + " of " + std::to_string(vecs.size()) + " ids missing from " + req.results +
              " (first \"" + first_missing + "\")");

  out.pass = out.structure_problem.empty() && out.failures == 0;
  char buf[160];
  if (out.pass) {
    std::snprintf(buf, sizeof buf, "%zu/%zu vectors", out.results, out.vectors);
    out.line = "gate: PASS " + std::string(buf) + " match profile " + out.profile_name +
               (req.policy.compare == Policy::Compare::kBitwise ? " bit for bit" : " under " + req.policy.source) +
               (out.results_digest.empty() ? " (no input_digest in the results header: ids, order and count checked)" : "");
  } else if (!out.structure_problem.empty()) {
    out.line = "gate: FAIL " + out.structure_problem;
  } else {
    const auto& f = out.first_failures.front();
    std::snprintf(buf, sizeof buf, "%zu of %zu vectors", out.failures, out.vectors);
    out.line = "gate: FAIL " + std::string(buf) + " differ from profile " + out.profile_name + " (first " + f.id +
               ": " + f.what + ")";
  }
  return out;
}

std::string junit_xml(const Verdict& v, const GateRequest& req) {
  std::string x = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  std::size_t failed_groups = 0;
  for (const auto& [p, c] : v.per_purpose) failed_groups += c.failed ? 1 : 0;
  const bool structure_bad = !v.structure_problem.empty();
  const std::size_t tests = v.per_purpose.size() + 1;
  const std::size_t failures = failed_groups + (structure_bad ? 1 : 0);
  x += "<testsuites name=\"quadcheck gate\" tests=\"" + std::to_string(tests) + "\" failures=\"" +
       std::to_string(failures) + "\">\n";
  x += "  <testsuite name=\"gate " + xml_escape(v.profile_name) + "\" tests=\"" + std::to_string(tests) +
       "\" failures=\"" + std::to_string(failures) + "\" errors=\"0\">\n";
  const std::string cmd = xml_escape(gate_command(req));
  x += "    <testcase classname=\"gate\" name=\"results_file\">\n";
  if (structure_bad)
    x += "      <failure message=\"" + xml_escape(v.structure_problem) + "\">" + xml_escape(v.structure_problem) +
         "\nreproduce: " + cmd + "</failure>\n";
  x += "    </testcase>\n";
  for (const auto& [p, c] : v.per_purpose) {
    x += "    <testcase classname=\"gate\" name=\"" + xml_escape(p) + "\">\n";
    if (c.failed) {
      std::string body;
      std::size_t listed = 0;
      for (const auto& f : v.first_failures)
        if (f.purpose == p && listed++ < 20)
          body += f.id + ": " + f.what + "\n  expected " + f.expected_status + " " + words_text(f.expected) +
                  "\n  actual   " + f.actual_status + " " + words_text(f.actual) + "\n";
      body += "reproduce: " + gate_command(req) + "\n";
      x += "      <failure message=\"" + std::to_string(c.failed) + " of " + std::to_string(c.total) +
           " vectors failed\">" + xml_escape(body) + "</failure>\n";
    }
    x += "    </testcase>\n";
  }
  x += "  </testsuite>\n</testsuites>\n";
  return x;
}

std::string markdown_summary(const Verdict& v, const GateRequest& req) {
  std::string m = "# Gate verdict: " + std::string(v.pass ? "PASS" : "FAIL") + "\n\n" + v.line + "\n\n";
  m += "## Provenance\n\n| | |\n|---|---|\n";
  auto row = [&](const std::string& k, const std::string& val) { m += "| " + k + " | " + (val.empty() ? "-" : val) + " |\n"; };
  row("vector file", req.vectors + " (" + v.vectors_digest + ")");
  row("vector generator", v.vectors_generator);
  row("results file", req.results);
  row("results generator", v.results_generator);
  row("backend", v.results_backend);
  row("results date", v.results_date);
  row("results tool version", v.results_tool_version);
  row("input digest in results header", v.results_digest.empty() ? "absent (ids, order and count checked)" : v.results_digest);
  row("profile", v.profile_name + " (" + core::to_spec(req.profile) + ")");
  row("policy", v.policy_source);
  m += "\n## Counts per purpose\n\n| purpose | vectors | failed |\n|---|---:|---:|\n";
  for (const auto& [p, c] : v.per_purpose)
    m += "| " + p + " | " + std::to_string(c.total) + " | " + std::to_string(c.failed) + " |\n";
  m += "\nResults read: " + std::to_string(v.results) + " of " + std::to_string(v.vectors) + " vectors.\n";
  if (!v.per_class.empty()) {
    m += "\n## Classes of the differing vectors\n\n| class | vectors |\n|---|---:|\n";
    for (const auto& [c, n] : v.per_class) m += "| " + c + " | " + std::to_string(n) + " |\n";
  }
  if (!v.structure_problem.empty()) m += "\n## Results file\n\n" + v.structure_problem + "\n";
  if (!v.first_failures.empty()) {
    m += "\n## First failures\n\n| id | what | expected | actual |\n|---|---|---|---|\n";
    for (std::size_t k = 0; k < v.first_failures.size() && k < 20; ++k) {
      const auto& f = v.first_failures[k];
      m += "| `" + f.id + "` | " + f.what + " | " + f.expected_status + " `" + words_text(f.expected) + "` | " +
           f.actual_status + " `" + words_text(f.actual) + "` |\n";
    }
  }
  m += "\nReproduce: `" + gate_command(req) + "`\n";
  return m;
}

}  // namespace quadcheck::gate
