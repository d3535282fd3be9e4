// fuzz/make_corpus.cpp - writes the checked-in seed corpora of the fuzz
// targets (fuzz/corpus/<name>/seed-*). Deterministic: the same build writes
// the same bytes, so `git diff` after a rerun shows only intended changes.
//
//   cmake --build build/fuzz-gcc --target fuzz_make_corpus
//   build/fuzz-gcc/fuzz/fuzz_make_corpus fuzz/corpus
//
// Existing seed-* files of each directory are replaced; other files (crash
// reproducers kept as regression-*) are left alone.
//  * profile_spec:  preset names, canonical specs, overrides, malformed specs.
//  * vector_reader: well-formed vector and result files in the writer's form
//    and written by hand (numbers, CRLF, blank lines), and one file per kind
//    of error of docs/vector-format.md.
//  * kernel_diff, oracle_judge: inputs of vectors/from_bytes.hpp's format, chosen from
//    a fixed pseudo-random stream so that each seed shows a new combination
//    of branches, hit/miss and special output words (kernel_diff), or a new
//    judgement class (oracle_judge), plus a few hand-assembled ones.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "fuzz_check.hpp"
#include "quadcheck/vectors/from_bytes.hpp"
#include "quadcheck/core/kernel.hpp"
#include "quadcheck/oracle/oracle.hpp"
#include "quadcheck/vectors/io.hpp"

