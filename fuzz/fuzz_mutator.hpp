// fuzz/fuzz_mutator.hpp - the structure-aware mutator of the vector targets
// (fuzz_kernel_diff, fuzz_oracle_judge) and the error-magnitude features.
//
// Mutation. An input is decoded with vectors/from_bytes.hpp (a prefix the target
// reads first, e.g. oracle_judge's profile byte, then one vector), one move
// is applied to the vector, and the result is encoded again in RAW mode
// (from_bytes.hpp: the words as bit patterns), so every mutant is a valid
// input that decodes to exactly the mutated vector. Moves:
//   * one float word (ray, coefficient or out_init): a few ulps up or down,
//     the sign flipped, the exponent moved, or a special value (kSpecials);
//   * one quadric scaled (all ten coefficients times 2^k or a small integer);
//   * the ray reflected (direction or one component negated, origin
//     mirrored) or rotated (a quarter turn about an axis: exact, or a small
//     rotation rounded to float);
//   * two quadrics swapped, one duplicated, one removed;
//   * the prefix (profile) bytes changed, or libFuzzer's own byte mutation
//     (LLVMFuzzerMutate): one time in ten on RAW inputs, two in three on
//     STRUCTURED ones (bytes keep their recipes, the re-encoding loses them).
// Crossover: half the time a byte splice, else the ray of one parent with
// the quadrics of both interleaved.
//
// Features (error_features): libFuzzer extra counters for the size of an
// error, so an input that makes an error larger is kept even when it takes
// no new branch: bits of error per field (log2 of the error in ulps of the
// kernel's float), the error/bound ratio in power-of-two buckets, and the
// ulp distance of each decided quantity to its threshold (A to 0, disc to
// 0, t1 and t0 to the epsilon, the candidate to the initial t_final).
#pragma once

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "quadcheck/core/float_bits.hpp"
#include "quadcheck/vectors/from_bytes.hpp"

extern "C" std::size_t LLVMFuzzerMutate(std::uint8_t* data, std::size_t size, std::size_t max_size);

