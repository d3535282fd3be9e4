// quadcheck core: binary32 encodings, the one home of every float-encoding
// rule the project uses (no I/O). Floats are compared by encoding, never by ==.
//
//  * bits / from_bits / float_from_fields: bit casts.
//  * ordinal / from_ordinal / step_ulps / ulp_distance: the line of floats.
//    ONE rule for the two zeros and NaN:
//      - -0 and +0 are distinct encodings, consecutive on the ordinal line
//        (-0 = -1, +0 = 0), so step_ulps reaches both;
//      - they are the same value: ulp_distance(-0, +0) = 0, and a distance
//        across zero counts them as one point;
//      - a NaN has no ordinal: step_ulps returns it unchanged; ulp_distance
//        is 0 between two NaNs (any payloads) and kNanUlps when exactly one
//        side is NaN.
//  * is_hit: the kernel's hit rule (word 0 is not the encoding of -1.0F).
//  * same_words: word equality. A profile's NaN rule (x86 payloads or the
//    canonical NaN, core/profile.hpp) is part of the words the model writes,
//    so under every profile two words are equal exactly when their encodings
//    are: -0 differs from +0, and a NaN equals only the same NaN encoding.
//  * special_floats: the table of special values.
#pragma once

#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <string_view>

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

// A float from its fields: sign, biased exponent (0..255), fraction (23 bits).
constexpr float float_from_fields(bool negative, std::uint32_t exponent, std::uint32_t fraction) {
  return from_bits((negative ? kSignBit : 0u) | ((exponent & 0xFFu) << 23) | (fraction & kFracMask));
}

// ---- The line of floats (the rule above) ------------------------------------

// Position of a non-NaN encoding: -inf .. -0 | +0 .. +inf as consecutive
// integers, -0 = -1 and +0 = 0. (For a NaN the result is meaningless.)
constexpr std::int64_t ordinal(std::uint32_t u) {
  return (u & kSignBit) ? -static_cast<std::int64_t>(u & ~kSignBit) - 1 : static_cast<std::int64_t>(u);
}
constexpr std::uint32_t from_ordinal(std::int64_t k) {
  return k < 0 ? static_cast<std::uint32_t>(-(k + 1)) | kSignBit : static_cast<std::uint32_t>(k);
}
inline constexpr std::int64_t kOrdinalInf = 0x7F80'0000;           // ordinal(+inf)
inline constexpr std::int64_t kOrdinalNegInf = -kOrdinalInf - 1;   // ordinal(-inf)

// The float k steps away from x along the ordinal line (k > 0 up): -0 and +0
// are one step apart; saturates at +-inf; a NaN is returned as is.
constexpr float step_ulps(float x, std::int64_t k) {
  const std::uint32_t u = bits(x);
  if (is_nan_bits(u)) return x;
  std::int64_t o = ordinal(u) + k;
  if (o > kOrdinalInf) o = kOrdinalInf;
  if (o < kOrdinalNegInf) o = kOrdinalNegInf;
  return from_bits(from_ordinal(o));
}

// The distance between two values in float steps, -0 and +0 one point (so
// equal values are 0 apart); both NaN: 0; exactly one NaN: kNanUlps.
inline constexpr std::uint64_t kNanUlps = ~std::uint64_t{0};
constexpr std::uint64_t ulp_distance(float a, float b) {
  const std::uint32_t x = bits(a), y = bits(b);
  const bool nx = is_nan_bits(x), ny = is_nan_bits(y);
  if (nx || ny) return nx && ny ? 0 : kNanUlps;
  const std::int64_t d = ordinal(x) - ordinal(y);
  const std::uint64_t steps = static_cast<std::uint64_t>(d < 0 ? -d : d);
  return ((x ^ y) & kSignBit) ? steps - 1 : steps;  // across zero: the two zeros are one point
}

// ---- Words --------------------------------------------------------------------

// The kernel's hit rule: a result is a hit unless its word 0 (t) is exactly
// the encoding of -1.0F, the miss the kernel writes.
constexpr bool is_hit_t(float t) { return bits(t) != bits(-1.0F); }
template <std::size_t N>
constexpr bool is_hit(const std::array<float, N>& words) {
  static_assert(N > 0);
  return is_hit_t(words[0]);
}

// Word equality (the rule above): every word bit-identical.
constexpr bool same_words(std::span<const float> a, std::span<const float> b) {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k)
    if (bits(a[k]) != bits(b[k])) return false;
  return true;
}
template <std::size_t N>
constexpr bool same_words(const std::array<float, N>& a, const std::array<float, N>& b) {
  return same_words(std::span<const float>(a), std::span<const float>(b));
}

// ---- Special values -------------------------------------------------------------

struct SpecialFloat {
  std::uint32_t bits;
  std::string_view what;
};

namespace detail {
inline constexpr std::array<SpecialFloat, 39> kSpecialFloats{{
    // One of each class of float value (float_class_specials()).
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
    // The kernel's edges: neighbours of its constants, the inverse-sqrt magic,
    // powers of two whose squares under- or overflow.
    {0xFFBFFFFFu, "-signalling NaN, all payload bits"},
    {0x7FC0BEEFu, "quiet NaN, payload 0xBEEF"},
    {0x3A51B716u, "float(0.0008) - 1 ulp"},
    {0x3A51B718u, "float(0.0008) + 1 ulp"},
    {0x49742401u, "1000000.125 - 1 ulp"},
    {0x49742403u, "1000000.125 + 1 ulp"},
    {0x5F3759DFu, "0x5F3759DF (inverse-sqrt magic as a float)"},
    {0x1F800000u, "2^-64 (square underflows)"},
    {0x5F800000u, "2^64 (square overflows)"},
    {0x60000000u, "2^65"},
    {0x34000000u, "2^-23"},
    {0x40000000u, "2"},
    {0x3F000000u, "0.5"},
}};
inline constexpr std::size_t kFloatClassSpecials = 26;
}  // namespace detail

// Every special value: the classes of float value, then the kernel's edges.
constexpr std::span<const SpecialFloat> special_floats() { return detail::kSpecialFloats; }
// The first part: +-0, subnormals (min, 2nd, mid, max), min normal, +-1 and
// neighbours, the kernel's epsilon and cap, largest finite, +-inf, quiet and
// signalling NaNs with payloads, both signs (the default vector set's).
constexpr std::span<const SpecialFloat> float_class_specials() {
  return special_floats().first(detail::kFloatClassSpecials);
}

}  // namespace quadcheck::core
