// quadcheck judge: judging many vectors: in memory (judge_pairs) and streaming
// a vector file with its result file (judge_files).
//
// Streaming with bounded memory: a batch of vectors and their results is read
// (ids checked pair by pair), judged by `threads` workers while the next batch
// is read, and written in input order; only two batches and the summary are
// held. The judgement file and its summary go through AtomicWriter, so bad
// input leaves neither.
#include <algorithm>
#include <atomic>
#include <exception>
#include <filesystem>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "brief.hpp"
#include "quadcheck/judge/judge.hpp"
#include "quadcheck/vectors/io.hpp"
#include "quadcheck/vectors/shard.hpp"

namespace quadcheck::judge {
namespace {

namespace qv = quadcheck::vectors;
namespace qo = quadcheck::oracle;

unsigned thread_count(unsigned t) { return t ? t : std::max(1u, std::thread::hardware_concurrency()); }

// One vector and its result; the buffers are reused from batch to batch.
struct Item {
  std::uint64_t pos = 0;
  qv::Vector v;
  qv::Result r;
  qo::Judgement j;   // kept only when someone asks for the judgements
  std::string line;  // the JSON line, when a file is written
  detail::Brief brief;
};

// Judges items[0..n) on `threads` threads (the caller's included).
void judge_batch(std::vector<Item>& items, std::size_t n, unsigned threads, const qo::Options& opt, bool lines,
                 bool keep) {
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
          qo::Judgement j = qo::judge(it.v, it.r, opt);
          if (lines) it.line = judgement_line(it.v.id, j);
          it.brief = detail::brief_of(j);
          if (keep) it.j = std::move(j);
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

qo::Options oracle_options(const core::Profile& p, qo::BoundMethod m) {
  qo::Options o;
  o.profile = p;
  o.bound_method = m;
  return o;
}

}  // namespace

Summary judge_pairs(std::span<const qv::Vector> vectors, std::span<const qv::Result> results, const Options& opt,
                    const OnJudgement& on_judgement) {
  if (vectors.size() != results.size())
    throw std::invalid_argument("judge_pairs: " + std::to_string(vectors.size()) + " vectors but " +
                                std::to_string(results.size()) + " results");
  if (opt.batch == 0) throw std::invalid_argument("judge_pairs: batch must be at least 1");
  Summary s;
  s.profile = opt.profile;
  s.bound_method = opt.bound_method;
  if (!results.empty()) s.backend = results.front().backend;
  const qo::Counters before = qo::counters();
  const qo::Options o = oracle_options(opt.profile, opt.bound_method);
  std::vector<Item> items(std::min(opt.batch, vectors.size()));
  for (std::size_t first = 0; first < vectors.size(); first += items.size()) {
    const std::size_t n = std::min(items.size(), vectors.size() - first);
    for (std::size_t i = 0; i < n; ++i) {
      if (vectors[first + i].id != results[first + i].id)
        throw std::invalid_argument("judge_pairs: result id '" + results[first + i].id + "' does not match vector '" +
                                    vectors[first + i].id + "' (pair " + std::to_string(first + i) + ")");
      items[i].pos = first + i;
      items[i].v = vectors[first + i];
      items[i].r = results[first + i];
    }
    judge_batch(items, n, thread_count(opt.threads), o, false, static_cast<bool>(on_judgement));
    for (std::size_t i = 0; i < n; ++i) {
      detail::add_brief(s, items[i].pos, items[i].v.id, items[i].brief);
      if (on_judgement) on_judgement(items[i].pos, items[i].v, items[i].j);
    }
  }
  const qo::Counters after = qo::counters();
  s.counters = {after.quads_fast - before.quads_fast,         after.quads_exact - before.quads_exact,
                after.compares_fast - before.compares_fast,   after.compares_exact - before.compares_exact,
                after.outputs_fast - before.outputs_fast,     after.outputs_exact - before.outputs_exact,
                after.midpoints_exact - before.midpoints_exact};
  return s;
}

Summary judge_files(const FileJob& job) {
  const Options& opt = job.opt;
  if (opt.batch == 0) throw std::runtime_error("quadcheck judge: --batch must be at least 1");
  if (job.shard.n == 0 || job.shard.k == 0 || job.shard.k > job.shard.n)
    throw std::runtime_error("quadcheck judge: bad shard " + job.shard.text());
  const unsigned threads = thread_count(opt.threads);
  const std::string& in = job.vectors_file;
  const std::string& res = job.results_file;

  qv::VectorReader vin(in);
  qv::ResultReader rin(res);
  // Shards (vectors/shard.hpp): a vector file written by gen --shard holds
  // one shard of a set (its vectors' positions in the set follow from it);
  // results written by eval --shard of a whole set hold only that shard's
  // results, paired with the shard's vectors (judge --shard, the same K/N).
  auto shard_of = [](const qv::LineReader& r) {
    try {
      return qv::shard_of(r.provenance());
    } catch (const std::invalid_argument& e) {
      throw qv::InputError(r.path(), 1, e.what());
    }
  };
  const qv::Shard vshard = shard_of(vin), rshard = shard_of(rin), jshard = job.shard;
  if (!vshard.whole() && !jshard.whole())
    throw qv::InputError(in, 1, "the file is already shard " + vshard.text() + " of a set; judge it without --shard");
  if (!rshard.whole() && rshard != vshard && rshard != jshard)
    throw qv::InputError(res, 1, "the results hold shard " + rshard.text() + " of a set, but the vectors are " +
                                     (vshard.whole() ? "a whole set" : "shard " + vshard.text()) +
                                     (jshard.whole() ? "" : " judged as shard " + jshard.text()) +
                                     (vshard.whole() && jshard.whole() ? " (judge --shard " + rshard.text() + ")" : ""));
  const bool sparse = !jshard.whole() && rshard == jshard;  // results of the judged shard only
  const std::string sidecar = summary_path(job.judgements_file);

  Summary summary;
  summary.vectors_file = in;
  summary.results_file = res;
  summary.judgements_file = job.judgements_file;
  summary.bound_method = opt.bound_method;

  // The profile: job.profile, else the first result's. Without job.profile
  // every result must name the same one, and one that names none (a board or
  // C-simulation result) is refused: the judge cannot guess its platform.
  std::optional<core::Profile> prof = job.profile;
  std::string result_profile;  // the first result's profile text
  std::size_t result_profile_line = 0;

  json params;
  params["vectors"] = in;
  params["results"] = res;
  std::uint64_t seed = 0;
  if (const auto& p = vin.provenance()) seed = p->seed;
  std::optional<qv::AtomicWriter> out;
  std::optional<qv::AtomicWriter> side;

  qo::reset_counters();
  qo::Options o = oracle_options(core::Profile{}, opt.bound_method);
  params["bound_method"] = qo::method_name(opt.bound_method);
  if (!jshard.whole()) params["shard"] = jshard.text();
  if (!vshard.whole()) params["shard"] = vshard.text();
  std::vector<Item> batches[2] = {std::vector<Item>(opt.batch), std::vector<Item>(opt.batch)};
  bool vectors_done = false;
  std::uint64_t pos = 0;  // of the next vector in the file
  auto read_batch = [&](std::vector<Item>& items) -> std::size_t {
    std::size_t n = 0;
    while (n < items.size()) {
      Item& it = items[n];
      if (!vin.next(it.v)) {
        vectors_done = true;
        return n;
      }
      const std::uint64_t at = vshard.position(pos++);  // in the whole set
      if (sparse && !jshard.holds(at)) continue;        // another shard's, without a result here
      if (!rin.next(it.r)) {
        throw qv::InputError(res, rin.line(),
                             "the results end after " + std::to_string(rin.count()) + " but vector '" + it.v.id +
                                 "' (" + in + ":" + std::to_string(vin.line()) + ") has none");
      }
      if (it.r.id != it.v.id) {
        throw qv::InputError(res, rin.line(),
                             "result id '" + it.r.id + "' does not match vector '" + it.v.id + "' (" + in + ":" +
                                 std::to_string(vin.line()) + ")");
      }
      it.pos = at;
      if (result_profile_line == 0) {
        result_profile = it.r.profile;
        result_profile_line = rin.line();
        summary.backend = it.r.backend;
        if (!prof) {
          if (result_profile.empty())
            throw qv::InputError(res, rin.line(),
                                 "the results name no profile (board or C-simulation results, backend '" +
                                     it.r.backend + "'): pass --profile to say which core profile to judge under");
          prof = core::parse_profile(result_profile);
          if (!prof)
            throw qv::InputError(res, rin.line(),
                                 "result profile '" + result_profile + "' is not a core profile; pass --profile");
        }
        o.profile = *prof;
        summary.profile = *prof;
        params["profile"] = core::profile_name(*prof);
        params["profile_spec"] = core::to_spec(*prof);
        params["backend"] = summary.backend;
        out.emplace(job.judgements_file);
        out->write_line(qv::format_provenance_line(
            qv::make_provenance("judgements", "quadcheck judge", seed, params.dump())));
        side.emplace(sidecar);
      } else if (!job.profile && it.r.profile != result_profile) {
        throw qv::InputError(res, rin.line(),
                             "result profile '" + it.r.profile + "' differs from '" + result_profile + "' (line " +
                                 std::to_string(result_profile_line) +
                                 "); pass --profile to judge them all under one");
      }
      if (!jshard.holds(it.pos)) continue;  // another shard's
      ++n;
    }
    return n;
  };
  const bool keep = static_cast<bool>(job.on_judgement);
  int cur = 0;
  std::size_t n = read_batch(batches[cur]);
  while (n > 0) {
    std::exception_ptr judge_error;
    std::size_t next_n = 0;
    {
      std::jthread judging([&] {
        try {
          judge_batch(batches[cur], n, threads, o, true, keep);
        } catch (...) {
          judge_error = std::current_exception();
        }
      });
      if (!vectors_done) next_n = read_batch(batches[1 - cur]);
    }  // joined (also when reading threw)
    if (judge_error) std::rethrow_exception(judge_error);
    for (std::size_t i = 0; i < n; ++i) {
      const Item& it = batches[cur][i];
      out->write_line(it.line);
      detail::add_brief(summary, it.pos, it.v.id, it.brief);
      if (keep) job.on_judgement(it.pos, it.v, it.j);
    }
    if (job.progress) {
      const auto size = vin.file_size();
      job.progress(summary.vectors, size ? static_cast<double>(vin.bytes_read()) / static_cast<double>(size) : -1.0);
    }
    cur = 1 - cur;
    n = next_n;
  }
  // (A vector file without vectors has already thrown "no vectors in file".)
  qv::Result extra;
  if (rin.next(extra))
    throw qv::InputError(res, rin.line(),
                         "result '" + extra.id + "' has no vector (" + in + " has " + std::to_string(vin.count()) +
                             ")");
  summary.counters = qo::counters();
  side->write_line(summary.to_json().dump(2));
  out->commit();
  try {
    side->commit();
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove(job.judgements_file, ec);
    throw;
  }
  return summary;
}

}  // namespace quadcheck::judge
