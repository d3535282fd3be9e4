#include "quadcheck/variants/table.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "quadcheck/oracle/oracle.hpp"
#include "quadcheck/reports/plot.hpp"
#include "quadcheck/vectors/generate.hpp"
#include "quadcheck/vectors/io.hpp"
#include "quadcheck/vectors/stress.hpp"

namespace quadcheck::variants {
namespace fs = std::filesystem;
namespace st = vectors::stress;

// ---- Sets -------------------------------------------------------------------

VectorSet default_set() {
  VectorSet s{"default", {}};
  vectors::families().front().generate(vectors::GenOptions{}, [&](const vectors::Vector& v) { s.vectors.push_back(v); });
  return s;
}

std::vector<std::string> stress_family_names() {
  std::vector<std::string> n;
  for (int f = 0; f < st::kFamilyCount; ++f) n.emplace_back(st::family_name(static_cast<st::Family>(f)));
  return n;
}

VectorSet stress_set(const std::string& family, std::size_t count, std::uint64_t seed) {
  for (int f = 0; f < st::kFamilyCount; ++f) {
    const auto fam = static_cast<st::Family>(f);
    if (family != st::family_name(fam)) continue;
    VectorSet s{"stress:" + family, {}};
    st::Gen g(seed);
    for (std::size_t i = 0; i < count; ++i) {
      s.vectors.push_back(g.make(fam));
      s.vectors.back().id += "/" + std::to_string(i);
    }
    return s;
  }
  throw std::invalid_argument("no stress family '" + family + "'");
}

std::vector<core::KernelInput> inputs(const VectorSet& set) {
  std::vector<core::KernelInput> in;
  in.reserve(set.vectors.size());
  for (const auto& v : set.vectors) in.push_back(v.input());
  return in;
}

// ---- Operator counts ----------------------------------------------------------

Datapath datapath_counts(const Spec& s, const core::Profile& prof) {
  // Any finite quadric and ray: with every branch built, the counts do not
  // depend on the values.
  const std::array<float, core::layout::kCoeffsPerQuad> q{1, 0, 0, 0, 1, 0, 0, 1, 0, -1};
  const core::Ray ray{{0, 0, -5}, {0, 0, 1}};
  Datapath d;
  with_ops(s, prof, [&]<typename Base>() {
    using C = CountOps<Base, true>;
    using V = typename Base::Value;
    std::optional<Hoisted<V>> h;
    op_counts() = {};
    if (s.hoist) h = hoist_quadric<C>(q.data(), ray.origin);
    d.per_image_quad = op_counts();
    op_counts() = {};
    core::BasicNearest<V, int> best{-1, C::constant(core::kInitialTFinal)};
    const V t = candidate<C>(q.data(), ray, s, prof.eps, h ? &*h : nullptr);
    core::nearest_step<C>(best, t, 0);
    d.per_quad = op_counts();
    op_counts() = {};
    const auto hp = hit<C>(q.data(), ray, t, s, prof);
    (void)C::word(t);
    for (std::size_t k = 0; k < 3; ++k) (void)C::word(hp.point[k]), (void)C::word(hp.normal[k]);
    (void)C::index_word(0);
    d.per_hit = op_counts();
  });
  return d;
}

namespace {

OpCounts executed_counts(std::span<const core::KernelInput> in, const Spec& s, const core::Profile& prof) {
  std::vector<core::Output> out(in.size());
  OpCounts c;
  with_ops(s, prof, [&]<typename Base>() {
    op_counts() = {};
    evaluate_many_on<CountOps<Base, false>>(in, s, prof, out);
    c = op_counts();
  });
  return in.empty() ? c : c.scaled(1.0 / static_cast<double>(in.size()));
}

FieldStats stats(std::vector<double> x) {
  FieldStats f;
  f.n = x.size();
  if (x.empty()) return f;
  std::sort(x.begin(), x.end());
  auto at = [&](double q) {
    const auto k = static_cast<std::size_t>(std::ceil(q * static_cast<double>(x.size())));
    return x[std::min(x.size() - 1, k == 0 ? 0 : k - 1)];
  };
  f.median = at(0.5);
  f.p99 = at(0.99);
  f.max = x.back();
  return f;
}

// The geometric references of a set, on `threads` threads.
std::vector<oracle::Reference> references(const VectorSet& set, const core::Profile& prof, unsigned threads) {
  std::vector<oracle::Reference> refs(set.vectors.size());
  oracle::Options opt;
  opt.profile = prof;
  if (threads == 0) threads = std::max(1U, std::thread::hardware_concurrency());
  std::vector<std::thread> pool;
  for (unsigned w = 0; w < threads; ++w)
    pool.emplace_back([&, w] {
      for (std::size_t i = w; i < refs.size(); i += threads)
        refs[i] = oracle::reference(set.vectors[i], oracle::Which::kGeometric, opt);
    });
  for (auto& t : pool) t.join();
  return refs;
}

}  // namespace

Table measure(std::span<const VectorSet> sets, std::span<const Variant* const> which, const core::Profile& prof,
              const std::string& profile_name, unsigned threads) {
  Table t;
  t.profile = profile_name;
  std::vector<std::vector<oracle::Reference>> refs;
  std::vector<std::vector<core::KernelInput>> ins;
  for (const auto& s : sets) {
    refs.push_back(references(s, prof, threads));
    ins.push_back(inputs(s));
  }
  for (const Variant* v : which) {
    const Datapath d = datapath_counts(v->spec, prof);
    for (std::size_t k = 0; k < sets.size(); ++k) {
      Row r;
      r.variant = std::string(v->name);
      r.set = sets[k].name;
      r.vectors = sets[k].vectors.size();
      r.per_quad = d.per_quad;
      r.per_hit = d.per_hit;
      r.per_image_quad = d.per_image_quad;
      r.per_test = executed_counts(ins[k], v->spec, prof);
      std::vector<core::Output> out(ins[k].size());
      evaluate_many(ins[k], v->spec, prof, out);
      std::vector<double> bt, bp, bn;
      for (std::size_t i = 0; i < out.size(); ++i) {
        const oracle::Reference& ref = refs[k][i];
        if (!ref.defined || out[i].status != core::Status::kOk) continue;
        ++r.judged;
        const oracle::Metrics m = oracle::metrics(out[i].words, ref);
        if (!m.hit_agrees) {
          ++r.wrong_hits;
          continue;
        }
        if (!core::is_hit(out[i].words)) continue;
        if (!m.index_agrees) {
          ++r.wrong_indices;
          continue;
        }
        bt.push_back(m.words[0].bits);
        bp.push_back(std::max({m.words[1].bits, m.words[2].bits, m.words[3].bits}));
        if (ref.normal_defined) bn.push_back(std::max({m.words[4].bits, m.words[5].bits, m.words[6].bits}));
      }
      r.t = stats(std::move(bt));
      r.point = stats(std::move(bp));
      r.normal = stats(std::move(bn));
      const double j = r.judged ? static_cast<double>(r.judged) : 1.0;
      r.wrong_hit = static_cast<double>(r.wrong_hits) / j;
      r.wrong_index = static_cast<double>(r.wrong_indices) / j;
      t.rows.push_back(std::move(r));
    }
  }
  return t;
}

// ---- Times --------------------------------------------------------------------

void add_times(Table& t, const std::string& file) {
  std::ifstream f(file);
  if (!f) throw vectors::InputError(file, 0, "cannot open the benchmark file");
  json b;
  try {
    b = json::parse(f);
  } catch (const json::exception& e) {
    throw vectors::InputError(file, 0, std::string("not JSON: ") + e.what());
  }
  if (!b.is_object() || !b.contains("benchmarks") || !b["benchmarks"].is_array())
    throw vectors::InputError(file, 0, "not Google Benchmark JSON output (no \"benchmarks\" array)");
  for (Row& r : t.rows) {
    const std::string name = "BM_Variant/" + r.variant + "/" + r.set;
    std::optional<double> plain, median;
    for (const auto& e : b["benchmarks"]) {
      if (!e.is_object() || e.value("run_name", e.value("name", "")) != name) continue;
      if (!e.contains("items_per_second") || !e["items_per_second"].is_number()) continue;
      const double ns = 1e9 / e["items_per_second"].get<double>();
      if (e.value("run_type", "") == "aggregate") {
        if (e.value("aggregate_name", "") == "median") median = ns;
      } else if (!plain) {
        plain = ns;
      }
    }
    if (!median && !plain) throw vectors::InputError(file, 0, "no benchmark " + name + " with items_per_second");
    r.ns_per_test = median ? median : plain;
  }
  t.bench_file = file;
}

// ---- Output -------------------------------------------------------------------

namespace {

json counts_json(const OpCounts& c) {
  return {{"add", c.add}, {"mul", c.mul}, {"div", c.div}, {"sqrt", c.sqrt},
          {"cmp", c.cmp}, {"neg", c.neg}, {"cvt", c.cvt}, {"total", c.total()}};
}
json field_json(const FieldStats& f) { return {{"n", f.n}, {"median", f.median}, {"p99", f.p99}, {"max", f.max}}; }

std::string fmt(double x, int prec = 2) {
  std::ostringstream o;
  o.setf(std::ios::fixed);
  o.precision(prec);
  o << x;
  return o.str();
}
std::string counts_md(const OpCounts& c) {
  std::ostringstream o;
  o << fmt(c.add, 0) << "/" << fmt(c.mul, 0) << "/" << fmt(c.div, 0) << "/" << fmt(c.sqrt, 0) << "/" << fmt(c.cmp, 0);
  return o.str();
}

}  // namespace

json to_json(const Table& t) {
  json j;
  j["profile"] = t.profile;
  j["bench_file"] = t.bench_file;
  json variants_list = json::array();
  for (const Variant& v : variants()) variants_list.push_back({{"name", v.name}, {"what", v.what}});
  j["variants"] = variants_list;
  json rows = json::array();
  for (const Row& r : t.rows) {
    rows.push_back({{"variant", r.variant},
                    {"set", r.set},
                    {"vectors", r.vectors},
                    {"judged", r.judged},
                    {"bits", {{"t", field_json(r.t)}, {"point", field_json(r.point)}, {"normal", field_json(r.normal)}}},
                    {"wrong_hit_rate", r.wrong_hit},
                    {"wrong_hits", r.wrong_hits},
                    {"wrong_index_rate", r.wrong_index},
                    {"wrong_indices", r.wrong_indices},
                    {"ops_per_quad", counts_json(r.per_quad)},
                    {"ops_per_hit", counts_json(r.per_hit)},
                    {"ops_per_image_quad", counts_json(r.per_image_quad)},
                    {"ops_per_test", counts_json(r.per_test)},
                    {"ns_per_test", r.ns_per_test ? json(*r.ns_per_test) : json(nullptr)}});
  }
  j["rows"] = rows;
  return j;
}

std::string to_markdown(const Table& t) {
  std::ostringstream o;
  o << "Profile " << t.profile << "; times from " << (t.bench_file.empty() ? "(none)" : t.bench_file)
    << ". Bits: log2(1 + ulps) against the exact geometry, on vectors where both hit the same quadric"
       " (median / p99 / max). Operators add/mul/div/sqrt/cmp.\n\n";
  o << "| variant | set | judged | t bits | point bits | normal bits | wrong hit | wrong index | ops/quad | "
       "ops/hit | ops/test | ns/test |\n";
  o << "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  auto f3 = [](const FieldStats& f) { return fmt(f.median) + " / " + fmt(f.p99) + " / " + fmt(f.max); };
  for (const Row& r : t.rows) {
    o << "| " << r.variant << " | " << r.set << " | " << r.judged << " | " << f3(r.t) << " | " << f3(r.point)
      << " | " << f3(r.normal) << " | " << fmt(100 * r.wrong_hit, 3) << "% | " << fmt(100 * r.wrong_index, 3)
      << "% | " << counts_md(r.per_quad) << " | " << counts_md(r.per_hit) << " | " << fmt(r.per_test.total(), 1)
      << " | " << (r.ns_per_test ? fmt(*r.ns_per_test, 1) : std::string("-")) << " |\n";
  }
  return o.str();
}

std::vector<std::string> write_table(const Table& t, const std::string& out_dir) {
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) throw std::runtime_error(out_dir + ": cannot create the output folder: " + ec.message());
  const std::string jpath = (fs::path(out_dir) / "variants.json").string();
  const std::string mpath = (fs::path(out_dir) / "variants.md").string();
  const json j = to_json(t);
  // The plots first: a failing plot leaves no table behind.
  const std::string data = (fs::path(out_dir) / "variants-plot-data.json").string();
  {
    vectors::AtomicWriter w(data);
    w.write_line(j.dump(-1, ' ', false, json::error_handler_t::replace));
    w.commit();
  }
  std::vector<std::string> files;
  try {
    files = reports::run_plot("variants", data, out_dir);
  } catch (...) {
    fs::remove(data, ec);
    throw;
  }
  fs::remove(data, ec);
  {
    vectors::AtomicWriter w(jpath);
    w.write_line(j.dump(2));
    w.commit();
  }
  {
    vectors::AtomicWriter w(mpath);
    w.write(to_markdown(t));
    w.commit();
  }
  files.insert(files.begin(), {"variants.json", "variants.md"});
  return files;
}

}  // namespace quadcheck::variants
