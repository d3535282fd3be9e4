// quadcheck core: the batch model, many kernel calls at once with SIMD.
//
// Every function here returns, for each kernel call, exactly the Output that
// core::evaluate returns for it: the same 8 words, bit for bit, and the same
// status, under every profile. The lanes of a SIMD vector are kernel calls
// (rays); each lane runs the listing's first loop over its quadrics in order,
// with the same float operations in the same order (IEEE add, mul, div and
// sqrt round exactly in SIMD too; -ffp-contract=off holds for this code and
// no fused multiply-add is ever called), the FTZ profile's flush of every
// operand and result, the same decisions and the same first-minimum scan
// (strict <, the first of equal t wins, 0 is no hit). The hit point and the
// normal of the winning quadric, where the profile's NaN encoding matters,
// are computed by core::evaluate itself (see batch.cpp).
//
// The SIMD code is compiled for AVX-512, AVX2 and a portable scalar fallback
// (Highway's EMU128) and chosen at run time for the CPU (Highway's
// HWY_DYNAMIC_DISPATCH); docs/core-model.md says why Highway.
//
// Scene-aware work (docs/core-model.md, "Batch core"):
//  - hoisting: when every ray of a call shares its origin (a camera image),
//    C of each quadric, which depends only on the origin, is computed once
//    for the image, by core::quadratic itself, instead of once per ray;
//  - FTZ: the SIMD code runs without flushing while the CPU's denormal and
//    underflow flags prove that no operand or result was subnormal (then
//    flushing changes nothing), else it redoes the chunk flushing every
//    operation (batch.cpp, ftz_checked);
//  - skipping: with C hoisted, a quadric is left out for a vector of rays
//    when core/skip.hpp's certified bound proves, for each of them, that the
//    kernel's float disc is negative (its `continue`: t_finals[x] = 0, which
//    the scan never takes), so no word can change; the bound is switched
//    off where it would not hold (NaN or infinite inputs, overflow). And
//    once a quadric's A, B and disc are known, its roots are not computed
//    when, for each ray of the vector, the kernel continues or
//    core/skip.hpp's cannot_beat proves that neither root is below the ray's
//    current nearest t (the scan's `<` is strict: it cannot take them).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "quadcheck/core/kernel.hpp"
#include "quadcheck/core/profile.hpp"

namespace quadcheck::core {

struct BatchOptions {
  bool hoist = true;     // compute C once per shared origin (camera images)
  bool ftz_flags = true; // FTZ: skip the flushing where the CPU's flags prove no subnormal arose
  // Leave out work a certified bound proves cannot change a word
  // (core/skip.hpp): `skip`, with hoist, quadrics a camera ray certainly
  // misses; `beat`, the roots of a quadric that no lane of a vector can win
  // with (every lane continues or cannot beat its current nearest t).
  bool skip = true;
  bool beat = true;
};

// What a batch call did, for the bench: ray-quadric tests asked for, how
// many of them ran with C hoisted, how many were skipped, and under FTZ how
// many rays (in chunks of 64) met a subnormal and ran the flushing code
// (batch.cpp, ftz_checked).
struct BatchStats {
  std::uint64_t tests = 0;
  std::uint64_t hoisted = 0;
  std::uint64_t flushed = 0;
  std::uint64_t skipped = 0;  // tests left out by the skip bound (their t_finals[x] is certainly 0)
  // Tests whose roots (a sqrt, two divisions) were not computed: every lane
  // of their vector continues (A == 0, disc < 0), has a NaN disc, or cannot
  // beat its current best (core/skip.hpp, cannot_beat).
  std::uint64_t beaten = 0;
};

// One scene, many rays: out[i] = evaluate({out_init, rays[i], num_quads,
// coeffs}, prof). out.size() must equal rays.size().
void evaluate_rays(const Words8& out_init, std::int32_t num_quads, std::span<const float> coeffs,
                   std::span<const Ray> rays, const Profile& prof, std::span<Output> out,
                   const BatchOptions& opt = {}, BatchStats* stats = nullptr);

// Any kernel calls: out[i] = evaluate(in[i], prof). Runs of consecutive calls
// that share their coefficients (same span), num_quads and out_init go
// through evaluate_rays; the others are evaluated lane by lane, each lane
// with its own quadrics. out.size() must equal in.size().
void evaluate_batch(std::span<const KernelInput> in, const Profile& prof, std::span<Output> out);

// The same on `threads` threads (>= 1), each taking a contiguous share; the
// result does not depend on the number of threads, nor on `opt` (its hoist
// and skip apply to the runs that go through evaluate_rays, beat to both
// paths). `stats`, when given, receives the counts of both paths (for the
// staged calls: tests, flushed calls and beaten tests).
void evaluate_batch(std::span<const KernelInput> in, const Profile& prof, std::span<Output> out,
                    unsigned threads, const BatchOptions& opt = {}, BatchStats* stats = nullptr);

// The SIMD target dispatch chose on this CPU ("AVX3", "AVX2", "EMU128", ...).
const char* batch_target();

// For tests: the targets compiled in and supported by this CPU, and forcing
// one of them for the calls that follow (0 restores the normal choice).
std::vector<std::int64_t> batch_targets();
const char* batch_target_name(std::int64_t target);
void force_batch_target(std::int64_t target);

}  // namespace quadcheck::core
