// quadcheck core: binary32 encodings. Floats are compared by encoding, never by ==.
#pragma once

#include <bit>
#include <cstdint>
#include <limits>

namespace quadcheck::core {

static_assert(std::numeric_limits<float>::is_iec559, "binary32 float required");
static_assert(sizeof(float) == sizeof(std::uint32_t));

constexpr std::uint32_t bits(float x) { return std::bit_cast<std::uint32_t>(x); }
constexpr float from_bits(std::uint32_t u) { return std::bit_cast<float>(u); }

inline constexpr std::uint32_t kSignBit = 0x8000'0000u;
inline constexpr std::uint32_t kExpMask = 0x7F80'0000u;
inline constexpr std::uint32_t kFracMask = 0x007F'FFFFu;
inline constexpr std::uint32_t kQuietBit = 0x0040'0000u;
// x86 SSE "real indefinite": the NaN an invalid operation returns.
inline constexpr std::uint32_t kX86DefaultNan = 0xFFC0'0000u;
// Xilinx Floating-Point Operator: the one NaN every operation returns.
inline constexpr std::uint32_t kCanonicalNan = 0x7FC0'0000u;

constexpr bool is_nan_bits(std::uint32_t u) { return (u & ~kSignBit) > kExpMask; }
constexpr bool is_subnormal_bits(std::uint32_t u) {
  return (u & kExpMask) == 0 && (u & kFracMask) != 0;
}
constexpr bool is_nan(float x) { return is_nan_bits(bits(x)); }
constexpr bool is_subnormal(float x) { return is_subnormal_bits(bits(x)); }
constexpr bool same_bits(float x, float y) { return bits(x) == bits(y); }

// Sign-bit flip, which is what unary minus does on every platform considered
// (an xor on x86; a wire in the FPGA), NaNs included.
constexpr float negate(float x) { return from_bits(bits(x) ^ kSignBit); }

}  // namespace quadcheck::core
