// bench_variants: time per test of every kernel variant (variants/variants.hpp)
// on the vector sets of `quadcheck variants`, in one binary so that every
// ratio comes from one run:
//
//   BM_Variant/<variant>/<set>: each iteration evaluates every vector of the
//   set once (variants::evaluate_many, scalar, one thread); items = vectors,
//   so items_per_second is tests per CPU second. Sets: `default` (the
//   built-in set) and `stress:<family>` for the families of
//   QUADCHECK_VARIANT_STRESS (comma-separated, default
//   "cancellation,a_near_zero"), QUADCHECK_VARIANT_COUNT vectors each
//   (default 2000), seed 1: the defaults of `quadcheck variants`.
//
// Feed its JSON to `quadcheck variants --bench FILE` (docs/variants.md):
//   build/release/bench/bench_variants --benchmark_out=bench.json --benchmark_out_format=json
//     --benchmark_repetitions=3 --benchmark_enable_random_interleaving=true (one line)
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "quadcheck/variants/table.hpp"

namespace qv = quadcheck::variants;
namespace core = quadcheck::core;

namespace {

std::string env(const char* name, const char* fallback) {
  const char* v = std::getenv(name);
  return v && *v ? v : fallback;
}

void bm_variant(benchmark::State& state, const qv::Variant* v, std::shared_ptr<const qv::VectorSet> set) {
  const auto in = qv::inputs(*set);
  std::vector<core::Output> out(in.size());
  const core::Profile prof{};
  for (auto _ : state) {
    qv::evaluate_many(in, v->spec, prof, out);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(in.size()));
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::shared_ptr<const qv::VectorSet>> sets;
  sets.push_back(std::make_shared<const qv::VectorSet>(qv::default_set()));
  const auto count = static_cast<std::size_t>(std::stoul(env("QUADCHECK_VARIANT_COUNT", "2000")));
  std::stringstream fams(env("QUADCHECK_VARIANT_STRESS", "cancellation,a_near_zero"));
  for (std::string f; std::getline(fams, f, ',');)
    if (!f.empty()) sets.push_back(std::make_shared<const qv::VectorSet>(qv::stress_set(f, count, 1)));
  for (const qv::Variant& v : qv::variants())
    for (const auto& s : sets)
      benchmark::RegisterBenchmark(("BM_Variant/" + std::string(v.name) + "/" + s->name).c_str(), bm_variant, &v, s);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
