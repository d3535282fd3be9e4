// Throughput of the core model, scalar and batch, beside the paper's listing.
//
//  BM_Listing50: the paper's listing (hw/kernel, intended 32-bit read)
//    compiled at -O2 -ffp-contract=off, on the BM_Scalar50 workload.
//  BM_Scalar50/<profile>: one 20x20 camera image against a 50-quadric scene,
//    reported as ray-quadric tests per second ("tests/s").
//  BM_Batch50/<profile>: the same image on the batch core (core/batch.hpp),
//    C hoisted for the camera's one origin and quadrics skipped by the
//    certified bound (core/skip.hpp); BM_Batch50NoSkip hoisted, not
//    skipping; BM_Batch50NoHoist neither;
//    BM_BatchStaged50: every ray as a call with quadrics of its own (the
//    path of vector files whose calls do not share a scene).
//  BM_Table1/<quads>: the paper's Table 1 workload (a 20x20 image over 1..500
//    quadrics, batches of 50 as the paper's host drives the board) on the
//    batch core, with the paper's FPGA and Python figures beside it;
//    BM_Table1/<row>/0 the same without skipping.
//  BM_Image/<quads>: one 20x20 image over 1..500 quadrics in batches of 50,
//    as the paper's Python host drives the board (Table 1, "Per-Image").
#include <benchmark/benchmark.h>

#include <cstdint>
#include <vector>

#include "listing_o2.hpp"
#include "quadcheck/core.hpp"
#include "quadcheck/core/batch.hpp"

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

// The listing itself: the 514-word buffer holds the scene; each ray is
// written into words 8-13 and the kernel called.
void BM_Listing50(benchmark::State& state) {
  const auto coeffs = scene(50, 1);
  const auto rays = camera(20, 20);
  std::vector<float> buf(qc::layout::kBufferWords, 0.0F);
  std::copy(coeffs.begin(), coeffs.end(), buf.begin() + qc::layout::kQuadBase);
  std::uint64_t hits = 0;
  for (auto _ : state) {
    for (const auto& r : rays) {
      for (std::size_t k = 0; k < 3; ++k) {
        buf[qc::layout::kRayOrigin + k] = r.origin[k];
        buf[qc::layout::kRayDirection + k] = r.direction[k];
      }
      bench_listing_o2(buf.data(), 50);
      hits += qc::bits(buf[0]) != qc::bits(-1.0F);
      benchmark::DoNotOptimize(buf.data());
    }
  }
  const double tests = static_cast<double>(state.iterations()) * static_cast<double>(rays.size()) * 50;
  state.counters["tests/s"] = benchmark::Counter(tests, benchmark::Counter::kIsRate);
  state.counters["hit_frac"] =
      static_cast<double>(hits) / (static_cast<double>(state.iterations()) * static_cast<double>(rays.size()));
}
BENCHMARK(BM_Listing50);

// The shares of the ray-quadric tests the certified bounds left out
// (core/skip.hpp): `skipped`, before computing (the ray misses); `beaten`,
// after A, B and disc (the roots were not computed: no lane could win).
void skip_counters(benchmark::State& state, const qc::BatchStats& st) {
  const double tests = static_cast<double>(st.tests);
  state.counters["skipped"] = st.tests ? static_cast<double>(st.skipped) / tests : 0.0;
  state.counters["beaten"] = st.tests ? static_cast<double>(st.beaten) / tests : 0.0;
}

