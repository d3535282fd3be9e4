// core::evaluate allocates nothing, with or without a trace, under every
// preset profile, on a hit and on a miss.
#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <cstdlib>
#include <new>

#include "quadcheck/core.hpp"

namespace {
std::atomic<long> g_allocations{0};
}

// Counting replacements of the global allocation functions.
void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace {

namespace qc = quadcheck::core;

TEST(CoreAllocation, EvaluateAllocatesNothing) {
  // 50 unit spheres along z, x^2 + y^2 + (z - 3k)^2 - 1 = 0, and rays that hit
  // the first (along +z from z = -5) and miss all (along +y).
  std::array<float, 50 * 10> coeffs{};
  for (std::size_t k = 0; k < 50; ++k) {
    const float cz = 3.0F * static_cast<float>(k);
    const float q[10] = {1, 0, 0, 0, 1, 0, 0, 1, -cz, cz * cz - 1};
    for (std::size_t i = 0; i < 10; ++i) coeffs[k * 10 + i] = q[i];
  }
  qc::KernelInput in;
  in.num_quads = 50;
  in.coeffs = coeffs;
  const qc::Ray rays[2] = {{{0, 0, -5}, {0, 0, 1}}, {{0, 0, -5}, {0, 1, 0}}};
  static qc::Trace trace;  // big: not on the stack, and made before counting
  const long before = g_allocations.load();
  int hits = 0;
  for (const auto& preset : qc::kPresets) {
    for (const auto& r : rays) {
      in.ray = r;
      for (int rep = 0; rep < 100; ++rep) {
        hits += qc::evaluate(in, preset.profile).hit();
        hits += qc::evaluate(in, preset.profile, &trace).hit();
      }
    }
  }
  EXPECT_EQ(g_allocations.load() - before, 0);
  // The rays do what they were made to: one hits, one misses, 200 times each per preset.
  EXPECT_EQ(hits, static_cast<int>(qc::kPresets.size()) * 200);
}

// The counter works: a vector allocation is seen (so the zero above means something).
TEST(CoreAllocation, CounterSeesAnAllocation) {
  const long before = g_allocations.load();
  // volatile: clang may otherwise elide a new/delete pair ([expr.new]/10).
  std::array<float, 64>* volatile p = new std::array<float, 64>{};
  EXPECT_GT(g_allocations.load() - before, 0);
  delete p;
}

}  // namespace
