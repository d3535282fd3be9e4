// quadcheck vectors: special float values, built from bit patterns.
#include <array>
#include <cstdint>

#include "quadcheck/core/float_bits.hpp"
#include "quadcheck/vectors/generate.hpp"

namespace quadcheck::vectors {
namespace {

constexpr std::array<SpecialFloat, 26> kSpecialFloats{{
    {0x00000000u, "+0"},
    {0x80000000u, "-0"},
    {0x00000001u, "min subnormal"},
    {0x80000001u, "-min subnormal"},
    {0x00000002u, "2nd subnormal"},
    {0x00400000u, "mid subnormal"},
    {0x007FFFFFu, "max subnormal"},
    {0x807FFFFFu, "-max subnormal"},
    {0x00800000u, "min normal"},
    {0x80800000u, "-min normal"},
    {0x3F800000u, "1"},
    {0xBF800000u, "-1"},
    {0x3F7FFFFFu, "1 - 2^-24"},
    {0x3F800001u, "1 + 2^-23"},
    {0x3A51B717u, "float(0.0008)"},
    {0x49742402u, "float(1000000.1) = 1000000.125"},
    {0x7F7FFFFFu, "max finite"},
    {0xFF7FFFFFu, "-max finite"},
    {0x7F800000u, "+inf"},
    {0xFF800000u, "-inf"},
    {0x7FC00000u, "quiet NaN"},
    {0x7FC12345u, "quiet NaN, payload"},
    {0xFFC00000u, "-quiet NaN (x86 default)"},
    {0x7FFFFFFFu, "quiet NaN, all payload bits"},
    {0x7F800001u, "signalling NaN, payload 1"},
    {0xFFA5A5A5u, "-signalling NaN, payload"},
}};

// Position on the real line: -inf .. -0 | +0 .. +inf as consecutive integers.
std::int64_t ordinal(std::uint32_t u) {
  return (u & core::kSignBit) ? -static_cast<std::int64_t>(u & ~core::kSignBit) - 1 : static_cast<std::int64_t>(u);
}
std::uint32_t from_ordinal(std::int64_t k) {
  return k < 0 ? static_cast<std::uint32_t>(-(k + 1)) | core::kSignBit : static_cast<std::uint32_t>(k);
}

}  // namespace

std::span<const SpecialFloat> special_floats() { return kSpecialFloats; }

float step_ulps(float x, std::int64_t k) {
  const std::uint32_t u = core::bits(x);
  if (core::is_nan_bits(u)) return x;
  constexpr std::int64_t kTop = 0x7F800000;          // +inf
  constexpr std::int64_t kBottom = -0x7F800000 - 1;  // -inf
  std::int64_t o = ordinal(u) + k;
  if (o > kTop) o = kTop;
  if (o < kBottom) o = kBottom;
  return core::from_bits(from_ordinal(o));
}

}  // namespace quadcheck::vectors