void batch50(benchmark::State& state, const char* profile_name, bool hoist, bool ftz_flags = true,
             bool skip = true, bool beat = true) {
  const qc::Profile prof = *qc::find_preset(profile_name);
  const auto coeffs = scene(50, 1);
  const auto rays = camera(20, 20);
  std::vector<qc::Output> out(rays.size());
  std::uint64_t hits = 0;
  qc::BatchStats st;
  for (auto _ : state) {
    qc::evaluate_rays({}, 50, coeffs, rays, prof, out, qc::BatchOptions{hoist, ftz_flags, skip, skip && beat}, &st);
    for (const auto& o : out) hits += o.hit();
    benchmark::DoNotOptimize(out.data());
  }
  const double tests = static_cast<double>(state.iterations()) * static_cast<double>(rays.size()) * 50;
  state.counters["tests/s"] = benchmark::Counter(tests, benchmark::Counter::kIsRate);
  state.counters["hit_frac"] =
      static_cast<double>(hits) / (static_cast<double>(state.iterations()) * static_cast<double>(rays.size()));
  state.counters["hoisted"] = st.tests ? static_cast<double>(st.hoisted) / static_cast<double>(st.tests) : 0.0;
  skip_counters(state, st);
  // share of rays that ran the flushing code (FTZ profiles)
  state.counters["flushed"] = static_cast<double>(st.flushed) /
                              (static_cast<double>(state.iterations()) * static_cast<double>(rays.size()));
  state.SetLabel(qc::batch_target());
}
void BM_Batch50(benchmark::State& state, const char* profile_name) { batch50(state, profile_name, true); }
BENCHMARK_CAPTURE(BM_Batch50, intended, "intended");
BENCHMARK_CAPTURE(BM_Batch50, csim_lp64, "csim-lp64");
BENCHMARK_CAPTURE(BM_Batch50, hw_ftz, "hw-ftz");
// Hoisting without skipping: the speed-up of skipping is BM_Batch50 / this.
void BM_Batch50NoSkip(benchmark::State& state, const char* profile_name) {
  batch50(state, profile_name, true, true, false);
}
BENCHMARK_CAPTURE(BM_Batch50NoSkip, intended, "intended");
BENCHMARK_CAPTURE(BM_Batch50NoSkip, hw_ftz, "hw-ftz");
// The miss bound without the second one: the cost of cannot_beat on a
// sparse scene is BM_Batch50 against this.
void BM_Batch50NoBeat(benchmark::State& state, const char* profile_name) {
  batch50(state, profile_name, true, true, true, false);
}
BENCHMARK_CAPTURE(BM_Batch50NoBeat, intended, "intended");
void BM_Batch50NoHoist(benchmark::State& state, const char* profile_name) { batch50(state, profile_name, false); }
BENCHMARK_CAPTURE(BM_Batch50NoHoist, intended, "intended");
BENCHMARK_CAPTURE(BM_Batch50NoHoist, hw_ftz, "hw-ftz");
// FTZ without the flags' shortcut: every operation flushed, as in a scene full of subnormals.
void BM_Batch50Flushing(benchmark::State& state, const char* profile_name) { batch50(state, profile_name, true, false); }
BENCHMARK_CAPTURE(BM_Batch50Flushing, hw_ftz, "hw-ftz");

// The 20x20 camera image through 50 quadrics `coeffs` under `intended`
// with `opt`: tests/s and the skip counters.
void camera50(benchmark::State& state, const std::vector<float>& coeffs, const qc::BatchOptions& opt) {
  const auto rays = camera(20, 20);
  std::vector<qc::Output> out(rays.size());
  qc::BatchStats st;
  for (auto _ : state) {
    qc::evaluate_rays({}, 50, coeffs, rays, qc::Profile{}, out, opt, &st);
    benchmark::DoNotOptimize(out.data());
  }
  const double tests = static_cast<double>(state.iterations()) * static_cast<double>(rays.size()) * 50;
  state.counters["tests/s"] = benchmark::Counter(tests, benchmark::Counter::kIsRate);
  skip_counters(state, st);
}

// The cost of the skip test alone: the 50-quadric scene moved 100 units to
// the side, out of every ray's way (skipped = 1), with and without skipping.
void BM_Batch50Aside(benchmark::State& state) {
  auto coeffs = scene(50, 1);
  for (std::size_t q = 0; q < 50; ++q) {  // x -> x - 100: d' = d - 100 a, j' = j - 200 d + 10^4 a
    float* c = coeffs.data() + q * qc::layout::kCoeffsPerQuad;
    const double a = c[qc::layout::kA], d = c[qc::layout::kD];
    c[qc::layout::kJ] = static_cast<float>(c[qc::layout::kJ] - 200 * d + 1e4 * a);
    c[qc::layout::kD] = static_cast<float>(d - 100 * a);
  }
  camera50(state, coeffs, qc::BatchOptions{true, true, state.range(0) != 0, state.range(0) != 0});
}
BENCHMARK(BM_Batch50Aside)->Arg(1)->Arg(0);

// A scene with depth: every ray of the camera hits a sphere (quadric 0, t
// about 2-3) in front of 49 larger ones that every ray would also hit
// (centres 30-78 along z, radii 3/4 of that: near roots at 7.5 and beyond).
// The miss bound can skip none of them: its test is pure cost here. With
// the second bound (range(1) = 1) their roots are left out once each lane
// has its hit (`beaten`). range(0): the miss bound on (1) or off (0).
void BM_Batch50Hidden(benchmark::State& state) {
  std::vector<float> coeffs{1, 0, 0, 0, 1, 0, 0, 1, -10, 36};  // centre (0, 0, 10), radius 8
  for (int k = 0; k < 49; ++k) {
    const float cz = 30.0F + static_cast<float>(k);
    for (float w : {1.0F, 0.0F, 0.0F, 0.0F, 1.0F, 0.0F, 0.0F, 1.0F, -cz, 0.4375F * cz * cz}) coeffs.push_back(w);
  }
  camera50(state, coeffs, qc::BatchOptions{true, true, state.range(0) != 0, state.range(1) != 0});
}
BENCHMARK(BM_Batch50Hidden)->ArgsProduct({{1, 0}, {1, 0}});

