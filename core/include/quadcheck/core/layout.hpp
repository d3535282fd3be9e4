// quadcheck core: the kernel's buffer layout.
//
// The kernel `dma_master_test(volatile float *arr, int num_quads)` copies 514
// words of `arr` into a local buffer, computes, and copies words 0-7 back.
// Source: the paper's appendix listing and its section "Numerical Value
// Representation" (Figure 4).
#pragma once

#include <cstddef>
#include <cstdint>

namespace quadcheck::core::layout {

// Capacity of one call: MAX_QUAD in the listing.
inline constexpr std::size_t kMaxQuads = 50;
inline constexpr std::size_t kCoeffsPerQuad = 10;

// Output region: words 0-7, written back by the final memcpy.
inline constexpr std::size_t kOutT = 0;       // t_final, or -1 on a miss
inline constexpr std::size_t kOutPoint = 1;   // hit point x, y, z: words 1-3
inline constexpr std::size_t kOutNormal = 4;  // normal x, y, z: words 4-6
inline constexpr std::size_t kOutIndex = 7;   // index of the quadric hit, as a float
inline constexpr std::size_t kOutWords = 8;

// Ray: words 8-13.
inline constexpr std::size_t kRayOrigin = 8;      // px, py, pz
inline constexpr std::size_t kRayDirection = 11;  // dx, dy, dz
inline constexpr std::size_t kRayWords = 6;

// Quadrics: ten coefficients each from word 14.
inline constexpr std::size_t kQuadBase = 14;
inline constexpr std::size_t kBufferWords = kQuadBase + kMaxQuads * kCoeffsPerQuad;  // 514

static_assert(kOutWords == kRayOrigin);
static_assert(kRayOrigin + kRayWords == kQuadBase);
static_assert(kBufferWords == 514, "the m_axi depth in the listing");

// Coefficient names as in the listing: the quadric is
//   a x^2 + 2b xy + 2c xz + 2d x + e y^2 + 2f yz + 2g y + h z^2 + 2i z + j = 0,
// i.e. the symmetric 4x4 matrix [[a b c d] [b e f g] [c f h i] [d g i j]].
enum Coef : std::size_t { kA = 0, kB, kC, kD, kE, kF, kG, kH, kI, kJ };

// The first three rows of that matrix: the kernel's (half) gradient at a
// point p is n_r = m[r][0] p.x + m[r][1] p.y + m[r][2] p.z + m[r][3].
inline constexpr std::size_t kGradientRows[3][4] = {
    {kA, kB, kC, kD}, {kB, kE, kF, kG}, {kC, kF, kH, kI}};

// Word offset of coefficient `k` of quadric `q` in the buffer.
constexpr std::size_t quad_word(std::size_t q, std::size_t k) {
  return kQuadBase + q * kCoeffsPerQuad + k;
}

}  // namespace quadcheck::core::layout
