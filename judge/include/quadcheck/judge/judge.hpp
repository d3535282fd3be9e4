// quadcheck judge: the judging job as a library (docs/oracle.md, "quadcheck
// judge"). oracle::judge() judges one vector; this library judges many and
// tallies them:
//
//  * judgement_line(id, j): the judgement's JSON line (the schema of the
//    judgement file; scripts key on it: change it only by adding fields).
//  * Summary: the class tally (count, worst ULPs and bits, worst error/bound
//    per class, example ids), the rounding/geometry parts, oracle paths and
//    bound bugs. add() one judgement, merge() another summary (threads,
//    shards), to_json()/from_json() (the OUT.summary.json schema).
//  * judge_pairs(vectors, results, opt): in memory, no files: judges each
//    (vector, result) pair and returns the summary. For the gate and reports.
//  * judge_files(job): streams a vector file and a result file in step (ids
//    checked pair by pair), judges batches on job.threads workers, writes
//    the judgement file and its summary atomically (bad input: InputError
//    "FILE:LINE: what", no file left), and returns the summary.
//
// Thread-safe; the oracle's path counters are process-wide, so two jobs
// running at once count each other's paths (Summary::counters).
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>

#include <nlohmann/json.hpp>

#include "quadcheck/core/profile.hpp"
#include "quadcheck/oracle/oracle.hpp"
#include "quadcheck/vectors/shard.hpp"
#include "quadcheck/vectors/vector.hpp"

namespace quadcheck::judge {

using json = nlohmann::ordered_json;

// The judgement file's line for one judged vector.
json judgement_json(const std::string& id, const oracle::Judgement& j);
std::string judgement_line(const std::string& id, const oracle::Judgement& j);

// A summary's per-class row. Ids come with their position in the input (the
// vector's 0-based ordinal), so that merging shards picks the same "first"
// vector as one unsharded run.
struct ClassStats {
  std::uint64_t count = 0;
  std::uint64_t with_hit = 0;  // vectors where kernel and (a) both hit: the ULP columns
  std::uint64_t worst_t_ulps = 0, worst_point_ulps = 0;
  double worst_bits = 0, worst_bits_geometric = 0;
  std::string example;   // the first vector of the class
  std::uint64_t example_pos = 0;
  std::string worst_id;  // the first vector with worst_bits (when with_hit > 0)
  std::uint64_t worst_pos = 0;
  std::uint64_t bounded = 0;     // vectors where the bound applies
  std::uint64_t with_ratio = 0;  // ... and an error sits beside it (the kernel's hit is (a)'s)
  double worst_ratio = 0;        // the largest error / bound (<= 1 unless a bound bug)
  std::string worst_ratio_id;
  std::uint64_t worst_ratio_pos = 0;
  std::uint64_t at_risk = 0;     // vectors with a decision at risk
  std::uint64_t bound_bugs = 0;
  friend bool operator==(const ClassStats&, const ClassStats&) = default;
};

struct Summary {
  // What was judged (written to the summary JSON; empty when not known).
  std::string vectors_file, results_file, judgements_file, backend;
  core::Profile profile{};
  oracle::BoundMethod bound_method = oracle::BoundMethod::kEnclosure;

  std::array<ClassStats, oracle::kClassCount> cls{};
  std::array<std::uint64_t, oracle::kClassCount> rounding{}, geometry{};
  std::uint64_t vectors = 0;
  std::uint64_t bound_bugs = 0;
  std::string first_bound_bug;
  std::uint64_t first_bound_bug_pos = 0;
  oracle::Counters counters{};  // oracle paths taken

  void add(std::uint64_t pos, const std::string& id, const oracle::Judgement& j);
  // Adds another summary's vectors (a thread's or a shard's); the result is
  // the summary of both inputs, whatever the order of the merges.
  void merge(const Summary& other);
  std::uint64_t unexplained() const { return cls[static_cast<std::size_t>(oracle::Class::kUnexplained)].count; }
  const ClassStats& of(oracle::Class c) const { return cls[static_cast<std::size_t>(c)]; }

  json to_json() const;
  // Throws std::runtime_error naming the key on a summary it cannot read.
  static Summary from_json(const json& j);
  friend bool operator==(const Summary&, const Summary&);
};

// The summary file beside a judgement file: J.jsonl -> J.summary.json, any
// other name gets ".summary.json" appended.
std::string summary_path(const std::string& judgements_file);

// Called now and then with the vectors judged so far and the share of the
// input read (0..1, or -1 when unknown).
using Progress = std::function<void(std::uint64_t vectors, double fraction)>;
// Called for every judgement in input order (on the caller's thread).
using OnJudgement = std::function<void(std::uint64_t pos, const vectors::Vector&, const oracle::Judgement&)>;

struct Options {
  core::Profile profile{};
  oracle::BoundMethod bound_method = oracle::BoundMethod::kEnclosure;
  unsigned threads = 0;     // 0: one per hardware thread
  std::size_t batch = 4096; // vectors judged at a time (bounds memory)
};

// In memory: judges results[i] against vectors[i] under opt.profile (ids
// must match: std::invalid_argument otherwise). on_judgement may be empty.
Summary judge_pairs(std::span<const vectors::Vector> vectors, std::span<const vectors::Result> results,
                    const Options& opt, const OnJudgement& on_judgement = {});

struct FileJob {
  std::string vectors_file, results_file, judgements_file;
  // The core profile; none: the one the results name (all must name the same
  // one). Results that name none (board, C simulation) need it: InputError.
  std::optional<core::Profile> profile;
  Options opt;          // opt.profile is ignored (see `profile`)
  // Shard k of n (1 <= k <= n): only vectors whose 0-based position p has
  // p % n == k - 1 are judged; n = 1 judges all.
  vectors::Shard shard;
  Progress progress;
  OnJudgement on_judgement;
};
Summary judge_files(const FileJob& job);

}  // namespace quadcheck::judge