// Every ray its own call with quadrics of its own: call i gets one of 7
// seeded scenes (seed 1 + i % 7), so neighbouring calls never share a scene
// and every call goes through the staged path.
void BM_BatchStaged50(benchmark::State& state, const char* profile_name) {
  const qc::Profile prof = *qc::find_preset(profile_name);
  const auto rays = camera(20, 20);
  std::vector<std::vector<float>> scenes;
  std::vector<qc::KernelInput> in;
  for (std::size_t i = 0; i < rays.size(); ++i) scenes.push_back(scene(50, 1 + (i % 7)));
  for (std::size_t i = 0; i < rays.size(); ++i) in.push_back(qc::KernelInput{{}, rays[i], 50, scenes[i]});
  std::vector<qc::Output> out(rays.size());
  for (auto _ : state) {
    qc::evaluate_batch(in, prof, out);
    benchmark::DoNotOptimize(out.data());
  }
  const double tests = static_cast<double>(state.iterations()) * static_cast<double>(rays.size()) * 50;
  state.counters["tests/s"] = benchmark::Counter(tests, benchmark::Counter::kIsRate);
  state.SetLabel(qc::batch_target());
}
BENCHMARK_CAPTURE(BM_BatchStaged50, intended, "intended");
BENCHMARK_CAPTURE(BM_BatchStaged50, hw_ftz, "hw-ftz");

// The paper's Table 1 (appendix, "Raw Experimental Data"), rows 1, 10, 50,
// 100, 250 and 500: seconds per quadric, per scene and per image, on the
// board (FPGA hardware) and in Python.
struct PaperRow {
  int quads;
  double fpga_quad, fpga_scene, fpga_image, py_quad, py_scene, py_image;
};
constexpr PaperRow kTable1[] = {
    {1, 0.001147, 0.001492, 0.177155, 0.000178, 0.000309, 0.059006},
    {10, 0.000107, 0.001412, 0.167881, 0.000129, 0.001421, 0.168165},
    {50, 0.000021, 0.001412, 0.171652, 0.000127, 0.006472, 0.677768},
    {100, 0.000021, 0.002445, 0.283320, 0.000127, 0.012794, 1.315872},
    {250, 0.000020, 0.005455, 0.601885, 0.000127, 0.031851, 3.239508},
    {500, 0.000020, 0.010548, 1.146608, 0.000127, 0.063397, 6.429039},
};

// One image as the paper's host makes it: every ray against each batch of
// <= 50 quadrics (one kernel call per ray and batch, here one evaluate_rays
// per batch), keeping the nearest hit over the batches.
// range(1): 1 with skipping (the default of evaluate_rays), 0 without.
void BM_Table1(benchmark::State& state) {
  const PaperRow& row = kTable1[state.range(0)];
  const qc::BatchOptions opt{true, true, state.range(1) != 0, state.range(1) != 0};
  qc::BatchStats st;
  const auto quads = static_cast<std::size_t>(row.quads);
  const auto coeffs = scene(quads, 2);
  const auto rays = camera(20, 20);
  const qc::Profile prof{};
  std::vector<qc::Output> out(rays.size());
  std::vector<float> best(rays.size());
  std::uint64_t hits = 0;
  for (auto _ : state) {
    std::fill(best.begin(), best.end(), -1.0F);
    for (std::size_t first = 0; first < quads; first += qc::layout::kMaxQuads) {
      const std::size_t n = std::min(qc::layout::kMaxQuads, quads - first);
      qc::evaluate_rays({}, static_cast<std::int32_t>(n),
                        std::span<const float>(coeffs).subspan(first * qc::layout::kCoeffsPerQuad,
                                                               n * qc::layout::kCoeffsPerQuad),
                        rays, prof, out, opt, &st);
      for (std::size_t i = 0; i < rays.size(); ++i)
        if (out[i].hit() && (best[i] < 0 || out[i].words[0] < best[i])) best[i] = out[i].words[0];
    }
    for (float b : best) hits += b >= 0;
    benchmark::DoNotOptimize(hits);
  }
  const double images = static_cast<double>(state.iterations());
  using C = benchmark::Counter;
  state.counters["s/image"] = C(images, C::kIsRate | C::kInvert);
  state.counters["s/scene"] = C(images * static_cast<double>(rays.size()), C::kIsRate | C::kInvert);
  state.counters["s/quad"] = C(images * static_cast<double>(rays.size() * quads), C::kIsRate | C::kInvert);
  state.counters["fpga_s/quad"] = row.fpga_quad;
  state.counters["fpga_s/scene"] = row.fpga_scene;
  state.counters["fpga_s/image"] = row.fpga_image;
  state.counters["py_s/quad"] = row.py_quad;
  state.counters["py_s/scene"] = row.py_scene;
  state.counters["py_s/image"] = row.py_image;
  // board per image / model per image
  state.counters["x_board"] = C(images * row.fpga_image, C::kIsRate);
  skip_counters(state, st);
  state.SetLabel(std::to_string(row.quads) + " quadrics, " + qc::batch_target() +
                 (opt.skip ? "" : ", no skipping"));
}
BENCHMARK(BM_Table1)->ArgsProduct({{0, 1, 2, 3, 4, 5}, {1, 0}})->Unit(benchmark::kMicrosecond);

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