namespace quadcheck::fuzz {

using vectors::bytes::Bytes;
using vectors::bytes::build_vector;
using vectors::bytes::pow2;
using vectors::bytes::special;

// The encoding of `v` in RAW mode after `prefix`, written to `out` (which
// may hold `prefix` itself); quadrics beyond what fits in max_size are
// dropped. Returns the size written (0 if not even the ray fits).
inline std::size_t encode_raw(const std::uint8_t* prefix, std::size_t prefix_len, const vectors::Vector& v,
                              std::uint8_t* out, std::size_t max_size) {
  const bool with_out = std::any_of(v.out_init.begin(), v.out_init.end(), [](float x) { return core::bits(x) != 0; });
  const std::size_t head = prefix_len + 3 + 24 + (with_out ? 32 : 0);
  if (head > max_size) return 0;
  std::size_t n = v.num_quads > 0 ? static_cast<std::size_t>(v.num_quads) : 0;
  n = std::min({n, v.quads.size(), (max_size - head) / 40});
  if (prefix_len != 0 && out != prefix) std::memmove(out, prefix, prefix_len);  // (an empty prefix may be null)
  std::uint8_t* o = out + prefix_len;
  *o++ = 0;  // RAW mode
  *o++ = v.num_quads < 0 ? static_cast<std::uint8_t>(std::min(0xF7 - v.num_quads, 0xFF)) : static_cast<std::uint8_t>(n);
  *o++ = with_out ? 1 : 0;
  auto word = [&o](float x) {
    const std::uint32_t u = core::bits(x);
    for (unsigned k = 0; k < 4; ++k) *o++ = static_cast<std::uint8_t>(u >> (8 * k));
  };
  for (float x : v.ray.origin) word(x);
  for (float x : v.ray.direction) word(x);
  if (with_out)
    for (float x : v.out_init) word(x);
  for (std::size_t q = 0; q < n; ++q)
    for (float x : v.quads[q]) word(x);
  return static_cast<std::size_t>(o - out);
}

// The moves' random numbers: SplitMix64 (Steele, Lea and Flood, "Fast
// splittable pseudorandom number generators", OOPSLA 2014), seeded with
// libFuzzer's per-call seed. One mutator is made per mutation, and seeding
// a std::mt19937 (624 words, then a whole-state twist on the first draw)
// had cost more than the moves themselves (docs/fuzzing.md, "Throughput per
// CPU second").
// SplitMix64's finaliser: every output bit depends on every input bit (also
// the targets' input hashes end with it).
inline std::uint64_t mix64(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58'476D'1CE4'E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D0'49BB'1331'11EBULL;
  return z ^ (z >> 31);
}
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : s_(seed) {}
  std::uint64_t operator()() { return mix64(s_ += 0x9E37'79B9'7F4A'7C15ULL); }

 private:
  std::uint64_t s_;
};

// One mutated vector: the moves of the header comment.
class Mutator {
 public:
  Mutator(unsigned seed, std::size_t max_quads) : rng_(seed), max_quads_(max_quads) {}

  void mutate(vectors::Vector& v) {
    std::size_t n = v.num_quads > 0 ? static_cast<std::size_t>(v.num_quads) : 0;
    switch (pick(9)) {
      case 0: case 1: case 2: edit_word(v); break;
      case 3:
        if (n) scale_quad(v.quads[pick(n)]);
        else edit_word(v);
        break;
      case 4: reflect(v.ray); break;
      case 5: rotate(v.ray); break;
      case 6:
        if (n >= 2) std::swap(v.quads[pick(n)], v.quads[pick(n)]);
        else edit_word(v);
        break;
      case 7:
        if (n && n < max_quads_) {
          v.quads.insert(v.quads.begin() + static_cast<std::ptrdiff_t>(pick(n + 1)), v.quads[pick(n)]);
          v.num_quads = static_cast<std::int32_t>(n + 1);
        } else if (n) {
          v.quads.erase(v.quads.begin() + static_cast<std::ptrdiff_t>(pick(n)));
          v.num_quads = static_cast<std::int32_t>(n - 1);
        }
        break;
      default:
        if (n) {
          v.quads.erase(v.quads.begin() + static_cast<std::ptrdiff_t>(pick(n)));
          v.num_quads = static_cast<std::int32_t>(n - 1);
        } else {
          edit_word(v);
        }
        break;
    }
  }

  std::size_t pick(std::size_t n) { return n ? static_cast<std::size_t>(rng_() % n) : 0; }
  Rng& rng() { return rng_; }

 private:
  float edit(float x) {
    switch (pick(5)) {
      case 0: {
        const int k = static_cast<int>(pick(8)) + 1;
        return core::step_ulps(x, pick(2) ? k : -k);
      }
      case 1: {
        const int k = 1 << pick(20);
        return core::step_ulps(x, pick(2) ? k : -k);
      }
      case 2: return core::from_bits(core::bits(x) ^ core::kSignBit);
      case 3: {  // the exponent field moved by a small step (wraps into specials and subnormals)
        const std::uint32_t u = core::bits(x);
        const std::uint32_t e = ((u >> 23) & 0xFFu) + static_cast<std::uint32_t>(pick(2) ? 1 + pick(8) : 256 - 1 - pick(8));
        return core::from_bits((u & ~(0xFFu << 23)) | ((e & 0xFFu) << 23));
      }
      default: return special(static_cast<std::uint8_t>(pick(256)));
    }
  }

  void edit_word(vectors::Vector& v) {
    const std::size_t n = v.num_quads > 0 ? std::min(static_cast<std::size_t>(v.num_quads), v.quads.size()) : 0;
    const std::size_t words = 6 + 10 * n + (pick(16) == 0 ? 8 : 0);
    std::size_t k = pick(words);
    if (k < 3) { v.ray.origin[k] = edit(v.ray.origin[k]); return; }
    if (k < 6) { v.ray.direction[k - 3] = edit(v.ray.direction[k - 3]); return; }
    k -= 6;
    if (k < 10 * n) { v.quads[k / 10][k % 10] = edit(v.quads[k / 10][k % 10]); return; }
    k -= 10 * n;
    v.out_init[k % v.out_init.size()] = edit(v.out_init[k % v.out_init.size()]);
  }

  void scale_quad(vectors::Coeffs& q) {
    const float s = pick(2) ? pow2(static_cast<int>(pick(61)) - 30) : static_cast<float>(static_cast<int>(pick(7)) - 3);
    for (float& x : q) x = x * s;
  }

  void reflect(core::Ray& r) {
    switch (pick(3)) {
      case 0: for (float& d : r.direction) d = -d; break;
      case 1: { const std::size_t k = pick(3); r.direction[k] = -r.direction[k]; r.origin[k] = -r.origin[k]; break; }
      default: { const std::size_t k = pick(3); r.direction[k] = -r.direction[k]; break; }
    }
  }

  void rotate(core::Ray& r) {
    const std::size_t a = pick(3), b = (a + 1 + pick(2)) % 3;
    if (pick(2)) {  // a quarter turn in the (a, b) plane: exact
      for (auto* p : {&r.direction, &r.origin}) {
        const float x = (*p)[a];
        (*p)[a] = -(*p)[b];
        (*p)[b] = x;
      }
      return;
    }
    const double th = std::ldexp(static_cast<double>(pick(2000)) - 1000.0, -static_cast<int>(pick(30)) - 8);
    const double c = std::cos(th), s = std::sin(th);
    const double x = r.direction[a], y = r.direction[b];
    r.direction[a] = static_cast<float>(c * x - s * y);
    r.direction[b] = static_cast<float>(s * x + c * y);
  }

  Rng rng_;
  std::size_t max_quads_;
};

// The decoded prefix length: bytes a target's `read_prefix` consumed before
// the vector (an input shorter than that is padded with zeros).
template <typename ReadPrefix>
std::size_t prefix_length(const std::uint8_t* data, std::size_t size, ReadPrefix read_prefix) {
  Bytes in(data, size);
  read_prefix(in);
  return size - in.left();
}

// A byte splice: a prefix of one parent and a suffix of the other (half of
// the custom crossovers, and all of them with QUADCHECK_FUZZ_NO_MUTATOR=1).
inline std::size_t splice(const std::uint8_t* d1, std::size_t s1, const std::uint8_t* d2, std::size_t s2,
                          std::uint8_t* out, std::size_t max_size, Rng& rng) {
  const std::size_t a = s1 ? static_cast<std::size_t>(rng() % (s1 + 1)) : 0;
  const std::size_t b = s2 ? static_cast<std::size_t>(rng() % (s2 + 1)) : 0;
  const std::size_t na = std::min(a, max_size), nb = std::min(s2 - b, max_size - na);
  if (na != 0) std::memmove(out, d1, na);
  if (nb != 0) std::memmove(out + na, d2 + b, nb);
  return na + nb;
}
inline std::size_t splice(const std::uint8_t* d1, std::size_t s1, const std::uint8_t* d2, std::size_t s2,
                          std::uint8_t* out, std::size_t max_size, unsigned seed) {
  Rng rng(seed);
  return splice(d1, s1, d2, s2, out, max_size, rng);
}

// LLVMFuzzerCustomMutator for a target whose input is `prefix, vector`.
template <typename ReadPrefix>
std::size_t custom_mutate(std::uint8_t* data, std::size_t size, std::size_t max_size, unsigned seed,
                          std::size_t max_quads, ReadPrefix read_prefix) {
  Mutator m(seed, max_quads);
  const std::size_t plen = prefix_length(data, size, read_prefix);
  // A STRUCTURED input (vectors/from_bytes.hpp) is mostly mutated as bytes, which
  // keeps its recipes (the raw re-encoding would lose them); a RAW one now and then.
  const bool structured = plen < size && (data[plen] & 1u) != 0;
  if (m.pick(structured ? 3 : 10) < (structured ? 2u : 1u)) return LLVMFuzzerMutate(data, size, max_size);
  std::vector<std::uint8_t> pre(data, data + plen);
  Bytes in(data, size);
  read_prefix(in);
  vectors::Vector v = build_vector(in, max_quads);
  if (!pre.empty() && m.pick(16) == 0) pre[m.pick(pre.size())] = static_cast<std::uint8_t>(m.pick(256));
  const int moves = 1 + static_cast<int>(m.pick(3));
  for (int k = 0; k < moves; ++k) m.mutate(v);
  const std::size_t n = encode_raw(pre.data(), pre.size(), v, data, max_size);
  return n ? n : LLVMFuzzerMutate(data, size, max_size);
}

// LLVMFuzzerCustomCrossOver: the first parent's prefix and ray, the
// quadrics of both parents interleaved.
template <typename ReadPrefix>
std::size_t custom_crossover(const std::uint8_t* d1, std::size_t s1, const std::uint8_t* d2, std::size_t s2,
                             std::uint8_t* out, std::size_t max_size, unsigned seed, std::size_t max_quads,
                             ReadPrefix read_prefix) {
  Mutator m(seed, max_quads);
  if (m.pick(2) == 0) return splice(d1, s1, d2, s2, out, max_size, m.rng());  // keeps STRUCTURED recipes
  std::vector<std::uint8_t> pre(d1, d1 + prefix_length(d1, s1, read_prefix));
  Bytes a(d1, s1), b(d2, s2);
  read_prefix(a);
  read_prefix(b);
  vectors::Vector va = build_vector(a, max_quads);
  const vectors::Vector vb = build_vector(b, max_quads);
  std::vector<vectors::Coeffs> qs;
  const std::size_t na = va.num_quads > 0 ? static_cast<std::size_t>(va.num_quads) : 0;
  const std::size_t nb = vb.num_quads > 0 ? static_cast<std::size_t>(vb.num_quads) : 0;
  for (std::size_t k = 0; k < std::max(na, nb) && qs.size() < max_quads; ++k) {
    if (k < na && m.pick(2)) qs.push_back(va.quads[k]);
    if (k < nb && qs.size() < max_quads && m.pick(2)) qs.push_back(vb.quads[k]);
  }
  if (m.pick(4) == 0) va.ray = vb.ray;
  va.quads = qs;
  va.num_quads = static_cast<std::int32_t>(qs.size());
  return encode_raw(pre.data(), pre.size(), va, out, max_size);
}

inline bool mutator_off() {
  static const bool off = [] {
    const char* e = std::getenv("QUADCHECK_FUZZ_NO_MUTATOR");
    return e && *e && *e != '0';
  }();
  return off;
}

// Defines LLVMFuzzerCustomMutator and LLVMFuzzerCustomCrossOver for a target
// whose input is read_prefix's bytes and then one vector of at most MAXQ quadrics.
#define QUADCHECK_FUZZ_CUSTOM_MUTATOR(MAXQ, READ_PREFIX)                                                     \
  extern "C" std::size_t LLVMFuzzerCustomMutator(std::uint8_t* data, std::size_t size, std::size_t max_size,  \
                                                 unsigned seed) {                                            \
    if (::quadcheck::fuzz::mutator_off()) return LLVMFuzzerMutate(data, size, max_size);                      \
    return ::quadcheck::fuzz::custom_mutate(data, size, max_size, seed, (MAXQ), READ_PREFIX);                \
  }                                                                                                          \
  extern "C" std::size_t LLVMFuzzerCustomCrossOver(const std::uint8_t* d1, std::size_t s1,                    \
                                                   const std::uint8_t* d2, std::size_t s2, std::uint8_t* out, \
                                                   std::size_t max_size, unsigned seed) {                    \
    if (::quadcheck::fuzz::mutator_off()) return ::quadcheck::fuzz::splice(d1, s1, d2, s2, out, max_size, seed); \
    return ::quadcheck::fuzz::custom_crossover(d1, s1, d2, s2, out, max_size, seed, (MAXQ), READ_PREFIX);    \
  }

// ---- Error-magnitude features ------------------------------------------------

// Bucket 0..33 of a non-negative count: its bit length (0 for 0), 33 for NaN/huge.
// (x in [1, 2^32) is a normal double: its bit length is its exponent + 1,
// read from the encoding; the targets call this per field of every quadric.)
inline std::size_t bit_bucket(double x) {
  if (!(x >= 0)) return 33;
  if (x < 1) return 0;
  if (x >= 4294967296.0) return 33;
  return static_cast<std::size_t>((std::bit_cast<std::uint64_t>(x) >> 52) - 1023) + 1;
}

// The error in ulps of the kernel's float kf: observed / ulp(kf), the ulp
// being the step from |kf| to the next float up (its encoding + 1).
inline double error_ulps(float kf, double observed) {
  if (!std::isfinite(kf) || !(observed >= 0)) return -1;
  const std::uint32_t mag = std::bit_cast<std::uint32_t>(kf) & 0x7FFF'FFFFu;
  const double ulp = static_cast<double>(std::bit_cast<float>(mag + 1)) - static_cast<double>(std::bit_cast<float>(mag));
  return ulp > 0 ? observed / ulp : -1;
}

// Bucket 0..15 of an error/bound ratio r in [0, 1]: 0 for 0, else
// 15 - min(14, floor(-log2 r)) (15: r > 1/2), so larger ratios score higher.
inline std::size_t ratio_bucket(double r) {
  if (!(r > 0)) return 0;
  if (r >= 1) return 15;
  const int e = -std::ilogb(r) - 1;  // r in [2^-(e+1), 2^-e)
  return static_cast<std::size_t>(15 - std::min(14, e));
}

}  // namespace quadcheck::fuzz
