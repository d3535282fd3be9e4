#include "quadcheck/reports/report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <string_view>

#include <nlohmann/json.hpp>

#include "quadcheck/core/arith.hpp"
#include "quadcheck/core/invsqrt.hpp"
#include "quadcheck/core/profile.hpp"
#include "quadcheck/reports/conditioning.hpp"
#include "quadcheck/reports/plot.hpp"
#include "quadcheck/reports/tightness.hpp"
#include "quadcheck/vectors/io.hpp"

namespace quadcheck::reports {
namespace {

namespace fs = std::filesystem;
namespace qv = quadcheck::vectors;
using json = nlohmann::ordered_json;

constexpr std::size_t kFields = 3;  // t, point (worst axis), normal (worst axis)
constexpr const char* kFieldNames[kFields] = {"t", "point", "normal"};
constexpr std::size_t kUnits = 3;
constexpr const char* kUnitNames[kUnits] = {"bits", "ulps", "relative"};
constexpr std::size_t kMeasures = 4;
constexpr const char* kMeasureNames[kMeasures] = {"sin_grazing", "distance", "double_root", "abs_a"};

double nan() { return std::numeric_limits<double>::quiet_NaN(); }

// A number, or null (NaN, inf: JSON has neither).
json num(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }

// One judgement line, as far as the report reads it.
struct Judged {
  std::string id, cls, explanation;
  int kernel_index = -1, exact_index = -1;
  bool same_hit = false;                  // kernel and (a) hit the same quadric
  double max_bits = 0;                    // vs (a)
  std::array<double, kFields> bits{}, ulps{};
  std::optional<std::array<double, kFields>> error, bound;  // worst axis of point/normal
  std::size_t at_risk = 0;
};

double as_double(const json& v) {
  if (v.is_number()) return v.get<double>();
  if (v.is_string() && v.get<std::string>() == "inf") return std::numeric_limits<double>::infinity();
  return nan();
}

// {"t": x, "point": [3], "normal": [3]} -> t, worst point, worst normal.
std::optional<std::array<double, kFields>> fields_of(const json& o) {
  if (!o.is_object() || !o.contains("t")) return std::nullopt;
  std::array<double, kFields> f{as_double(o.at("t")), 0, 0};
  for (std::size_t k = 0; k < 3; ++k) {
    f[1] = std::max(f[1], as_double(o.at("point").at(k)));
    f[2] = std::max(f[2], as_double(o.at("normal").at(k)));
  }
  return f;
}

// Worst of words [from, from + n) of a metrics array (null ulps: NaN).
double worst(const json& a, std::size_t from, std::size_t n) {
  double w = 0;
  for (std::size_t k = from; k < from + n; ++k) w = std::max(w, a.at(k).is_number() ? a.at(k).get<double>() : nan());
  return w;
}

Judged parse_judgement(const json& j) {
  Judged r;
  r.id = j.at("id").get<std::string>();
  r.cls = j.at("class").get<std::string>();
  r.explanation = j.value("explanation", "");
  r.kernel_index = j.at("kernel_index").get<int>();
  r.exact_index = j.at("exact_index").get<int>();
  const json& m = j.at("vs_exact");
  r.same_hit = m.at("hit_agrees").get<bool>() && m.at("index_agrees").get<bool>() && r.kernel_index >= 0;
  r.max_bits = m.at("max_bits").is_number() ? m.at("max_bits").get<double>() : 0.0;
  const json& b = m.at("bits");
  const json& u = m.at("ulps");
  r.bits = {worst(b, 0, 1), worst(b, 1, 3), worst(b, 4, 3)};
  r.ulps = {worst(u, 0, 1), worst(u, 1, 3), worst(u, 4, 3)};
  if (j.contains("error")) r.error = fields_of(j.at("error"));
  if (j.contains("bound")) r.bound = fields_of(j.at("bound"));
  if (j.contains("at_risk") && j.at("at_risk").is_array()) r.at_risk = j.at("at_risk").size();
  return r;
}

// A judgement file read line by line, in step with the vector file.
class JudgementReader {
 public:
  explicit JudgementReader(std::string path) : path_(std::move(path)), in_(path_) {
    if (!in_) throw qv::InputError(path_, 0, "cannot open the judgement file");
    std::string text;
    if (!read(text)) throw qv::InputError(path_, 1, "empty file: no judgements");
    const json h = parse(text);
    if (!h.contains("quadcheck") || h.at("quadcheck").value("kind", "") != "judgements")
      throw qv::InputError(path_, line_, "not a judgement file (no header {\"quadcheck\": {\"kind\": \"judgements\"}})");
    header_ = h.at("quadcheck");
  }
  const json& header() const { return header_; }
  const std::string& path() const { return path_; }
  std::size_t line() const { return line_; }
  // The next judgement; its id must be `id` (the vector file's next).
  Judged next(const std::string& id) {
    std::string text;
    if (!read(text)) throw qv::InputError(path_, line_ + 1, "no judgement for vector " + id + " (file ends)");
    const json j = parse(text);
    try {
      Judged r = parse_judgement(j);
      if (r.id != id) throw qv::InputError(path_, line_, "judgement of " + r.id + " where the vector file has " + id);
      return r;
    } catch (const json::exception& e) {
      throw qv::InputError(path_, line_, std::string("not a judgement line: ") + e.what());
    }
  }
  void expect_end() {
    std::string text;
    if (read(text)) throw qv::InputError(path_, line_, "more judgements than vectors");
  }

