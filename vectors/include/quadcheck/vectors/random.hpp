// quadcheck vectors: a portable seeded random source.
//
// std::mt19937_64's output sequence is fixed by the standard, but the
// standard distributions are not (each library maps the raw numbers its own
// way). Everything here is derived from the raw 64-bit outputs by fixed
// arithmetic, so a seed gives the same values with every standard library.
#pragma once

#include <cstdint>
#include <random>

namespace quadcheck::vectors {

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : eng_(seed) {}

  std::uint64_t next_u64() { return eng_(); }
  std::uint32_t next_u32() { return static_cast<std::uint32_t>(eng_() >> 32); }

  // Uniform in [0, 1): the top 53 bits, exactly representable.
  double unit() { return static_cast<double>(eng_() >> 11) * 0x1p-53; }
  // Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * unit(); }
  // Uniform integer in [0, n), n > 0, without modulo bias (rejection).
  std::uint64_t below(std::uint64_t n) {
    const std::uint64_t limit = UINT64_MAX - UINT64_MAX % n;
    for (;;) {
      const std::uint64_t x = eng_();
      if (x < limit) return x % n;
    }
  }
  // Uniform integer in [lo, hi].
  std::int64_t between(std::int64_t lo, std::int64_t hi) {
    return lo + static_cast<std::int64_t>(below(static_cast<std::uint64_t>(hi - lo) + 1));
  }
  bool coin(double p_true = 0.5) { return unit() < p_true; }

 private:
  std::mt19937_64 eng_;
};

}  // namespace quadcheck::vectors
