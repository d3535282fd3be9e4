// Throughput of the scalar core model.
//
//  BM_Scalar50/<profile>: one 20x20 camera image against a 50-quadric scene,
//    reported as ray-quadric tests per second ("tests/s").
//  BM_Image/<quads>: one 20x20 image over 1..500 quadrics in batches of 50,
//    as the paper's Python host drives the board (Table 1, "Per-Image").
#include <benchmark/benchmark.h>

#include <cstdint>
#include <vector>

#include "quadcheck/core.hpp"

namespace qc = quadcheck::core;

namespace {

// Deterministic scene: spheres and ellipsoids in front of a pinhole camera.
// splitmix64 keeps the scene identical on every platform.
std::uint64_t splitmix(std::uint64_t& s) {
  std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}
double unit(std::uint64_t& s) { return static_cast<double>(splitmix(s) >> 11) * 0x1p-53; }

std::vector<float> scene(std::size_t quads, std::uint64_t seed) {
  std::vector<float> c;
  c.reserve(quads * qc::layout::kCoeffsPerQuad);
  for (std::size_t q = 0; q < quads; ++q) {
    const double cx = unit(seed) * 8 - 4, cy = unit(seed) * 8 - 4, cz = 6 + unit(seed) * 10;
    const double rx = 0.3 + unit(seed), ry = 0.3 + unit(seed), rz = 0.3 + unit(seed);
    const double a = 1 / (rx * rx), e = 1 / (ry * ry), h = 1 / (rz * rz);
    // (x-cx)^2 a + (y-cy)^2 e + (z-cz)^2 h - 1 = 0
    const double v[10] = {a, 0, 0, -a * cx, e, 0, -e * cy, h, -h * cz,
                          a * cx * cx + e * cy * cy + h * cz * cz - 1};
    for (double x : v) c.push_back(static_cast<float>(x));
  }
  return c;
}

std::vector<qc::Ray> camera(int w, int h) {
  std::vector<qc::Ray> rays;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      rays.push_back({{0, 0, 0},
                      {(static_cast<float>(x) + 0.5F) / static_cast<float>(w) - 0.5F,
                       (static_cast<float>(y) + 0.5F) / static_cast<float>(h) - 0.5F, 1.0F}});
  return rays;
}

void BM_Scalar50(benchmark::State& state, const char* profile_name) {
  const qc::Profile prof = *qc::find_preset(profile_name);
  const auto coeffs = scene(50, 1);
  const auto rays = camera(20, 20);
  qc::KernelInput in;
  in.num_quads = 50;
  in.coeffs = coeffs;
  std::uint64_t hits = 0;
  for (auto _ : state) {
    for (const auto& r : rays) {
      in.ray = r;
      const qc::Output o = qc::evaluate(in, prof);
      hits += o.hit();
      benchmark::DoNotOptimize(o);
    }
  }
  const double tests = static_cast<double>(state.iterations()) * static_cast<double>(rays.size()) * 50;
  state.counters["tests/s"] = benchmark::Counter(tests, benchmark::Counter::kIsRate);
  state.counters["hit_frac"] =
      static_cast<double>(hits) / (static_cast<double>(state.iterations()) * static_cast<double>(rays.size()));
}
BENCHMARK_CAPTURE(BM_Scalar50, intended, "intended");
BENCHMARK_CAPTURE(BM_Scalar50, csim_lp64, "csim-lp64");
BENCHMARK_CAPTURE(BM_Scalar50, hw_ftz, "hw-ftz");

// One image, as the paper's host: each ray against each batch of <= 50
// quadrics, keeping the nearest hit over batches.
void BM_Image(benchmark::State& state) {
  const auto quads = static_cast<std::size_t>(state.range(0));
  const auto coeffs = scene(quads, 2);
  const auto rays = camera(20, 20);
  const qc::Profile prof{};
  std::uint64_t hits = 0;
  for (auto _ : state) {
    for (const auto& r : rays) {
      float best = 0;
      bool any = false;
      for (std::size_t first = 0; first < quads; first += qc::layout::kMaxQuads) {
        const std::size_t n = std::min(qc::layout::kMaxQuads, quads - first);
        qc::KernelInput in;
        in.ray = r;
        in.num_quads = static_cast<std::int32_t>(n);
        in.coeffs = std::span<const float>(coeffs).subspan(first * qc::layout::kCoeffsPerQuad,
                                                           n * qc::layout::kCoeffsPerQuad);
        const qc::Output o = qc::evaluate(in, prof);
        if (o.hit() && (!any || o.words[0] < best)) {
          best = o.words[0];
          any = true;
        }
      }
      hits += any;
    }
    benchmark::DoNotOptimize(hits);
  }
  state.counters["s/image"] = benchmark::Counter(static_cast<double>(state.iterations()),
                                                 benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["tests/s"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * static_cast<double>(rays.size() * quads),
      benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Image)->Arg(1)->Arg(10)->Arg(50)->Arg(51)->Arg(100)->Arg(250)->Arg(500)->Unit(benchmark::kMicrosecond);

// The 32-bit-read inverse square root alone.
void BM_InvSqrt(benchmark::State& state) {
  float x = 1.0F, acc = 0;
  for (auto _ : state) {
    acc += qc::inv_sqrt<qc::Arith<qc::Subnormals::kIeee, qc::NanMode::kX86>>(x, qc::InvSqrtRead::kInt32, 0);
    x += 1.0F;
    benchmark::DoNotOptimize(acc);
  }
}
BENCHMARK(BM_InvSqrt);

}  // namespace

BENCHMARK_MAIN();