 private:
  bool read(std::string& text) {
    while (std::getline(in_, text)) {
      ++line_;
      if (!text.empty() && text.back() == '\r') text.pop_back();
      if (!text.empty()) return true;
    }
    return false;
  }
  json parse(const std::string& text) const {
    try {
      return json::parse(text);
    } catch (const json::exception&) {
      throw qv::InputError(path_, line_, "malformed JSON");
    }
  }
  std::string path_;
  std::ifstream in_;
  std::size_t line_ = 0;
  json header_;
};

std::string family_of(const std::string& id) { return id.substr(0, id.find('/')); }

// Least-squares slope of log10 y against log10 x over the pairs inside the
// fit's range (docs/reports.md).
constexpr double kFitMeasure[2] = {1e-8, 1e8};
constexpr double kFitError[2] = {0x1p-60, 1.0};
struct Fit {
  std::size_t n = 0;
  double slope = nan(), intercept = nan();
};
Fit loglog_fit(const std::vector<double>& x, const std::vector<double>& y) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  Fit f;
  for (std::size_t k = 0; k < x.size(); ++k) {
    // The fit's range: bit-pattern vectors (subnormal or huge inputs) would
    // otherwise decide the slope of the geometric ones.
    if (!(x[k] >= kFitMeasure[0] && x[k] <= kFitMeasure[1]) || !(y[k] >= kFitError[0] && y[k] <= kFitError[1]))
      continue;
    const double lx = std::log10(x[k]), ly = std::log10(y[k]);
    sx += lx;
    sy += ly;
    sxx += lx * lx;
    sxy += lx * ly;
    ++f.n;
  }
  const double n = static_cast<double>(f.n);
  const double den = n * sxx - sx * sx;
  if (f.n >= 3 && den > 1e-12 * n * n) {
    f.slope = (n * sxy - sx * sy) / den;
    f.intercept = (sy - f.slope * sx) / n;
  }
  return f;
}

json fit_json(const Fit& f) { return {{"n", f.n}, {"slope", num(f.slope)}, {"intercept", num(f.intercept)}}; }

json quantiles_json(const std::vector<double>& v) {
  return {{"n", v.size()},
          {"median", num(quantile(v, 0.5))},
          {"p99", num(quantile(v, 0.99))},
          {"max", num(quantile(v, 1.0))}};
}

// One profile (judgement file) of the report.
struct ProfileData {
  std::string name, path;
  json header;
  std::vector<std::pair<std::string, std::uint64_t>> classes;  // first-seen order
  std::vector<std::string> cls;                                // per vector
  void count(const std::string& c) {
    cls.push_back(c);
    for (auto& [k, n] : classes)
      if (k == c) {
        ++n;
        return;
      }
    classes.emplace_back(c, 1);
  }
};

// What the plots and tables need of the primary profile's vectors.
struct Primary {
  // family -> field -> unit -> values
  std::map<std::string, std::array<std::array<std::vector<double>, kUnits>, kFields>> dist;
  std::vector<std::string> families;  // first-seen order
  std::array<std::vector<double>, kFields> scatter_error, scatter_bound;
  std::array<std::vector<double>, kMeasures> measure;       // per conditioned hit
  std::array<std::vector<double>, kFields> rel_error, rel_bound;  // same rows as measure
  std::uint64_t scatter_within = 0, scatter_points = 0;
  double worst_ratio = 0;
  std::string worst_ratio_id;
  std::vector<Judged> worst;
};

std::string shell_word(const std::string& s) {
  std::string o = "'";
  for (char c : s) o += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return o + "'";
}

// One line that makes the judgement of vector `id` again, from the files the
// primary judgement file names in its header.
std::string reproduce_command(const std::string& quadcheck, const json& header, const std::string& vectors,
                              const std::string& id) {
  const json p = header.value("params", json::object());
  const std::string profile = p.value("profile", std::string(core::default_profile().name));
  const std::string backend = p.value("backend", "core");
  const std::string pattern = shell_word("\"id\":" + json(id).dump() + ",");
  const std::string pick = "{ head -n1 %s; grep -F " + pattern + " %s; } > %s";
  auto take = [&](const std::string& from, const std::string& to) {
    char buf[2048];
    std::snprintf(buf, sizeof buf, pick.c_str(), shell_word(from).c_str(), shell_word(from).c_str(), to.c_str());
    return std::string(buf);
  };
  std::string cmd = take(vectors, "one.jsonl") + " && ";
  if (backend == "core") {
    cmd += quadcheck + " eval -b core -p " + shell_word(profile) + " -i one.jsonl -o one-results.jsonl";
  } else {
    cmd += take(p.value("results", std::string("RESULTS.jsonl")), "one-results.jsonl");
  }
  cmd += " && " + quadcheck + " judge -i one.jsonl -r one-results.jsonl -o one-judgement.jsonl";
  return cmd;
}

// The kernel's inverse square root across the even binade pair [1, 4) (its
// relative error repeats with period 4): relative error against 1/sqrt in
// long double, and ULPs from the correctly rounded float.
json invsqrt_data(std::size_t samples) {
  using Ieee = core::Arith<core::Subnormals::kIeee, core::NanMode::kX86>;
  json x = json::array(), rel = json::array(), ulps = json::array();
  double worst_rel = 0, worst_x = 1;
  std::uint64_t worst_ulps = 0;
  for (std::size_t k = 0; k < samples; ++k) {
    const float n = static_cast<float>(std::exp2(2.0 * static_cast<double>(k) / static_cast<double>(samples)));
    const float y = core::inv_sqrt<Ieee>(n, core::InvSqrtRead::kInt32, 0);
    const long double exact = 1.0L / std::sqrt(static_cast<long double>(n));
    const double r = static_cast<double>((static_cast<long double>(y) - exact) / exact);
    const float rounded = static_cast<float>(exact);
    const std::uint32_t a = core::bits(y), b = core::bits(rounded);
    const std::uint64_t u = a > b ? a - b : b - a;
    x.push_back(n);
    rel.push_back(r);
    ulps.push_back(u);
    if (std::fabs(r) > std::fabs(worst_rel)) {
      worst_rel = r;
      worst_x = n;
    }
    worst_ulps = std::max(worst_ulps, u);
  }
  return {{"range", {1.0, 4.0}},
          {"samples", samples},
          {"worst_relative", worst_rel},
          {"worst_at", worst_x},
          {"worst_ulps", worst_ulps},
          {"x", std::move(x)},
          {"relative", std::move(rel)},
          {"ulps", std::move(ulps)}};
}

std::string fmt(double x, const char* f = "%.3g") {
  if (!std::isfinite(x)) return "-";
  char b[64];
  std::snprintf(b, sizeof b, f, x);
  return b;
}
std::string fmt_json(const json& v, const char* f = "%.3g") {
  if (v.is_number_integer() || v.is_number_unsigned()) return std::to_string(v.get<std::int64_t>());
  if (v.is_number()) return fmt(v.get<double>(), f);
  if (v.is_string()) return v.get<std::string>();
  return "-";
}

std::string html_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '&': o += "&amp;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}

// A table in both forms: Markdown and HTML.
struct Table {
  std::vector<std::string> head;
  std::vector<std::vector<std::string>> rows;
  std::string md() const {
    auto line = [](const std::vector<std::string>& cells) {
      std::string s = "|";
      for (const auto& c : cells) {
        std::string e;
        for (char ch : c) e += ch == '|' ? std::string("\\|") : std::string(1, ch);
        s += " " + e + " |";
      }
      return s + "\n";
    };
    std::string s = line(head) + "|";
    for (std::size_t k = 0; k < head.size(); ++k) s += "---|";
    s += "\n";
    for (const auto& r : rows) s += line(r);
    return s + "\n";
  }
  std::string html() const {
    std::string s = "<table><tr>";
    for (const auto& h : head) s += "<th>" + html_escape(h) + "</th>";
    s += "</tr>\n";
    for (const auto& r : rows) {
      s += "<tr>";
      for (const auto& c : r) s += "<td>" + html_escape(c) + "</td>";
      s += "</tr>\n";
    }
    return s + "</table>\n";
  }
};

// The two text forms, built section by section.
struct Doc {
  std::string md, html;
  void heading(const std::string& h) {
    md += "## " + h + "\n\n";
    html += "<h2>" + html_escape(h) + "</h2>\n";
  }
  void para(const std::string& p) {
    md += p + "\n\n";
    html += "<p>" + html_escape(p) + "</p>\n";
  }
  void code(const std::string& c) {
    md += "```\n" + c + "\n```\n\n";
    html += "<pre>" + html_escape(c) + "</pre>\n";
  }
  void table(const Table& t) {
    md += t.md();
    html += t.html();
  }
  void image(const std::string& file, const std::string& alt) {
    md += "![" + alt + "](" + file + ")\n\n";
    html += "<figure><img src=\"" + html_escape(file) + "\" alt=\"" + html_escape(alt) + "\"><figcaption>" +
            html_escape(alt) + "</figcaption></figure>\n";
  }
};

}  // namespace

