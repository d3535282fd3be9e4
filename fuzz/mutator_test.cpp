// fuzz/mutator_test.cpp - fuzz_mutator.hpp outside libFuzzer.
//  * The error-magnitude features' helpers against their plain spellings:
//    bit_bucket (the bit length, from the encoding) against std::ilogb,
//    error_ulps (the ulp from the encoding + 1) against std::nextafter, on
//    zeros, subnormals, the largest float and a sweep of encodings.
//  * The mutator's promise: every mutant and every crossover child is an
//    input that decodes to exactly the vector it was encoded from
//    (encode_raw then build_vector gives the same words; re-encoding a
//    decoded mutant gives the same bytes), within max_size; a splice is a
//    prefix of one parent and a suffix of the other.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include "fuzz_mutator.hpp"
#include "quadcheck/core/float_bits.hpp"

namespace {

namespace qf = quadcheck::fuzz;

std::size_t bit_bucket_plain(double x) {
  if (!(x >= 0)) return 33;
  if (x < 1) return 0;
  if (x >= 4294967296.0) return 33;
  return static_cast<std::size_t>(std::ilogb(x)) + 1;
}

double error_ulps_plain(float kf, double observed) {
  if (!std::isfinite(kf) || !(observed >= 0)) return -1;
  const float up = std::nextafter(std::fabs(kf), INFINITY);
  const double ulp = static_cast<double>(up) - static_cast<double>(std::fabs(kf));
  return ulp > 0 ? observed / ulp : -1;
}

// The test's stand-in for libFuzzer's byte mutation (custom_mutate calls
// it for a share of its mutations): one byte changed, the size kept.
int g_byte_mutations = 0;
extern "C" std::size_t LLVMFuzzerMutate(std::uint8_t* data, std::size_t size, std::size_t max_size) {
  ++g_byte_mutations;
  if (size == 0 || size > max_size) return size == 0 ? 0 : max_size;
  data[size / 2] ^= 0x5A;
  return size;
}

namespace qb = quadcheck::vectors::bytes;
constexpr std::size_t kMaxQuads = 50;

void skip_profile(qb::Bytes& in) { (void)in.u8(); }

std::vector<std::uint8_t> random_bytes(qf::Rng& rng, std::size_t n) {
  std::vector<std::uint8_t> b(n);
  for (auto& x : b) x = static_cast<std::uint8_t>(rng());
  return b;
}

quadcheck::vectors::Vector decode(const std::uint8_t* data, std::size_t size) {
  qb::Bytes in(data, size);
  skip_profile(in);
  return qb::build_vector(in, kMaxQuads);
}

// The words of a vector as the builder gives them: count, ray, out_init, quadrics.
std::vector<std::uint32_t> words(const quadcheck::vectors::Vector& v) {
  using quadcheck::core::bits;
  std::vector<std::uint32_t> w{static_cast<std::uint32_t>(v.num_quads)};
  for (float x : v.ray.origin) w.push_back(bits(x));
  for (float x : v.ray.direction) w.push_back(bits(x));
  for (float x : v.out_init) w.push_back(bits(x));
  for (const auto& q : v.quads)
    for (float x : q) w.push_back(bits(x));
  return w;
}

TEST(FuzzMutator, EncodeRawDecodesToTheSameVector) {
  qf::Rng rng(1);
  int structured = 0, truncated = 0;
  for (int k = 0; k < 4000; ++k) {
    auto in = random_bytes(rng, 1 + rng() % 2200);
    const auto v = decode(in.data(), in.size());
    structured += (in.size() > 1 && (in[1] & 1u)) ? 1 : 0;
    const std::size_t max_size = k % 4 == 0 ? 28 + rng() % 800 : 4096;
    std::vector<std::uint8_t> out(max_size + 8, 0xEE);
    const std::size_t n = qf::encode_raw(in.data(), 1, v, out.data(), max_size);
    if (n == 0) {
      EXPECT_LT(max_size, 1u + 3 + 24 + 32) << k;
      continue;
    }
    ASSERT_LE(n, max_size) << k;
    EXPECT_EQ(out[max_size], 0xEE) << k;  // nothing written past max_size
    EXPECT_EQ(out[0], in[0]) << k;        // the prefix kept
    const auto d = decode(out.data(), n);
    const std::size_t kept = d.num_quads > 0 ? static_cast<std::size_t>(d.num_quads) : 0;
    if (kept < v.quads.size()) {  // max_size dropped quadrics: the rest are the first ones
      ++truncated;
      auto w = v;
      w.quads.resize(kept);
      w.num_quads = static_cast<std::int32_t>(kept);
      EXPECT_EQ(words(d), words(w)) << k;
    } else {
      EXPECT_EQ(words(d), words(v)) << k;
    }
  }
  EXPECT_GT(structured, 100);
  EXPECT_GT(truncated, 100);
}

TEST(FuzzMutator, EncodeRawMayReadItsPrefixFromTheOutput) {
  qf::Rng rng(2);
  auto in = random_bytes(rng, 600);
  in[1] = 0;  // RAW
  const auto v = decode(in.data(), in.size());
  std::vector<std::uint8_t> a(4096), b(4096);
  const std::size_t na = qf::encode_raw(in.data(), 1, v, a.data(), a.size());
  std::memcpy(b.data(), in.data(), 1);
  const std::size_t nb = qf::encode_raw(b.data(), 1, v, b.data(), b.size());
  ASSERT_EQ(na, nb);
  EXPECT_TRUE(std::equal(a.begin(), a.begin() + static_cast<std::ptrdiff_t>(na), b.begin()));
}

TEST(FuzzMutator, MutantsAreCanonicalInputsWithinMaxSize) {
  qf::Rng rng(3);
  g_byte_mutations = 0;
  int structural = 0;
  for (int k = 0; k < 4000; ++k) {
    auto in = random_bytes(rng, 2 + rng() % 1500);
    const std::size_t max_size = 2100;
    in.resize(max_size);
    const std::size_t size = 2 + rng() % 1500;
    const int before = g_byte_mutations;
    const std::size_t n = qf::custom_mutate(in.data(), size, max_size, static_cast<unsigned>(rng()), kMaxQuads,
                                            skip_profile);
    ASSERT_LE(n, max_size) << k;
    if (g_byte_mutations != before) continue;  // libFuzzer's move, not ours
    ++structural;
    // Ours: a RAW encoding, so decoding and encoding again gives its bytes.
    ASSERT_GT(n, 1u) << k;
    EXPECT_EQ(in[1], 0) << k;
    const auto v = decode(in.data(), n);
    std::vector<std::uint8_t> again(max_size);
    ASSERT_EQ(qf::encode_raw(in.data(), 1, v, again.data(), max_size), n) << k;
    EXPECT_TRUE(std::equal(again.begin(), again.begin() + static_cast<std::ptrdiff_t>(n), in.begin())) << k;
    EXPECT_LE(v.quads.size(), kMaxQuads) << k;
  }
  EXPECT_GT(structural, 2000);
  EXPECT_GT(g_byte_mutations, 100);
}

// A target without a prefix (fuzz_kernel_diff): the empty prefix's
// pointer is null, and the mutants still decode (under UBSan, a null
// pointer passed to memmove aborts even with length 0).
void no_prefix(qb::Bytes&) {}
TEST(FuzzMutator, TargetsWithoutAPrefix) {
  qf::Rng rng(5);
  for (int k = 0; k < 2000; ++k) {
    auto in = random_bytes(rng, 2100);
    const std::size_t size = 1 + rng() % 1500;
    const std::size_t n =
        qf::custom_mutate(in.data(), size, in.size(), static_cast<unsigned>(rng()), kMaxQuads, no_prefix);
    ASSERT_LE(n, in.size());
    const auto b = random_bytes(rng, 1 + rng() % 900);
    std::vector<std::uint8_t> out(2100);
    ASSERT_LE(qf::custom_crossover(in.data(), n, b.data(), b.size(), out.data(), out.size(),
                                   static_cast<unsigned>(rng()), kMaxQuads, no_prefix),
              out.size());
  }
  std::vector<std::uint8_t> out(64);
  quadcheck::vectors::Vector v;
  EXPECT_EQ(qf::encode_raw(nullptr, 0, v, out.data(), out.size()), 27u);  // mode, count, flag, ray
}

TEST(FuzzMutator, CrossoverChildrenDecode) {
  qf::Rng rng(4);
  int spliced = 0, mixed = 0;
  for (int k = 0; k < 4000; ++k) {
    const auto a = random_bytes(rng, 1 + rng() % 1500), b = random_bytes(rng, 1 + rng() % 1500);
    const std::size_t max_size = 200 + rng() % 2000;
    std::vector<std::uint8_t> out(max_size + 8, 0xEE);
    const std::size_t n = qf::custom_crossover(a.data(), a.size(), b.data(), b.size(), out.data(), max_size,
                                               static_cast<unsigned>(rng()), kMaxQuads, skip_profile);
    ASSERT_LE(n, max_size) << k;
    EXPECT_EQ(out[max_size], 0xEE) << k;
    // A splice: some prefix of a, then some suffix of b (cut at max_size).
    bool is_splice = false;
    for (std::size_t p = 0; p <= std::min(n, a.size()) && !is_splice; ++p) {
      if (p > 0 && out[p - 1] != a[p - 1]) break;
      const auto rest = out.begin() + static_cast<std::ptrdiff_t>(p), end = out.begin() + static_cast<std::ptrdiff_t>(n);
      if (n - p > b.size()) continue;
      is_splice = n == max_size ? std::search(b.begin(), b.end(), rest, end) != b.end()
                                : std::equal(rest, end, b.end() - static_cast<std::ptrdiff_t>(n - p));
    }
    if (is_splice) {
      ++spliced;
      continue;
    }
    ++mixed;  // else the RAW encoding of a's ray (or b's) and quadrics of both
    ASSERT_GT(n, 1u) << k;
    EXPECT_EQ(out[0], a[0]) << k;
    EXPECT_EQ(out[1], 0) << k;
    const auto v = decode(out.data(), n);
    std::vector<std::uint8_t> again(max_size);
    ASSERT_EQ(qf::encode_raw(out.data(), 1, v, again.data(), max_size), n) << k;
  }
  EXPECT_GT(spliced, 1000);
  EXPECT_GT(mixed, 1000);
}

TEST(FuzzFeatures, BitBucketIsTheBitLength) {
  for (const double x : {-1.0, 0.0, 0.5, 0.999, 1.0, 1.5, 2.0, 3.0, 1e9, 4294967295.0, 4294967296.0, 1e300,
                         std::nan(""), static_cast<double>(INFINITY)})
    EXPECT_EQ(qf::bit_bucket(x), bit_bucket_plain(x)) << x;
  for (double x = 1; x < 5e9; x = x * 1.37 + 1) EXPECT_EQ(qf::bit_bucket(x), bit_bucket_plain(x)) << x;
}

TEST(FuzzFeatures, ErrorUlpsFromTheEncoding) {
  for (std::uint64_t b = 0; b <= 0xFFFF'FFFFu; b += 0x00F0'0F01u) {
    const float kf = quadcheck::core::from_bits(static_cast<std::uint32_t>(b));
    const double got = qf::error_ulps(kf, 0.75), want = error_ulps_plain(kf, 0.75);
    EXPECT_TRUE(got == want || (std::isnan(got) && std::isnan(want))) << std::hex << b << ": " << got << " vs " << want;
  }
  for (const float kf : {0.0F, -0.0F, 1.0F, -1.0F, 0x1p-149F, 0x1p-126F, 3.4028235e38F, -3.4028235e38F})
    EXPECT_EQ(qf::error_ulps(kf, 2.0), error_ulps_plain(kf, 2.0)) << kf;
  EXPECT_EQ(qf::error_ulps(INFINITY, 1.0), -1);
  EXPECT_EQ(qf::error_ulps(1.0F, -1.0), -1);
}

}  // namespace
