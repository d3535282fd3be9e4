// tests/vectors/test_from_bytes.cpp - the fuzz targets' byte reader
// (vectors/from_bytes.hpp, Bytes): words are little-endian, and bytes past
// the end read as 0, whether a word is read in one step (4 bytes left) or
// byte by byte (fewer), so a regression input means the same vector under
// either path.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "quadcheck/vectors/from_bytes.hpp"

namespace {

namespace qb = quadcheck::vectors::bytes;

// The reference: one byte at a time.
std::uint32_t word_at(const std::vector<std::uint8_t>& d, std::size_t at) {
  std::uint32_t v = 0;
  for (std::size_t k = 0; k < 4; ++k) v |= static_cast<std::uint32_t>(at + k < d.size() ? d[at + k] : 0) << (8 * k);
  return v;
}

TEST(FromBytes, WordsAreLittleEndianAndZeroPastTheEnd) {
  for (std::size_t size = 0; size <= 13; ++size) {
    std::vector<std::uint8_t> d(size);
    for (std::size_t k = 0; k < size; ++k) d[k] = static_cast<std::uint8_t>(0xA1 + 37 * k);
    for (std::size_t skip = 0; skip <= 3; ++skip) {
      qb::Bytes in(d.data(), d.size());
      for (std::size_t k = 0; k < skip; ++k) EXPECT_EQ(in.u8(), k < size ? d[k] : 0);
      for (std::size_t at = skip; at < size + 8; at += 4) {
        EXPECT_EQ(in.u32(), word_at(d, at)) << "size " << size << ", word at " << at;
        EXPECT_EQ(in.left(), at + 4 <= size ? size - at - 4 : 0u);
      }
    }
  }
}

}  // namespace
