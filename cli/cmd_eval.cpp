// quadcheck eval: evaluate every vector of a file on a backend.
//
// Backends are rows of kBackends: a name, a line for --help, whether it takes
// a core profile, and a factory for the function that evaluates one vector.
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "progress.hpp"
#include "quadcheck/core/batch.hpp"
#include "quadcheck/core/kernel.hpp"
#include "quadcheck/core/profile.hpp"
#include "quadcheck/oracle/oracle.hpp"
#include "quadcheck/vectors/digest.hpp"
#include "quadcheck/vectors/io.hpp"
#include "quadcheck/vectors/shard.hpp"
#include "shard_flag.hpp"

namespace quadcheck::cli {
namespace {

namespace qv = quadcheck::vectors;

struct BackendSetup {
  core::Profile profile;     // from --profile
  std::string profile_name;  // core::profile_name(profile)
};

// Evaluates one vector into `out` (id, words, status; backend/profile are
// filled in by the caller).
using EvalFn = std::function<void(const qv::Vector&, qv::Result& out)>;

struct Backend {
  std::string_view name;
  std::string_view what;
  bool uses_profile;
  EvalFn (*make)(const BackendSetup&);
};

EvalFn make_core(const BackendSetup& s) {
  return [p = s.profile](const qv::Vector& v, qv::Result& out) {
    const core::Output o = core::evaluate(v.input(), p);
    out.words = o.words;
    out.status = o.status;
  };
}

// Reference (a), the exact-arithmetic kernel, as `words`; reference (b), the
// geometric truth, as the `geometric` words. The profile decides eps and the
// inverse-sqrt read of (a); the status is the core model's (it depends only on
// num_quads and the coefficients given).
EvalFn make_oracle(const BackendSetup& s) {
  return [p = s.profile](const qv::Vector& v, qv::Result& out) {
    oracle::Options opt;
    opt.profile = p;
    const oracle::Analysis an = oracle::analyze(v, opt);
    out.words = an.exact_kernel.words;
    out.geometric = an.geometric.words;
    out.status = core::evaluate(v.input(), p).status;
  };
}

constexpr Backend kBackends[] = {
    {"core", "the bit-exact C++ model (quadcheck::core)", true, &make_core},
    {"oracle",
     "the exact references (quadcheck::oracle): words = reference (a), the exact-arithmetic kernel; "
     "\"geometric\" = reference (b), the geometric truth",
     true, &make_oracle},
};

const Backend* find_backend(std::string_view name) {
  for (const auto& b : kBackends)
    if (b.name == name) return &b;
  return nullptr;
}

struct EvalArgs {
  std::string in;
  std::string out;
  std::string backend = "core";
  std::string profile = std::string(core::default_profile().name);
  std::string engine = "batch";  // core backend: batch (SIMD) or scalar; the words are the same
  unsigned threads = 1;
  bool no_skip = false;  // batch engine: no certified skipping of quadrics (the same bytes)
  qv::Shard shard;  // --shard K/N: only shard K of N of the input (vectors/shard.hpp); 1/1: all
};

// Vectors evaluated per block by the batch core.
constexpr std::size_t kBlock = 8192;

int run_eval(const EvalArgs& a) {
  const Backend* be = find_backend(a.backend);
  if (!be) throw std::runtime_error("quadcheck eval: unknown backend \"" + a.backend + "\"");
  const auto prof = core::parse_profile(a.profile);
  if (!prof) throw std::runtime_error("quadcheck eval: bad --profile \"" + a.profile + "\" (see --help)");
  if (a.engine != "batch" && a.engine != "scalar")
    throw std::runtime_error("quadcheck eval: unknown --engine \"" + a.engine + "\" (batch or scalar)");
  BackendSetup setup{*prof, core::profile_name(*prof)};
  const EvalFn eval = be->make(setup);

  qv::VectorReader reader(a.in);
  // The shard the results hold: --shard of a whole set, or the input's own
  // (a file written by gen --shard), never both.
  qv::Shard shard;
  try {
    shard = qv::shard_of(reader.provenance());
  } catch (const std::invalid_argument& e) {
    throw qv::InputError(a.in, 1, e.what());
  }
  qv::Shard pick;  // the positions of this file evaluated
  if (!a.shard.whole()) {
    if (!shard.whole())
      throw qv::InputError(a.in, 1, "the file is already shard " + shard.text() + " of a set; --shard " +
                                        a.shard.text() + " splits whole sets only");
    shard = pick = a.shard;
  }
  nlohmann::ordered_json params;
  params["input"] = a.in;
  params["input_digest"] = qv::file_digest(a.in);
  params["backend"] = a.backend;
  params["profile"] = be->uses_profile ? setup.profile_name : "";
  if (be->uses_profile) params["profile_spec"] = core::to_spec(*prof);
  std::uint64_t seed = 0;
  if (const auto& p = reader.provenance()) {
    seed = p->seed;
    params["input_generator"] = p->generator;
    params["input_date"] = p->date;
  }
  if (!shard.whole()) params["shard"] = shard.text();
  qv::ResultWriter writer(a.out, qv::make_provenance("results", "quadcheck eval", seed, params.dump()));
  std::uint64_t pos = 0;  // of the next vector in the input
  auto next = [&](qv::Vector& into) {
    while (reader.next(into))
      if (pick.holds(pos++)) return true;
    return false;
  };

  Progress progress("eval", "vectors");
  qv::Vector v;
  qv::Result r;
  r.backend = a.backend;
  r.profile = be->uses_profile ? setup.profile_name : "";
  auto report = [&] {
    const auto size = reader.file_size();
    progress.update(writer.count(),
                    size ? static_cast<double>(reader.bytes_read()) / static_cast<double>(size) : -1.0);
  };
  if (a.backend == "core" && a.engine == "batch") {
    // Blocks of vectors through the batch core (core/batch.hpp), on --threads.
    std::vector<qv::Vector> block;
    std::vector<core::KernelInput> in;
    std::vector<core::Output> out;
    bool more = true;
    while (more) {
      block.clear();
      while (block.size() < kBlock && (more = next(v))) block.push_back(std::move(v));
      in.clear();
      for (const auto& b : block) in.push_back(b.input());
      out.resize(in.size());
      core::BatchOptions opt;
      opt.skip = opt.beat = !a.no_skip;
      core::evaluate_batch(in, *prof, out, a.threads, opt);
      for (std::size_t i = 0; i < block.size(); ++i) {
        r.id = block[i].id;
        r.words = out[i].words;
        r.status = out[i].status;
        writer.write(r);
      }
      report();
    }
    progress.finish();
    writer.commit();
    return kExitOk;
  }
  while (next(v)) {
    r.id = v.id;
    eval(v, r);
    writer.write(r);
    report();
  }
  progress.finish();
  writer.commit();
  return kExitOk;
}

}  // namespace

void register_eval(CLI::App& app) {
  auto args = std::make_shared<EvalArgs>();
  std::string backends, presets;
  for (const auto& b : kBackends) backends += "\n  " + std::string(b.name) + ": " + std::string(b.what);
  for (const auto& p : core::kPresets)
    presets += "\n  " + std::string(p.name) + ": " + std::string(p.what);
  auto* cmd = app.add_subcommand("eval", "Evaluate every vector of a file on a backend, writing a result file");
  cmd->add_option("--in,-i", args->in, "Vector file to read (JSON Lines, see docs/vector-format.md)")
      ->required();
  cmd->add_option("--out,-o", args->out,
                  "Result file to write; written to a temporary file and renamed when complete, "
                  "so nothing is left on an error")
      ->required();
  cmd->add_option("--backend,-b", args->backend, "What evaluates the vectors (see below)")
      ->capture_default_str();
  cmd->add_option("--profile,-p", args->profile,
                  "Core profile: a preset name, a preset followed by overrides, or overrides alone, "
                  "e.g. hw-ftz | intended,sub=ftz | read=lp64,beyond=0x1. Keys: read=int32|lp64, "
                  "beyond=N, sub=ieee|ftz, nan=x86|canonical, eps=double|float")
      ->capture_default_str();
  cmd->add_option("--engine", args->engine,
                  "Core backend only: batch (the SIMD batch core, core/batch.hpp) or scalar "
                  "(core::evaluate, one vector at a time); the result files are byte-identical")
      ->capture_default_str();
  cmd->add_option("--threads,-j", args->threads,
                  "Core backend, batch engine: threads evaluating each block of vectors; the result "
                  "file does not depend on it")
      ->check(CLI::Range(1u, 256u))
      ->capture_default_str();
  cmd->add_flag("--no-skip", args->no_skip,
                "Core backend, batch engine: evaluate every quadric for every ray, without the "
                "certified skipping of quadrics a camera ray certainly misses and of roots that "
                "cannot beat a ray's nearest hit (core/skip.hpp); the result file is the same");
  add_shard_flag(cmd, &args->shard,
                  "Evaluate only shard K of N (K/N) of a whole vector set: the vectors at positions p with "
                  "p % N == K - 1, recorded in the header (judge --shard K/N pairs them with the vectors); "
                  "a file written by gen --shard is evaluated whole and keeps its shard");
  cmd->footer("Backends:" + backends + "\nProfile presets (the first is the default):" + presets +
              "\nExit status 0 when every vector was evaluated; 2 on bad input (one line FILE:LINE: what) "
              "with no output file written.");
  cmd->callback([args] { run_job("eval", [args] { return run_eval(*args); }); });
}

}  // namespace quadcheck::cli