ReportInputs campaign_report_inputs(const std::string& dir) {
  ReportInputs in;
  in.vectors = (fs::path(dir) / "vectors.jsonl").string();
  if (!fs::exists(in.vectors)) throw qv::InputError(in.vectors, 0, "no vector file in the campaign folder");
  for (const auto& p : core::kPresets) {
    const fs::path j = fs::path(dir) / ("judgements-" + std::string(p.name) + ".jsonl");
    if (fs::exists(j)) in.judgements.push_back(j.string());
  }
  if (in.judgements.empty())
    throw qv::InputError((fs::path(dir) / "judgements-PROFILE.jsonl").string(), 0,
                         "no judgement file in the campaign folder");
  const fs::path s = fs::path(dir) / "summary.json";
  if (fs::exists(s)) in.profile_summary = s.string();
  return in;
}

std::vector<std::string> write_report(const ReportInputs& in, const std::string& out_dir) {
  if (in.judgements.empty()) throw qv::InputError(in.vectors, 0, "no judgement file given");

  // ---- Read everything (bad input throws here, before any output) ---------
  json variants_table;
  Table variants_rows;
  std::vector<std::string> variants_plots;
  if (!in.variants.empty()) {
    const fs::path vj = fs::path(in.variants) / "variants.json";
    std::ifstream f(vj);
    if (!f) throw qv::InputError(vj.string(), 0, "no variants.json (quadcheck variants --out-dir)");
    try {
      variants_table = json::parse(f);
    } catch (const json::exception& e) {
      throw qv::InputError(vj.string(), 0, std::string("not JSON: ") + e.what());
    }
    if (!variants_table.is_object() || !variants_table.contains("rows") || !variants_table["rows"].is_array())
      throw qv::InputError(vj.string(), 0, "not a table of quadcheck variants (no \"rows\" array)");
    variants_rows = Table{{"variant", "set", "t bits", "point bits", "normal bits", "wrong hit %", "wrong index %", "ops/quad",
             "ops/hit", "ns/test"},
            {}};
    try {
      auto f3 = [](const json& b) {
        return fmt(b.at("median").get<double>(), "%.2f") + " / " + fmt(b.at("p99").get<double>(), "%.2f") + " / " +
               fmt(b.at("max").get<double>(), "%.2f");
      };
      auto ops = [](const json& c) {
        return fmt(c.at("add").get<double>(), "%.0f") + "/" + fmt(c.at("mul").get<double>(), "%.0f") + "/" +
               fmt(c.at("div").get<double>(), "%.0f") + "/" + fmt(c.at("sqrt").get<double>(), "%.0f") + "/" +
               fmt(c.at("cmp").get<double>(), "%.0f");
      };
      for (const auto& r : variants_table["rows"])
        variants_rows.rows.push_back({r.at("variant").get<std::string>(), r.at("set").get<std::string>(), f3(r.at("bits").at("t")),
                          f3(r.at("bits").at("point")), f3(r.at("bits").at("normal")),
                          fmt(100 * r.at("wrong_hit_rate").get<double>(), "%.3f"),
                          fmt(100 * r.at("wrong_index_rate").get<double>(), "%.3f"), ops(r.at("ops_per_quad")),
                          ops(r.at("ops_per_hit")),
                          r.at("ns_per_test").is_null() ? std::string("-")
                                                        : fmt(r.at("ns_per_test").get<double>(), "%.1f")});
    } catch (const json::exception& e) {
      throw qv::InputError((fs::path(in.variants) / "variants.json").string(), 0, std::string("bad row: ") + e.what());
    }
    for (const char* p : {"variants-time-vs-error.png", "variants-ops-vs-error.png"})
      if (fs::exists(fs::path(in.variants) / p)) variants_plots.push_back(p);
  }
  qv::VectorReader vectors(in.vectors);
  std::vector<std::unique_ptr<JudgementReader>> readers;
  std::vector<ProfileData> profiles;
  for (const auto& path : in.judgements) {
    readers.push_back(std::make_unique<JudgementReader>(path));
    ProfileData p;
    p.path = path;
    p.header = readers.back()->header();
    const json params = p.header.value("params", json::object());
    p.name = params.value("profile", "");
    if (p.name.empty()) p.name = fs::path(path).stem().string();
    profiles.push_back(std::move(p));
  }
  json profile_summary;
  if (!in.profile_summary.empty()) {
    std::ifstream f(in.profile_summary);
    if (!f) throw qv::InputError(in.profile_summary, 0, "cannot open the campaign summary");
    try {
      profile_summary = json::parse(f);
    } catch (const json::exception&) {
      throw qv::InputError(in.profile_summary, 1, "malformed JSON");
    }
    if (!profile_summary.is_array()) throw qv::InputError(in.profile_summary, 1, "not a campaign summary (an array)");
  }

  Primary pr;
  qv::Vector v;
  std::vector<Judged> all_worst;
  while (vectors.next(v)) {
    Judged j0;
    for (std::size_t k = 0; k < readers.size(); ++k) {
      Judged j = readers[k]->next(v.id);
      profiles[k].count(j.cls);
      if (k == 0) j0 = std::move(j);
    }
    const std::string fam = family_of(v.id);
    if (!pr.dist.count(fam)) pr.families.push_back(fam);
    auto& d = pr.dist[fam];
    if (!j0.same_hit) continue;
    Conditioning c;
    const auto qi = static_cast<std::size_t>(j0.kernel_index);
    if (qi < v.quads.size()) c = conditioning(v.ray, v.quads[qi].data());
    const double scale[kFields] = {
        std::fabs(c.t),
        std::max({std::fabs(c.point[0]), std::fabs(c.point[1]), std::fabs(c.point[2])}),
        std::sqrt(c.normal[0] * c.normal[0] + c.normal[1] * c.normal[1] + c.normal[2] * c.normal[2])};
    for (std::size_t f = 0; f < kFields; ++f) {
      d[f][0].push_back(j0.bits[f]);
      if (std::isfinite(j0.ulps[f])) d[f][1].push_back(j0.ulps[f]);
      if (j0.error && c.hit && scale[f] > 0 && std::isfinite((*j0.error)[f]))
        d[f][2].push_back((*j0.error)[f] / scale[f]);
      if (j0.error && j0.bound && std::isfinite((*j0.error)[f]) && std::isfinite((*j0.bound)[f])) {
        const double e = (*j0.error)[f], b = (*j0.bound)[f];
        pr.scatter_error[f].push_back(e);
        pr.scatter_bound[f].push_back(b);
        ++pr.scatter_points;
        pr.scatter_within += e <= b;
        if (b > 0 && e / b > pr.worst_ratio) {
          pr.worst_ratio = e / b;
          pr.worst_ratio_id = v.id;
        }
      }
    }
    if (c.hit && j0.error && j0.bound) {
      const double m[kMeasures] = {c.sin_grazing, c.distance, c.double_root, c.abs_a};
      for (std::size_t k = 0; k < kMeasures; ++k) pr.measure[k].push_back(m[k]);
      for (std::size_t f = 0; f < kFields; ++f) {
        pr.rel_error[f].push_back(scale[f] > 0 ? (*j0.error)[f] / scale[f] : nan());
        pr.rel_bound[f].push_back(scale[f] > 0 ? (*j0.bound)[f] / scale[f] : nan());
      }
    }
    all_worst.push_back(std::move(j0));
  }
  for (auto& r : readers) r->expect_end();
  std::sort(all_worst.begin(), all_worst.end(), [](const Judged& a, const Judged& b) {
    return a.max_bits != b.max_bits ? a.max_bits > b.max_bits : a.id < b.id;
  });
  if (all_worst.size() > in.worst) all_worst.resize(in.worst);
  pr.worst = std::move(all_worst);

  // ---- The report as JSON ---------------------------------------------------
  json report;
  const auto& vprov = vectors.provenance();
  json prov;
  prov["report"] = {{"generator", "quadcheck report"}, {"date", qv::iso8601_now_utc()},
                    {"tool_version", qv::make_provenance("report", "quadcheck report", 0, "{}").tool_version}};
  prov["vectors"] = {{"file", in.vectors}, {"count", vectors.count()}};
  if (vprov) {
    prov["vectors"]["generator"] = vprov->generator;
    prov["vectors"]["seed"] = vprov->seed;
    prov["vectors"]["tool_version"] = vprov->tool_version;
    prov["vectors"]["date"] = vprov->date;
    prov["vectors"]["params"] = json::parse(vprov->params.empty() ? "{}" : vprov->params, nullptr, false);
  }
  prov["judgements"] = json::array();
  for (const auto& p : profiles) prov["judgements"].push_back({{"file", p.path}, {"profile", p.name}, {"header", p.header}});
  if (!in.profile_summary.empty()) prov["campaign_summary"] = in.profile_summary;
  report["provenance"] = prov;

  json classes = json::array();
  for (const auto& p : profiles) {
    json c = json::object();
    for (const auto& [k, n] : p.classes) c[k] = n;
    classes.push_back({{"profile", p.name}, {"vectors", p.cls.size()}, {"classes", c}});
  }
  report["class_counts"] = classes;

  json dist = json::array();
  for (const auto& fam : pr.families)
    for (std::size_t f = 0; f < kFields; ++f) {
      json row{{"family", fam}, {"field", kFieldNames[f]}};
      for (std::size_t u = 0; u < kUnits; ++u) row[kUnitNames[u]] = quantiles_json(pr.dist[fam][f][u]);
      dist.push_back(row);
    }
  report["error_distribution"] = {{"reference", "(a) the exact-arithmetic kernel"},
                                  {"profile", profiles[0].name},
                                  {"rows", dist}};

  report["error_vs_bound"] = {{"points", pr.scatter_points},
                              {"within_bound", pr.scatter_within},
                              {"worst_error_to_bound", pr.worst_ratio},
                              {"worst_id", pr.worst_ratio_id}};

  json fits = json::array();
  for (std::size_t m = 0; m < kMeasures; ++m)
    for (std::size_t f = 0; f < kFields; ++f)
      fits.push_back({{"measure", kMeasureNames[m]},
                      {"field", kFieldNames[f]},
                      {"error", fit_json(loglog_fit(pr.measure[m], pr.rel_error[f]))},
                      {"bound", fit_json(loglog_fit(pr.measure[m], pr.rel_bound[f]))}});
  report["conditioning"] = {{"hits", pr.measure[0].size()},
                            {"y", "relative error (and relative bound) of the field"},
                            {"fits", fits}};

  json inv = invsqrt_data(in.invsqrt_samples);
  report["invsqrt"] = {{"range", inv["range"]},
                       {"samples", inv["samples"]},
                       {"worst_relative", inv["worst_relative"]},
                       {"worst_at", inv["worst_at"]},
                       {"worst_ulps", inv["worst_ulps"]}};

  json diffs = json::array();
  for (std::size_t k = 1; k < profiles.size(); ++k) {
    std::map<std::pair<std::string, std::string>, std::uint64_t> tr;
    std::uint64_t differ = 0;
    for (std::size_t i = 0; i < profiles[k].cls.size(); ++i)
      if (profiles[k].cls[i] != profiles[0].cls[i]) {
        ++differ;
        ++tr[{profiles[0].cls[i], profiles[k].cls[i]}];
      }
    json t = json::array();
    for (const auto& [pair, n] : tr) t.push_back({{"from", pair.first}, {"to", pair.second}, {"count", n}});
    json row{{"profile", profiles[k].name}, {"against", profiles[0].name}, {"class_differs", differ}, {"transitions", t}};
    for (const auto& s : profile_summary)
      if (s.value("profile", "") == profiles[k].name) {
        row["vectors_differ"] = s.value("vectors_differ", json(nullptr));
        row["word_differs"] = s.value("word_differs", json(nullptr));
      }
    diffs.push_back(row);
  }
  report["profile_differences"] = diffs;

  json worst = json::array();
  for (const auto& w : pr.worst)
    worst.push_back({{"id", w.id},
                     {"class", w.cls},
                     {"max_bits", w.max_bits},
                     {"bits", {{"t", w.bits[0]}, {"point", w.bits[1]}, {"normal", w.bits[2]}}},
                     {"explanation", w.explanation},
                     {"command", reproduce_command(in.quadcheck, profiles[0].header, in.vectors, w.id)}});
  report["worst_vectors"] = {{"profile", profiles[0].name}, {"by", "max bits vs (a)"}, {"vectors", worst}};

  // ---- The numbers of the plots ---------------------------------------------
  json pd;
  pd["profiles"] = classes;
  pd["fields"] = kFieldNames;
  pd["units"] = kUnitNames;
  json pdist = json::object();
  for (const auto& fam : pr.families) {
    json per = json::object();
    for (std::size_t f = 0; f < kFields; ++f) {
      json u = json::object();
      for (std::size_t k = 0; k < kUnits; ++k) u[kUnitNames[k]] = pr.dist[fam][f][k];
      per[kFieldNames[f]] = u;
    }
    pdist[fam] = per;
  }
  pd["distribution"] = pdist;
  json sc = json::object();
  for (std::size_t f = 0; f < kFields; ++f) sc[kFieldNames[f]] = {{"error", pr.scatter_error[f]}, {"bound", pr.scatter_bound[f]}};
  pd["scatter"] = sc;
  json cond = json::object();
  for (std::size_t m = 0; m < kMeasures; ++m) cond[kMeasureNames[m]] = pr.measure[m];
  json rel = json::object();
  for (std::size_t f = 0; f < kFields; ++f) {
    json e = json::array();
    for (double x : pr.rel_error[f]) e.push_back(num(x));
    rel[kFieldNames[f]] = e;
  }
  pd["conditioning"] = {{"measures", cond},
                        {"relative_error", rel},
                        {"fits", fits},
                        {"fit_range", {{"measure", kFitMeasure}, {"error", kFitError}}}};
  pd["invsqrt"] = inv;
  pd["profile_differences"] = diffs;

  // ---- Write ----------------------------------------------------------------
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) throw std::runtime_error(out_dir + ": cannot create the output folder: " + ec.message());
  const std::string data_path = (fs::path(out_dir) / "plot-data.json").string();
  {
    qv::AtomicWriter w(data_path);
    w.write_line(pd.dump(-1, ' ', false, json::error_handler_t::replace));
    w.commit();
  }
  std::vector<std::string> plots;
  try {
    plots = run_plot("report", data_path, out_dir);
  } catch (...) {
    fs::remove(data_path, ec);
    throw;
  }
  report["plots"] = plots;
  auto plot_named = [&](const std::string& stem) {
    for (const auto& p : plots)
      if (fs::path(p).stem() == stem) return p;
    return std::string();
  };

  Doc doc;
  doc.para("Vectors: " + in.vectors + " (" + std::to_string(vectors.count()) + " vectors" +
           (vprov ? ", generator " + vprov->generator + ", seed " + std::to_string(vprov->seed) + ", made " +
                        vprov->date + " by quadcheck " + vprov->tool_version
                  : std::string()) +
           "). Report made " + prov["report"]["date"].get<std::string>() + ".");
  {
    Table t{{"profile", "judgement file", "judged", "bound method"}, {}};
    for (const auto& p : profiles) {
      const json params = p.header.value("params", json::object());
      t.rows.push_back({p.name, p.path, p.header.value("date", ""), params.value("bound_method", "")});
    }
    doc.table(t);
  }

  doc.heading("Class counts per profile");
  {
    std::vector<std::string> names;
    for (const auto& p : profiles)
      for (const auto& [k, n] : p.classes)
        if (std::find(names.begin(), names.end(), k) == names.end()) names.push_back(k);
    Table t{{"class"}, {}};
    for (const auto& p : profiles) t.head.push_back(p.name);
    for (const auto& k : names) {
      std::vector<std::string> row{k};
      for (const auto& p : profiles) {
        std::uint64_t n = 0;
        for (const auto& [c, m] : p.classes)
          if (c == k) n = m;
        row.push_back(std::to_string(n));
      }
      t.rows.push_back(row);
    }
    doc.table(t);
    if (auto f = plot_named("classes"); !f.empty()) doc.image(f, "class counts per profile");
  }

  doc.heading("Error distributions (" + profiles[0].name + ", against the exact-arithmetic kernel)");
  doc.para("Per family (the vector id's first part) and output field (point and normal: the worst axis), over the "
           "vectors where the kernel and the exact-arithmetic kernel hit the same quadric. Relative error: the "
           "error of the field over |t|, the largest |coordinate| of the hit point, or the gradient's length.");
  {
    Table t{{"family", "field", "n", "bits median", "bits p99", "bits max", "ulps p99", "ulps max", "relative p99",
             "relative max"},
            {}};
    for (const auto& r : dist)
      t.rows.push_back({r["family"], r["field"], fmt_json(r["bits"]["n"]), fmt_json(r["bits"]["median"]),
                        fmt_json(r["bits"]["p99"]), fmt_json(r["bits"]["max"]), fmt_json(r["ulps"]["p99"], "%.0f"),
                        fmt_json(r["ulps"]["max"], "%.0f"), fmt_json(r["relative"]["p99"]),
                        fmt_json(r["relative"]["max"])});
    doc.table(t);
    if (auto f = plot_named("error-cdf"); !f.empty()) doc.image(f, "error CDFs per family and field");
  }

  doc.heading("Error against bound");
  doc.para(std::to_string(pr.scatter_within) + " of " + std::to_string(pr.scatter_points) +
           " (vector, field) errors are within their bound; the largest error / bound is " +
           fmt(pr.worst_ratio, "%.6f") + (pr.worst_ratio_id.empty() ? "" : " (" + pr.worst_ratio_id + ")") +
           ". Points below the line y = x are within their bound.");
  if (auto f = plot_named("error-vs-bound"); !f.empty()) doc.image(f, "error against bound, with y = x");

  doc.heading("Error against conditioning");
  doc.para("Slopes of least-squares lines through log10(relative error) against log10(measure), over " +
           std::to_string(pr.measure[0].size()) +
           " hits: sin_grazing is the sine of the angle between ray and surface, distance is t |d|, double_root is "
           "|disc| / B^2 (0 at a double root), abs_a is |A|; pairs with a measure outside [1e-8, 1e8] or a relative "
           "error outside [2^-60, 1] are left out of the fit. The controlled measurements are `quadcheck sweep`'s.");
  {
    Table t{{"measure", "field", "n", "error slope", "bound slope"}, {}};
    for (const auto& r : fits)
      t.rows.push_back({r["measure"], r["field"], fmt_json(r["error"]["n"]), fmt_json(r["error"]["slope"]),
                        fmt_json(r["bound"]["slope"])});
    doc.table(t);
    if (auto f = plot_named("conditioning"); !f.empty()) doc.image(f, "relative error against conditioning");
  }

  doc.heading("Inverse square root across a binade");
  doc.para("The kernel's calcInvSqRoot (32-bit read, one Newton step) on " + std::to_string(in.invsqrt_samples) +
           " inputs spread over [1, 4), where its relative error repeats with period 4: worst relative error " +
           fmt(inv["worst_relative"].get<double>(), "%.6g") + " at " + fmt(inv["worst_at"].get<double>(), "%.9g") +
           ", worst " + std::to_string(inv["worst_ulps"].get<std::uint64_t>()) +
           " ULPs from the correctly rounded float (all 2^32 inputs: `quadcheck invsqrt`).");
  if (auto f = plot_named("invsqrt"); !f.empty()) doc.image(f, "inverse square root relative error across [1, 4)");

  doc.heading("Differences between profiles");
  if (diffs.empty()) doc.para("One profile only.");
  {
    Table t{{"profile", "against", "vectors of another class", "words differ (t px py pz nx ny nz index)",
             "class changes"},
            {}};
    for (const auto& r : diffs) {
      std::string words = "-";
      if (r.contains("word_differs") && r["word_differs"].is_object()) {
        words.clear();
        for (const auto& [k, n] : r["word_differs"].items()) words += (words.empty() ? "" : " ") + fmt_json(n);
      }
      std::string changes;
      for (const auto& c : r["transitions"])
        changes += (changes.empty() ? "" : ", ") + c["from"].get<std::string>() + " -> " +
                   c["to"].get<std::string>() + " " + fmt_json(c["count"]);
      t.rows.push_back({r["profile"], r["against"], fmt_json(r["class_differs"]), words, changes.empty() ? "-" : changes});
    }
    if (!diffs.empty()) doc.table(t);
    if (auto f = plot_named("profiles"); !f.empty()) doc.image(f, "vectors whose class differs from " + profiles[0].name);
  }

  doc.heading("Worst vectors (" + profiles[0].name + ", max bits against the exact-arithmetic kernel)");
  doc.para("Each command, run in an empty folder, makes the vector's judgement again (one-judgement.jsonl).");
  {
    Table t{{"id", "class", "max bits", "t bits", "point bits", "normal bits"}, {}};
    for (const auto& w : pr.worst)
      t.rows.push_back({w.id, w.cls, fmt(w.max_bits, "%.2f"), fmt(w.bits[0], "%.2f"), fmt(w.bits[1], "%.2f"),
                        fmt(w.bits[2], "%.2f")});
    doc.table(t);
    for (const auto& w : worst) doc.code(w["command"].get<std::string>());
  }

  if (!variants_table.is_null()) {
    doc.heading("Kernel variants: run time against error");
    doc.para("From " + in.variants + " (quadcheck variants, docs/variants.md), profile " +
             variants_table.value("profile", "") + ". Bits against the exact geometry on vectors where both hit the "
             "same quadric (median / p99 / max); operators per quadric and per hit on the datapath "
             "(add/mul/div/sqrt/cmp); ns per test from " + variants_table.value("bench_file", "") + ".");
    doc.table(variants_rows);
    for (const auto& p : variants_plots) {
      fs::copy_file(fs::path(in.variants) / p, fs::path(out_dir) / p, fs::copy_options::overwrite_existing, ec);
      if (ec) throw std::runtime_error(out_dir + "/" + p + ": cannot copy the plot: " + ec.message());
      plots.push_back(p);
      doc.image(p, p == std::string("variants-time-vs-error.png") ? "variants: time per test against t error (p99)"
                                                                  : "variants: operators against t error (p99)");
    }
  }

  const std::string title = "quadcheck report: " + fs::path(in.vectors).filename().string();
  std::vector<std::string> written{"index.html", "report.md", "report.json", "plot-data.json"};
  try {
    qv::AtomicWriter md((fs::path(out_dir) / "report.md").string());
    md.write("# " + title + "\n\n" + doc.md);
    qv::AtomicWriter js((fs::path(out_dir) / "report.json").string());
    js.write_line(report.dump(2, ' ', false, json::error_handler_t::replace));
    qv::AtomicWriter html((fs::path(out_dir) / "index.html").string());
    html.write(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>" + html_escape(title) +
        "</title>\n<style>body{font-family:sans-serif;margin:2em;max-width:75em}table{border-collapse:collapse;"
        "margin:1em 0}td,th{border:1px solid #ccc;padding:2px 6px;font-size:90%;text-align:left}"
        "th{background:#eee}pre{background:#f6f6f6;padding:6px;white-space:pre-wrap;font-size:85%}"
        "img{max-width:100%}</style>\n"
        // Records on the body, once loaded, how many images decoded and any
        // script error: what the browser test reads.
        "<script>window.addEventListener('error',function(e){document.documentElement.dataset.errors="
        "(document.documentElement.dataset.errors||'')+e.message+';';});window.addEventListener('load',"
        "function(){var i=Array.prototype.slice.call(document.images);document.documentElement.dataset."
        "images=i.filter(function(x){return x.complete&&x.naturalWidth>0;}).length+'/'+i.length;});</script>\n"
        "</head><body>\n<h1>" +
        html_escape(title) + "</h1>\n" + doc.html + "</body></html>\n");
    md.commit();
    js.commit();
    html.commit();
  } catch (...) {
    for (const auto& p : plots) fs::remove(fs::path(out_dir) / p, ec);
    fs::remove(data_path, ec);
    throw;
  }
  written.insert(written.end(), plots.begin(), plots.end());
  return written;
}

}  // namespace quadcheck::reports
