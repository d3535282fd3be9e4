// quadcheck core: the kernel's calcInvSqRoot.
//
//   float y = n;
//   long i = *(long *)&y;          // the read the profile decides
//   i = 0x5f3759df - (i >> 1);
//   y = *(float *)&i;
//   y = y * (threehalfs - ((n * 0.5F) * y * y));
//
// The read. Let F be the float's 32 bits and H the 32 bits beyond it.
//  - 32-bit long: i = (int32)F. i >> 1 is an arithmetic shift, so its low 32
//    bits are (F >> 1) | (F & 0x80000000). The subtraction can overflow int32
//    (undefined in C) for inputs with the sign bit set; the model computes it
//    modulo 2^32, which is what two's-complement hardware does.
//  - 64-bit long (LP64), little-endian: i = H * 2^32 + F. Bits 0-31 of i >> 1
//    are (F >> 1) | ((H & 1) << 31); the 64-bit subtraction cannot overflow,
//    and `*(float *)&i` reads bits 0-31 of the difference, which depend only
//    on bits 0-31 of the operands. So H matters through its bit 0 alone: when
//    it is 1, the estimate's sign bit flips and the result is the negative of
//    the even case (y*y and the Newton factor do not depend on y's sign).
// The model uses std::bit_cast and unsigned arithmetic: no aliasing, no
// out-of-bounds read, no signed overflow.
#pragma once

#include <cstdint>

#include "quadcheck/core/arith.hpp"
#include "quadcheck/core/float_bits.hpp"
#include "quadcheck/core/profile.hpp"

namespace quadcheck::core {

inline constexpr std::uint32_t kInvSqrtMagic = 0x5f3759dfu;

// Bits 0-31 of `(long)read(n) >> 1` for the profile's reading.
constexpr std::uint32_t invsqrt_shifted_low_word(std::uint32_t f, InvSqrtRead read,
                                                 std::uint32_t beyond) {
  const std::uint32_t top = read == InvSqrtRead::kInt32 ? (f & kSignBit) : ((beyond & 1u) << 31);
  return (f >> 1) | top;
}

// The bit trick alone: the initial estimate's encoding.
constexpr std::uint32_t invsqrt_estimate_bits(std::uint32_t f, InvSqrtRead read,
                                              std::uint32_t beyond) {
  return kInvSqrtMagic - invsqrt_shifted_low_word(f, read, beyond);
}

template <typename V>
struct BasicInvSqrtTrace {
  V estimate;  // y after the bit trick
  V result;    // after the Newton step
};
using InvSqrtTrace = BasicInvSqrtTrace<float>;

// The bit trick on a float: `y = *(float *)&i`. A symbolic arithmetic supplies
// its own overload for its value type (found by argument-dependent lookup).
inline float invsqrt_estimate(float n, InvSqrtRead read, std::uint32_t beyond) {
  return from_bits(invsqrt_estimate_bits(bits(n), read, beyond));
}

// One Newton step of calcInvSqRoot: y * (threehalfs - ((n * 0.5F) * y * y)),
// with half_n = n * 0.5F already formed.
template <typename A, typename V>
inline V newton_step(const V& half_n, const V& y) {
  const V t1 = A::mul(half_n, y);
  const V t2 = A::mul(t1, y);
  const V f = A::sub(A::constant(1.5F), t2);
  return A::mul(y, f);
}

// n * 0.5F, n as the multiplier core sees it.
template <typename A, typename V>
inline V half_of(const V& n) {
  return A::mul(A::load(n), A::constant(0.5F));
}

// calcInvSqRoot under an arithmetic policy, on the policy's values (floats for
// the model; any value type whose policy has load, constant, mul and sub).
template <typename A, typename V>
inline BasicInvSqrtTrace<V> inv_sqrt_traced(const V& n, InvSqrtRead read, std::uint32_t beyond) {
  // The bit reinterpretation is not a float operation: no flushing of n here.
  const V y0 = invsqrt_estimate(n, read, beyond);
  return {y0, newton_step<A>(half_of<A>(n), y0)};
}

template <typename A, typename V>
inline V inv_sqrt(const V& n, InvSqrtRead read, std::uint32_t beyond) {
  return inv_sqrt_traced<A>(n, read, beyond).result;
}

}  // namespace quadcheck::core
