// quadcheck judge: judge a result file (core, C simulation, board, oracle)
// against the oracle, one JSON line per vector, and summarise by class.
//
// Streaming with bounded memory: a batch of vectors and their results is read
// (ids checked pair by pair), judged by --threads workers, and written in input
// order; only the batch and the per-class summary are held. The output and its
// sidecar summary go through AtomicWriter, so bad input leaves neither.
// Format and decisions: docs/oracle.md, "quadcheck judge".
#include <algorithm>
#include <atomic>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "judge_job.hpp"
#include "progress.hpp"
#include "quadcheck/core/kernel.hpp"
#include "quadcheck/core/profile.hpp"
#include "quadcheck/oracle/oracle.hpp"
#include "quadcheck/vectors/io.hpp"

namespace quadcheck::cli {
namespace {

namespace qv = quadcheck::vectors;
namespace qo = quadcheck::oracle;
using json = nlohmann::ordered_json;

// J.jsonl -> J.summary.json; any other name gets ".summary.json" appended.
std::string summary_path(const std::string& out) {
  const std::string ext = ".jsonl";
  if (out.size() > ext.size() && out.compare(out.size() - ext.size(), ext.size(), ext) == 0)
    return out.substr(0, out.size() - ext.size()) + ".summary.json";
  return out + ".summary.json";
}

// ULPs as JSON: an integer, or null when exactly one side is NaN.
json ulps_json(std::uint64_t u) { return u == qo::kNanUlps ? json(nullptr) : json(u); }

json metrics_json(const qo::Metrics& m) {
  json o;
  o["hit_agrees"] = m.hit_agrees;
  o["index_agrees"] = m.index_agrees;
  json u = json::array(), b = json::array();
  for (const auto& w : m.words) {
    u.push_back(ulps_json(w.ulps));
    b.push_back(w.bits);
  }
  o["ulps"] = std::move(u);
  o["bits"] = std::move(b);
  o["max_bits"] = m.max_bits;
  o["normal_angle"] = m.normal_angle;              // NaN (undefined) is written as null
  o["normal_length_error"] = m.normal_length_error;
  return o;
}

// A bound or ratio as JSON: a number, "inf" (no finite bound), or null (NaN:
// not defined).
json num_json(double x) {
  if (x != x) return nullptr;
  if (x == std::numeric_limits<double>::infinity()) return "inf";
  return x;
}

// {"t": x, "point": [..], "normal": [..]} of three getters.
template <typename F>
json fields_json(F&& get) {
  json o;
  o["t"] = num_json(get(0, 0));
  json p = json::array(), n = json::array();
  for (std::size_t k = 0; k < 3; ++k) p.push_back(num_json(get(1, k)));
  for (std::size_t k = 0; k < 3; ++k) n.push_back(num_json(get(2, k)));
  o["point"] = std::move(p);
  o["normal"] = std::move(n);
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

// One output line for a judged vector.
std::string judgement_line(const std::string& id, const qo::Judgement& j) {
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
  return o.dump(-1, ' ', false, json::error_handler_t::replace);
}

// What the summary needs of one judgement.
struct Brief {
  qo::Class cls = qo::Class::kUnexplained, rounding = qo::Class::kUnexplained,
            geometry = qo::Class::kUnexplained;
  bool both_hit_a = false, both_hit_b = false;
  std::uint64_t t_ulps = 0, point_ulps = 0;
  double bits_a = 0, bits_b = 0;
  bool bound_applies = false, has_ratio = false, at_risk = false, bound_bug = false;
  double worst_ratio = 0;
};

Brief brief_of(const qo::Judgement& j) {
  Brief b;
  b.cls = j.cls;
  b.rounding = j.rounding;
  b.geometry = j.geometry;
  auto hit = [](const core::Words8& w) { return core::bits(w[core::layout::kOutT]) != core::bits(-1.0F); };
  b.both_hit_a = j.vs_exact.hit_agrees && hit(j.exact_kernel.words);
  b.both_hit_b = j.vs_geometric.hit_agrees && hit(j.geometric.words);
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

struct ClassStats {
  std::uint64_t count = 0;
  std::uint64_t with_hit = 0;  // vectors where kernel and (a) both hit: the ULP columns
  std::uint64_t worst_t_ulps = 0, worst_point_ulps = 0;
  double worst_bits = 0, worst_bits_geometric = 0;
  std::string example;   // the first vector of the class
  std::string worst_id;  // the first vector with worst_bits (when with_hit > 0)
  std::uint64_t bounded = 0;    // vectors where the bound applies
  std::uint64_t with_ratio = 0; // ... and an error sits beside it (the kernel's hit is (a)'s)
  double worst_ratio = 0;       // the largest error / bound (<= 1 unless a bound bug)
  std::string worst_ratio_id;
  std::uint64_t at_risk = 0;    // vectors with a decision at risk
  std::uint64_t bound_bugs = 0;
};

struct Summary {
  std::array<ClassStats, qo::kClassCount> cls;
  std::array<std::uint64_t, qo::kClassCount> rounding{}, geometry{};
  std::uint64_t vectors = 0;
  std::uint64_t bound_bugs = 0;
  std::string first_bound_bug;

  void add(const std::string& id, const Brief& b) {
    ++vectors;
    if (b.bound_bug && bound_bugs++ == 0) first_bound_bug = id;
    ++rounding[static_cast<std::size_t>(b.rounding)];
    ++geometry[static_cast<std::size_t>(b.geometry)];
    ClassStats& s = cls[static_cast<std::size_t>(b.cls)];
    if (s.count++ == 0) s.example = id;
    if (b.both_hit_a) {
      if (s.with_hit++ == 0 || b.bits_a > s.worst_bits) {
        s.worst_bits = std::max(s.worst_bits, b.bits_a);
        s.worst_id = id;
      }
      s.worst_t_ulps = std::max(s.worst_t_ulps, b.t_ulps);
      s.worst_point_ulps = std::max(s.worst_point_ulps, b.point_ulps);
    }
    if (b.both_hit_b) s.worst_bits_geometric = std::max(s.worst_bits_geometric, b.bits_b);
    s.bounded += b.bound_applies;
    if (b.has_ratio && (s.with_ratio++ == 0 || b.worst_ratio > s.worst_ratio)) {
      s.worst_ratio = std::max(s.worst_ratio, b.worst_ratio);
      s.worst_ratio_id = id;
    }
    s.at_risk += b.at_risk;
    s.bound_bugs += b.bound_bug;
  }
  std::uint64_t unexplained() const { return cls[static_cast<std::size_t>(qo::Class::kUnexplained)].count; }
};

json counters_json(const qo::Counters& c) {
  return json{{"quads_fast", c.quads_fast},       {"quads_exact", c.quads_exact},
              {"compares_fast", c.compares_fast}, {"compares_exact", c.compares_exact},
              {"outputs_fast", c.outputs_fast},   {"outputs_exact", c.outputs_exact},
              {"midpoints_exact", c.midpoints_exact}};
}

json summary_json(const JudgeArgs& a, const core::Profile& prof, const std::string& backend, const Summary& s,
                  const qo::Counters& c) {
  json o;
  o["vectors_file"] = a.in;
  o["results_file"] = a.results;
  o["judgements_file"] = a.out;
  o["backend"] = backend;
  o["profile"] = core::profile_name(prof);
  o["profile_spec"] = core::to_spec(prof);
  o["bound_method"] = a.bound_method;
  o["vectors"] = s.vectors;
  o["unexplained"] = s.unexplained();
  o["bound_bugs"] = s.bound_bugs;
  json classes = json::array();
  for (std::size_t k = 0; k < qo::kClassCount; ++k) {
    const ClassStats& cs = s.cls[k];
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
    classes.push_back(std::move(r));
  }
  o["classes"] = std::move(classes);
  auto parts = [](const std::array<std::uint64_t, qo::kClassCount>& n) {
    json p = json::object();
    for (std::size_t k = 0; k < qo::kClassCount; ++k)
      if (n[k]) p[qo::class_name(static_cast<qo::Class>(k))] = n[k];
    return p;
  };
  o["rounding_parts"] = parts(s.rounding);
  o["geometry_parts"] = parts(s.geometry);
  o["counters"] = counters_json(c);
  return o;
}

std::string ulps_text(std::uint64_t u) {
  if (u == qo::kNanUlps) return "nan";
  return std::to_string(u);
}

void print_table(const JudgeArgs& a, const core::Profile& prof, const std::string& backend, const Summary& s,
                 const qo::Counters& c, const std::string& sidecar) {
  std::printf("quadcheck judge: %" PRIu64 " vectors, backend %s, profile %s\n", s.vectors, backend.c_str(),
              core::profile_name(prof).c_str());
  std::printf("%-32s %9s %9s %10s %8s %8s %9s %8s  %s\n", "class", "count", "t ulps", "point ulps", "bits(a)",
              "bits(b)", "err/bound", "at risk", "example");
  for (std::size_t k = 0; k < qo::kClassCount; ++k) {
    const ClassStats& cs = s.cls[k];
    if (cs.count == 0) continue;
    const std::string tu = cs.with_hit ? ulps_text(cs.worst_t_ulps) : "-";
    const std::string pu = cs.with_hit ? ulps_text(cs.worst_point_ulps) : "-";
    // Rounded down below 1 (0.9999 shows 0.999, never 1), so that "1" or more is a bound bug.
    char ratio[32] = "-";
    if (cs.with_ratio && cs.worst_ratio < 1)
      std::snprintf(ratio, sizeof ratio, "%.3f", std::floor(cs.worst_ratio * 1000) / 1000);
    else if (cs.with_ratio)
      std::snprintf(ratio, sizeof ratio, "%.3g!", cs.worst_ratio);
    char risk[32] = "-";
    if (cs.bounded) std::snprintf(risk, sizeof risk, "%" PRIu64, cs.at_risk);
    std::printf("%-32s %9" PRIu64 " %9s %10s %8.2f %8.2f %9s %8s  %s\n", qo::class_name(static_cast<qo::Class>(k)),
                cs.count, tu.c_str(), pu.c_str(), cs.worst_bits, cs.worst_bits_geometric, ratio, risk,
                cs.example.c_str());
  }
  auto share = [](std::uint64_t fast, std::uint64_t exact) {
    const std::uint64_t n = fast + exact;
    return n ? 100.0 * static_cast<double>(fast) / static_cast<double>(n) : 100.0;
  };
  std::printf("oracle paths: quadrics %" PRIu64 " fast / %" PRIu64 " exact (%.2f%% fast); compares %" PRIu64
              " / %" PRIu64 "; outputs %" PRIu64 " / %" PRIu64 "; exact midpoints %" PRIu64 "\n",
              c.quads_fast, c.quads_exact, share(c.quads_fast, c.quads_exact), c.compares_fast, c.compares_exact,
              c.outputs_fast, c.outputs_exact, c.midpoints_exact);
  if (s.unexplained())
    std::printf("UNEXPLAINED: %" PRIu64 " vectors (an oracle or core bug; first: %s)\n", s.unexplained(),
                s.cls[static_cast<std::size_t>(qo::Class::kUnexplained)].example.c_str());
  else
    std::printf("unexplained: 0\n");
  if (s.bound_bugs)
    std::printf("BOUND BUGS: %" PRIu64 " vectors (an error above its rigorous bound, or a flipped decision not "
                "flagged at risk; first: %s)\n",
                s.bound_bugs, s.first_bound_bug.c_str());
  else
    std::printf("bound bugs: 0 (every error <= its bound, every flip flagged at risk)\n");
  std::printf("judgements: %s; summary: %s\n", a.out.c_str(), sidecar.c_str());
}

// One vector and its result; the buffers are reused from batch to batch.
struct Item {
  qv::Vector v;
  qv::Result r;
  std::string line;
  Brief brief;
};

// Judges items[0..n) on `threads` threads (the caller's included).
void judge_batch(std::vector<Item>& items, std::size_t n, unsigned threads, const qo::Options& opt) {
  std::atomic<std::size_t> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto work = [&] {
    try {
      constexpr std::size_t kChunk = 16;
      for (;;) {
        const std::size_t first = next.fetch_add(kChunk, std::memory_order_relaxed);
        if (first >= n) return;
        for (std::size_t i = first; i < std::min(n, first + kChunk); ++i) {
          Item& it = items[i];
          const qo::Judgement j = qo::judge(it.v, it.r, opt);
          it.line = judgement_line(it.v.id, j);
          it.brief = brief_of(j);
        }
      }
    } catch (...) {
      const std::lock_guard<std::mutex> lock(error_mutex);
      if (!error) error = std::current_exception();
      next.store(n, std::memory_order_relaxed);
    }
  };
  {
    std::vector<std::jthread> pool;
    const unsigned extra = n > 64 ? threads - 1 : 0;  // a small batch is not worth a thread
    for (unsigned t = 0; t < extra; ++t) pool.emplace_back(work);
    work();
  }  // joined
  if (error) std::rethrow_exception(error);
}

}  // namespace

int run_judge(const JudgeArgs& a) {
  std::optional<core::Profile> prof;
  if (!a.profile.empty()) {
    prof = core::parse_profile(a.profile);
    if (!prof) throw std::runtime_error("quadcheck judge: bad --profile \"" + a.profile + "\" (see --help)");
  }
  if (a.batch == 0) throw std::runtime_error("quadcheck judge: --batch must be at least 1");
  qo::BoundMethod method{};
  if (!qo::parse_method(a.bound_method, &method))
    throw std::runtime_error("quadcheck judge: bad --bound-method \"" + a.bound_method +
                             "\" (enclosure or running)");
  unsigned threads = a.threads;
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());

  qv::VectorReader vin(a.in);
  qv::ResultReader rin(a.results);
  const std::string sidecar = summary_path(a.out);

  // The profile: --profile, else the first result's, else the default. Without
  // --profile every result must name the same one.
  std::string result_profile;  // the first result's profile text
  std::size_t result_profile_line = 0;
  std::string backend;         // the first result's backend

  json params;
  params["vectors"] = a.in;
  params["results"] = a.results;
  std::uint64_t seed = 0;
  if (const auto& p = vin.provenance()) seed = p->seed;
  std::optional<qv::AtomicWriter> out;
  std::optional<qv::AtomicWriter> side;

  qo::reset_counters();
  qo::Options opt;
  opt.bound_method = method;
  params["bound_method"] = qo::method_name(method);
  Summary summary;
  Progress progress("judge", "vectors");
  // Two batches: while one is judged (on `threads` workers), the next is read
  // and checked (the reading is serial and takes about as long).
  std::vector<Item> batches[2] = {std::vector<Item>(a.batch), std::vector<Item>(a.batch)};
  bool vectors_done = false;
  auto read_batch = [&](std::vector<Item>& items) -> std::size_t {
    std::size_t n = 0;
    while (n < items.size()) {
      Item& it = items[n];
      if (!vin.next(it.v)) {
        vectors_done = true;
        return n;
      }
      if (!rin.next(it.r)) {
        throw qv::InputError(a.results, rin.line(),
                             "the results end after " + std::to_string(rin.count()) + " but vector '" + it.v.id +
                                 "' (" + a.in + ":" + std::to_string(vin.line()) + ") has none");
      }
      if (it.r.id != it.v.id) {
        throw qv::InputError(a.results, rin.line(),
                             "result id '" + it.r.id + "' does not match vector '" + it.v.id + "' (" + a.in + ":" +
                                 std::to_string(vin.line()) + ")");
      }
      if (result_profile_line == 0) {
        result_profile = it.r.profile;
        result_profile_line = rin.line();
        backend = it.r.backend;
        if (!prof) {
          if (result_profile.empty()) {
            prof = core::default_profile().profile;
          } else {
            prof = core::parse_profile(result_profile);
            if (!prof)
              throw qv::InputError(a.results, rin.line(),
                                   "result profile '" + result_profile + "' is not a core profile; pass --profile");
          }
        }
        opt.profile = *prof;
        params["profile"] = core::profile_name(*prof);
        params["profile_spec"] = core::to_spec(*prof);
        params["backend"] = backend;
        out.emplace(a.out);
        out->write_line(qv::format_provenance_line(
            qv::make_provenance("judgements", "quadcheck judge", seed, params.dump())));
        side.emplace(sidecar);
      } else if (a.profile.empty() && it.r.profile != result_profile) {
        throw qv::InputError(a.results, rin.line(),
                             "result profile '" + it.r.profile + "' differs from '" + result_profile + "' (line " +
                                 std::to_string(result_profile_line) +
                                 "); pass --profile to judge them all under one");
      }
      ++n;
    }
    return n;
  };
  int cur = 0;
  std::size_t n = read_batch(batches[cur]);
  while (n > 0) {
    std::exception_ptr judge_error;
    std::size_t next_n = 0;
    {
      std::jthread judging([&] {
        try {
          judge_batch(batches[cur], n, threads, opt);
        } catch (...) {
          judge_error = std::current_exception();
        }
      });
      if (!vectors_done) next_n = read_batch(batches[1 - cur]);
    }  // joined (also when reading threw)
    if (judge_error) std::rethrow_exception(judge_error);
    for (std::size_t i = 0; i < n; ++i) {
      out->write_line(batches[cur][i].line);
      summary.add(batches[cur][i].v.id, batches[cur][i].brief);
    }
    const auto size = vin.file_size();
    progress.update(summary.vectors,
                    size ? static_cast<double>(vin.bytes_read()) / static_cast<double>(size) : -1.0);
    cur = 1 - cur;
    n = next_n;
  }
  // (A vector file without vectors has already thrown "no vectors in file".)
  qv::Result extra;
  if (rin.next(extra))
    throw qv::InputError(a.results, rin.line(),
                         "result '" + extra.id + "' has no vector (" + a.in + " has " +
                             std::to_string(vin.count()) + ")");
  progress.finish();

  const qo::Counters c = qo::counters();
  side->write_line(summary_json(a, *prof, backend, summary, c).dump(2));
  out->commit();
  try {
    side->commit();
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove(a.out, ec);
    throw;
  }
  if (a.print_table) print_table(a, *prof, backend, summary, c, sidecar);
  std::fflush(stdout);
  if (summary.unexplained()) {
    std::fprintf(stderr,
                 "quadcheck judge: WARNING: %" PRIu64
                 " vectors UNEXPLAINED: an oracle or core bug, please report (first: %s)\n",
                 summary.unexplained(), summary.cls[static_cast<std::size_t>(qo::Class::kUnexplained)].example.c_str());
    if (a.fail_on_unexplained) return kExitFailed;
  }
  if (summary.bound_bugs) {
    std::fprintf(stderr,
                 "quadcheck judge: WARNING: %" PRIu64
                 " vectors with a BOUND BUG (error above the rigorous bound, or a flip not flagged at risk): "
                 "an oracle bug, please report (first: %s)\n",
                 summary.bound_bugs, summary.first_bound_bug.c_str());
    if (a.fail_on_unexplained) return kExitFailed;
  }
  return kExitOk;
}

void register_judge(CLI::App& app) {
  auto args = std::make_shared<JudgeArgs>();
  auto* cmd = app.add_subcommand("judge", "Judge a result file against the oracle's exact references");
  cmd->add_option("--in,-i", args->in, "Vector file (JSON Lines, see docs/vector-format.md)")->required();
  cmd->add_option("--results,-r", args->results,
                  "Result file of any backend (core, oracle, C simulation, board); result ids must be the "
                  "vector ids in the same order")
      ->required();
  cmd->add_option("--out,-o", args->out,
                  "Judgement file to write, one JSON line per vector; the summary goes beside it as "
                  "OUT.summary.json (J.jsonl -> J.summary.json). Both are written atomically")
      ->required();
  cmd->add_option("--profile,-p", args->profile,
                  "Core profile to judge under (as for eval); default: the profile the results name "
                  "(all must name the same), or intended when they name none");
  cmd->add_option("--bound-method", args->bound_method,
                  "How the rigorous error bound is computed: enclosure (the exact values enclosed by the "
                  "certified double filter; within a few 2^-50 of the error) or running (running error "
                  "analysis of every float operation: what the operations could accumulate); "
                  "docs/error-analysis.md")
      ->capture_default_str();
  cmd->add_option("--threads,-t", args->threads, "Worker threads; 0 = one per hardware thread")
      ->capture_default_str();
  cmd->add_option("--batch", args->batch, "Vectors read and judged at a time (bounds memory)")
      ->capture_default_str();
  cmd->add_flag("--fail-on-unexplained", args->fail_on_unexplained,
                "Exit 1 when a vector is UNEXPLAINED or has a bound bug (default: exit 0 with a warning)");
  cmd->footer(
      "Prints a per-class summary table on stdout (count, worst ULPs of t and of the point and worst bits "
      "against the exact-arithmetic kernel (a), worst bits against the geometric truth (b), the worst ratio of "
      "the error to its rigorous bound (<= 1; above is a bound bug), the vectors with a decision at risk, one "
      "example id).\n"
      "Exit status 0 when it ran, whatever it found (an UNEXPLAINED vector, an oracle or core bug, is a "
      "warning on stderr and in the summary; --fail-on-unexplained makes it 1); 2 on bad input (one line "
      "FILE:LINE: what) with no output file written.");
  cmd->callback([args] { run_job("judge", [args] { return run_judge(*args); }); });
}

}  // namespace quadcheck::cli