namespace {

namespace fs = std::filesystem;
namespace qf = quadcheck::fuzz;
namespace qb = quadcheck::vectors::bytes;
namespace qv = quadcheck::vectors;
namespace core = quadcheck::core;
namespace oracle = quadcheck::oracle;

using Bytes = std::vector<std::uint8_t>;

struct Corpus {
  fs::path dir;
  int n = 0;
  explicit Corpus(const fs::path& root, const std::string& name) : dir(root / name) {
    fs::create_directories(dir);
    for (const auto& e : fs::directory_iterator(dir))
      if (e.path().filename().string().rfind("seed-", 0) == 0) fs::remove(e.path());
  }
  void add(const std::string& what, const std::string& bytes) {
    char num[16];
    std::snprintf(num, sizeof num, "seed-%02d-", n++);
    std::ofstream f(dir / (num + what), std::ios::binary);
    f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    if (!f) throw std::runtime_error("cannot write " + (dir / (num + what)).string());
  }
  void add(const std::string& what, const Bytes& b) { add(what, std::string(b.begin(), b.end())); }
};

void profile_specs(const fs::path& root) {
  Corpus c(root, "profile_spec");
  for (const auto& p : core::kPresets) {
    c.add("preset-" + std::string(p.name), std::string(p.name));
    c.add("spec-" + std::string(p.name), core::to_spec(p.profile));
  }
  const char* const kOthers[][2] = {
      {"override", "intended,sub=ftz"},
      {"overrides", "read=lp64,beyond=0x1,nan=canonical,eps=float"},
      {"beyond-decimal", "csim-lp64,beyond=4294967295"},
      {"beyond-too-big", "read=lp64,beyond=4294967296"},
      {"beyond-prefix-only", "read=lp64,beyond=0x"},
      {"beyond-int32", "read=int32,beyond=7"},
      {"trailing-comma", "intended,"},
      {"empty-item", "hw-ftz,,eps=float"},
      {"preset-second", "sub=ftz,hw-ftz"},
      {"upper-case-key", "READ=lp64"},
      {"empty", ""},
      {"unknown-value", "nan=arm"},
  };
  for (const auto& o : kOthers) c.add(o[0], std::string(o[1]));
}

// A fixed provenance (the date of a real run would change the bytes).
qv::Provenance header(const char* kind) {
  qv::Provenance p;
  p.kind = kind;
  p.generator = "fuzz_make_corpus";
  p.seed = 7;
  p.tool_version = "0.1.0";
  p.date = "2024-01-01T00:00:00Z";
  p.params = "{\"note\":\"seed\"}";
  return p;
}

qv::Vector decode(const Bytes& b, std::size_t max_quads) {
  qb::Bytes in(b.data(), b.size());
  return qb::build_vector(in, max_quads);
}

void vector_files(const fs::path& root, const std::vector<Bytes>& kernel_seeds) {
  Corpus c(root, "vector_reader");
  // The writer's form: vectors built by the fuzz builder (NaN payloads, -0,
  // subnormals), and their results under two profiles.
  std::string vec = qv::format_provenance_line(header("vectors")) + "\n";
  std::string res = qv::format_provenance_line(header("results")) + "\n";
  std::string res_oracle = res;
  for (std::size_t k = 0; k < 6 && k < kernel_seeds.size(); ++k) {
    qv::Vector v = decode(kernel_seeds[k], 3);
    v.id = "v" + std::to_string(k);
    vec += qv::format_vector_line(v) + "\n";
    const core::Profile prof = k % 2 ? *core::find_preset("hw-ftz") : core::Profile{};
    const core::Output o = core::evaluate(v.input(), prof);
    qv::Result r = qv::core_result(v.id, o, core::profile_name(prof));
    res += qv::format_result_line(r) + "\n";
    oracle::Options opt;
    opt.profile = prof;
    const oracle::Analysis an = oracle::analyze(v, opt);
    r.backend = oracle::kOracleBackend;
    r.words = an.exact_kernel.words;
    r.geometric = an.geometric.words;
    res_oracle += qv::format_result_line(r) + "\n";
  }
  c.add("writer-vectors.jsonl", vec);
  c.add("writer-results.jsonl", res);
  c.add("writer-results-geometric.jsonl", res_oracle);

  // By hand: numbers, optional keys, keys in another order, blank lines.
  const std::string ball = R"({"id":"ball","num_quads":1,"ray":[0,0.5,-4,0,0,1],"quads":[[1,0,0,0,1,0,0,1,0,-4]]})";
  c.add("numbers.jsonl", ball + "\n" +
                              R"({"quads":[],"ray":["0x7FC00001",0,0,1e-46,-0.0,1],"num_quads":0,"id":"empty scene"})" "\n");
  c.add("crlf-blank-lines.jsonl", "\r\n   \t\r\n" + ball + "\r\n\r\n");
  c.add("no-final-newline.jsonl", ball);
  c.add("negative-count.jsonl", R"({"id":"neg","num_quads":-3,"ray":[1,2,3,4,5,6],"quads":[],"out_init":[0,0,0,0,0,0,0,"0xffc00000"]})" "\n");
  c.add("two-quads.jsonl",
        R"({"id":"pair","num_quads":2,"ray":[-3,0,0,1,0,0],"quads":[[1,0,0,0,0,0,0,0,0,-1],[-1,0,0,0,-1,0,0,-1,0,2.25]]})" "\n");
  c.add("result-by-hand.jsonl",
        R"({"id":"r","words":["0xBF800000","0x0","0x00000000","0x00000000","0x00000000","0x00000000","0x00000000","0x00000000"],"status":"ok","backend":"board","profile":""})" "\n");
  c.add("result-extra-keys.jsonl",
        R"({"id":"r2","words":["0x40000000","0x3F800000","0x00000000","0x00000000","0xBF800000","0x00000000","0x00000000","0x00000000"],"status":"num_quads_negative","backend":"csim","profile":"csim-lp64","hit":true,"t":2,"note":[1,{"x":null}]})" "\n");

  // One of each error.
  c.add("err-empty", std::string());
  c.add("err-header-only.jsonl", qv::format_provenance_line(header("vectors")) + "\n");
  c.add("err-malformed.jsonl", R"({"id":"x",,})" "\n");
  c.add("err-truncated.jsonl", ball + "\n" + R"({"id":"y","num_quads":1,"ray":[0,0)");
  c.add("err-ray-count.jsonl", R"({"id":"a","num_quads":0,"ray":[0,0,0,0,1],"quads":[]})" "\n");
  c.add("err-bad-bits.jsonl", R"({"id":"a","num_quads":0,"ray":["0x3F80000",0,0,0,0,1],"quads":[]})" "\n");
  c.add("err-overflow.jsonl", R"({"id":"a","num_quads":0,"ray":[1e39,0,0,0,0,1],"quads":[]})" "\n");
  c.add("err-count-mismatch.jsonl", R"({"id":"a","num_quads":2,"ray":[0,0,0,0,0,1],"quads":[[1,1,1,1,1,1,1,1,1,1]]})" "\n");
  c.add("err-count-float.jsonl", R"({"id":"a","num_quads":1.0,"ray":[0,0,0,0,0,1],"quads":[[1,1,1,1,1,1,1,1,1,1]]})" "\n");
  c.add("err-unknown-key.jsonl", R"({"id":"a","num_quads":0,"ray":[0,0,0,0,0,1],"quads":[],"out_int":[]})" "\n");
  c.add("err-duplicate-key.jsonl", R"({"id":"a","id":"b","num_quads":0,"ray":[0,0,0,0,0,1],"quads":[]})" "\n");
  c.add("err-duplicate-id.jsonl", ball + "\n" + ball + "\n");
  c.add("err-header-late.jsonl", ball + "\n" + qv::format_provenance_line(header("vectors")) + "\n");
  c.add("err-wrong-kind.jsonl", qv::format_provenance_line(header("results")) + "\n" + ball + "\n");
  c.add("err-result-number-word.jsonl",
        R"({"id":"r","words":[-1,0,0,0,0,0,0,0],"status":"ok","backend":"core","profile":"intended"})" "\n");
  c.add("err-bad-utf8.jsonl", std::string("{\"id\":\"\xC3\x28\",\"num_quads\":0,\"ray\":[0,0,0,0,0,1],\"quads\":[]}\n"));
}

// Pseudo-random inputs of vectors/from_bytes.hpp's format, structured or raw.
Bytes random_input(std::mt19937& rng, std::uint8_t mode, std::size_t len) {
  Bytes b(len);
  for (auto& x : b) x = static_cast<std::uint8_t>(rng());
  b[0] = static_cast<std::uint8_t>((b[0] & 0xFEu) | mode);
  return b;
}

std::vector<Bytes> kernel_inputs(const fs::path& root) {
  Corpus c(root, "kernel_diff");
  std::vector<Bytes> kept;
  std::set<std::string> seen;
  std::mt19937 rng(20240101u);
  // Hand-assembled: a grid ray and one quadric of each structured kind.
  for (std::uint8_t kind = 0; kind < qb::kQuadKinds; ++kind) {
    const Bytes b{1, 1, 0, 0, 2, 1, 0, 0, 0, 1, kind, 3, 5, 2, 1, 4, 6, 3, 2, 1, 0, 0};
    c.add("structured-kind" + std::to_string(kind), b);
    kept.push_back(b);
  }
  for (int it = 0; it < 200000 && c.n < 40; ++it) {
    const std::uint8_t mode = it % 3 == 0 ? 0 : 1;
    Bytes b = random_input(rng, mode, 24 + static_cast<std::size_t>(rng() % 120));
    if (mode == 0) b[1] = static_cast<std::uint8_t>(b[1] % 6);  // few quadrics: small files
    const qv::Vector v = decode(b, core::layout::kMaxQuads);
    core::Trace tr;
    const core::Output o = core::evaluate(v.input(), core::Profile{}, &tr);
    std::string sig = std::to_string(mode) + (o.hit() ? "H" : "M");
    std::set<int> branches;
    for (std::int32_t x = 0; x < tr.evaluated; ++x)
      branches.insert(static_cast<int>(tr.quads[static_cast<std::size_t>(x)].branch));
    for (int br : branches) sig += std::to_string(br);
    for (float w : o.words) sig += core::is_nan(w) ? "n" : core::is_subnormal(w) ? "s" : "";
    if (!seen.insert(sig).second) continue;
    c.add(std::string(mode ? "structured-" : "raw-") + sig, b);
    kept.push_back(b);
  }
  return kept;
}

void judge_inputs(const fs::path& root) {
  Corpus c(root, "oracle_judge");
  std::set<std::string> seen;
  std::mt19937 rng(20240202u);
  for (int it = 0; it < 100000 && c.n < 40; ++it) {
    const std::uint8_t mode = it % 4 == 0 ? 0 : 1;
    Bytes b = random_input(rng, mode, 20 + static_cast<std::size_t>(rng() % 100));
    // Byte 0 picks the profile; the vector starts at byte 1.
    b[1] = static_cast<std::uint8_t>((b[1] & 0xFEu) | mode);
    qb::Bytes in(b.data(), b.size());
    const core::Profile prof = qb::pick_profile(in);
    const qv::Vector v = qb::build_vector(in, 4);
    const core::Output o = core::evaluate(v.input(), prof);
    const qv::Result r = qv::core_result(v.id, o);
    oracle::Options opt;
    opt.profile = prof;
    const oracle::Judgement j = oracle::judge(v, r, opt);
    const std::string sig = std::string(oracle::class_name(j.cls)) + "-" + oracle::class_name(j.rounding) +
                            (j.bounds.any_at_risk() ? "-risk" : "");
    if (!seen.insert(sig).second) continue;
    c.add(sig, b);
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s CORPUS_ROOT   (e.g. fuzz/corpus)\n", argv[0]);
    return 2;
  }
  const fs::path root = argv[1];
  profile_specs(root);
  const std::vector<Bytes> kernel = kernel_inputs(root);
  vector_files(root, kernel);
  judge_inputs(root);
  std::printf("seed corpora written under %s\n", root.c_str());
  return 0;
}
