// quadcheck variants: run time against error (`quadcheck variants`).
//
// For each kernel variant (variants.hpp) on each vector set: the error of its
// words against the exact geometry (oracle reference (b)): median, p99 and
// max bits per field, wrong-hit and wrong-index rates; its float operators by
// kind (CountOps, ops.hpp): per quadric and per hit on the datapath, and per
// test as executed on the set; and, from a Google Benchmark JSON file of
// bench_variants, its time per test. Written as JSON and Markdown, with
// Pareto plots (reports/plot/variants.py through reports/plot.hpp).
// docs/variants.md has the definitions and the commands.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "quadcheck/core/profile.hpp"
#include "quadcheck/variants/ops.hpp"
#include "quadcheck/variants/variants.hpp"
#include "quadcheck/vectors/vector.hpp"

namespace quadcheck::variants {

using json = nlohmann::ordered_json;

struct VectorSet {
  std::string name;  // "default" or "stress:<family>"
  std::vector<vectors::Vector> vectors;
};

// The built-in default set (`quadcheck gen`).
VectorSet default_set();
// `count` vectors of a stress family (vectors/stress.hpp) by name, from `seed`.
// Throws std::invalid_argument naming the family when there is none.
VectorSet stress_set(const std::string& family, std::size_t count, std::uint64_t seed);
std::vector<std::string> stress_family_names();

// The inputs of a set, as the variants and the bench take them (valid while
// the set lives).
std::vector<core::KernelInput> inputs(const VectorSet& set);

struct FieldStats {
  std::uint64_t n = 0;  // vectors where both the variant and the truth hit (the normal: and it is defined)
  double median = 0, p99 = 0, max = 0;  // bits, log2(1 + ulps) (oracle::word_metric); the point and
                                        // the normal take the worst of their 3 words
};

struct Row {
  std::string variant, set;
  std::uint64_t vectors = 0;   // in the set
  std::uint64_t judged = 0;    // in the kernel's domain with a defined reference
  FieldStats t, point, normal;
  double wrong_hit = 0;        // share of judged vectors where the variant hits and the truth misses, or back
  double wrong_index = 0;      // share of judged vectors where both hit but on different quadrics
  std::uint64_t wrong_hits = 0, wrong_indices = 0;
  OpCounts per_quad;           // datapath: one quadric's path, every branch, and its scan step
  OpCounts per_hit;            // datapath: the hit (point, gradient, normalisation, words)
  OpCounts per_image_quad;     // datapath, once per image and quadric (hoist only)
  OpCounts per_test;           // executed, mean per test on the set
  std::optional<double> ns_per_test;  // from the bench file (CPU time)
};

struct Table {
  std::string profile = "intended";
  std::string bench_file;  // empty: no times
  std::vector<Row> rows;   // variant-major, sets in the order given
};

// Measures error and operator counts (no times). threads 0: one per hardware thread.
Table measure(std::span<const VectorSet> sets, std::span<const Variant* const> which, const core::Profile& prof,
              const std::string& profile_name, unsigned threads = 0);

// The operator counts of a variant's datapath: one quadric's path with its
// scan step, the hit, and (hoist) the per-image work of one quadric.
struct Datapath {
  OpCounts per_quad, per_hit, per_image_quad;
};
Datapath datapath_counts(const Spec& s, const core::Profile& prof);

// Fills ns_per_test from Google Benchmark's JSON output of bench_variants
// (benchmarks named BM_Variant/<variant>/<set>; the median aggregate when
// there are repetitions, else the run). Throws vectors::InputError (FILE:0)
// when the file is not such output or lacks a row of the table.
void add_times(Table& t, const std::string& bench_json_file);

json to_json(const Table& t);
std::string to_markdown(const Table& t);

// Writes D/variants.json, D/variants.md and the plots (time against error
// when times are known, operators against error) into out_dir; returns the
// names of the files written. A failing plot (reports::PlotError) leaves none.
std::vector<std::string> write_table(const Table& t, const std::string& out_dir);

}  // namespace quadcheck::variants
