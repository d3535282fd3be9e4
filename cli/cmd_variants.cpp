// quadcheck variants: run time against error for kernel variants
// (variants/table.hpp): error against the exact geometry, operator counts and
// (from a bench_variants JSON file) time per test, as a table, JSON,
// Markdown and Pareto plots.
#include <cstdio>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "quadcheck/variants/table.hpp"

namespace quadcheck::cli {
namespace {

struct VariantsArgs {
  std::string variants;  // comma-separated; empty: all
  std::string stress = "cancellation,a_near_zero";
  std::size_t count = 2000;
  std::uint64_t seed = 1;
  bool no_default = false;
  std::string profile = "intended";
  std::string bench;
  std::string out_dir;
  unsigned threads = 0;
};

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

int run_variants(const VariantsArgs& a) {
  const auto prof = core::parse_profile(a.profile);
  if (!prof) throw std::runtime_error("quadcheck variants: --profile " + a.profile + ": not a profile");
  std::vector<const variants::Variant*> which;
  if (a.variants.empty()) {
    for (const auto& v : variants::variants()) which.push_back(&v);
  } else {
    for (const auto& n : split(a.variants)) {
      const auto* v = variants::find_variant(n);
      if (!v) throw std::runtime_error("quadcheck variants: --variants: no variant '" + n + "' (see --help)");
      which.push_back(v);
    }
  }
  std::vector<variants::VectorSet> sets;
  if (!a.no_default) sets.push_back(variants::default_set());
  for (const auto& f : split(a.stress)) {
    try {
      sets.push_back(variants::stress_set(f, a.count, a.seed));
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error("quadcheck variants: --stress: " + std::string(e.what()) + " (see --help)");
    }
  }
  if (sets.empty()) throw std::runtime_error("quadcheck variants: no vector set (--no-default and no --stress)");
  if (a.count == 0) throw std::runtime_error("quadcheck variants: --count must be >= 1");
  variants::Table t = variants::measure(sets, which, *prof, a.profile, a.threads);
  if (!a.bench.empty()) variants::add_times(t, a.bench);  // bad file: InputError, nothing written
  std::fputs(variants::to_markdown(t).c_str(), stdout);
  if (!a.out_dir.empty()) {
    const auto files = variants::write_table(t, a.out_dir);
    std::printf("variants:");
    for (const auto& f : files) std::printf(" %s/%s", a.out_dir.c_str(), f.c_str());
    std::printf("\n");
  }
  return kExitOk;
}

}  // namespace

void register_variants(CLI::App& app) {
  auto args = std::make_shared<VariantsArgs>();
  std::string names;
  for (const auto& v : variants::variants()) names += std::string(names.empty() ? "" : ", ") + std::string(v.name);
  std::string families;
  for (const auto& f : variants::stress_family_names()) families += (families.empty() ? "" : ", ") + f;
  auto* cmd = app.add_subcommand(
      "variants", "Run time against error for kernel variants: error against the exact geometry, float operators "
                  "by kind, time per test from a bench_variants JSON file; table, JSON, Markdown, Pareto plots");
  cmd->add_option("--variants", args->variants, "Comma-separated variants (default all): " + names);
  cmd->add_option("--stress", args->stress, "Comma-separated stress families beside the default set: " + families)
      ->capture_default_str();
  cmd->add_option("--count,-n", args->count, "Vectors per stress family")->capture_default_str();
  cmd->add_option("--seed", args->seed, "Seed of the stress families")->capture_default_str();
  cmd->add_flag("--no-default", args->no_default, "Leave out the built-in default set");
  cmd->add_option("--profile,-p", args->profile, "Core profile of the float variants (as for eval)")
      ->capture_default_str();
  cmd->add_option("--bench", args->bench,
                  "Google Benchmark JSON of bench_variants (--benchmark_out=F) for the time column");
  cmd->add_option("--threads", args->threads, "Oracle threads (0: one per core)")->capture_default_str();
  cmd->add_option("--out-dir,-o", args->out_dir,
                  "Write variants.json, variants.md, variants-ops-vs-error.png and (with --bench) "
                  "variants-time-vs-error.png here");
  cmd->footer("The variants, the measures and the commands: docs/variants.md. Exit status 0; 2 on bad flags, "
              "a bad bench file or a missing plotting library.");
  cmd->callback([args] { run_job("variants", [args] { return run_variants(*args); }); });
}

}  // namespace quadcheck::cli
