// fuzz/fuzz_kernel_diff.cpp - the core model against the paper's listing.
//
// Feeds: one kernel input decoded by vectors/from_bytes.hpp (raw float bit patterns,
// or the structure-aware builder: degenerate quadrics, tangent and grazing
// rays, double roots, roots on eps and on float(1000000.1), huge/tiny scales,
// subnormals, NaN/inf), up to 50 quadrics, laid out in the kernel's 514-word
// buffer (unused quadric words hold a signalling-NaN pattern).
//
// Asserts (abort on failure):
//  * core::evaluate under `intended` == quadcheck_listing_int32 (the listing
//    with `long` read as int), all 8 output words by encoding;
//  * core::evaluate under `csim-lp64` == quadcheck_listing_lp64 (the listing
//    as it is: the 8-byte read whose high word is threehalfs), all 8 words;
//  * the traced and untraced core runs give the same words (the untraced run
//    uses host NaN encodings inside the loop, claimed unobservable);
//  * the status is num_quads_negative exactly when num_quads < 0, else ok.
// The listing is compiled -O0 without sanitizers (hw/CMakeLists.txt): its
// out-of-bounds read is the behaviour under test.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_check.hpp"
#include "quadcheck/vectors/from_bytes.hpp"
#include "fuzz_mutator.hpp"
#include "listing.hpp"
#include "quadcheck/core/kernel.hpp"

namespace {

namespace qf = quadcheck::fuzz;
namespace qb = quadcheck::vectors::bytes;
namespace core = quadcheck::core;
namespace layout = quadcheck::core::layout;

constexpr const char* kTarget = "fuzz_kernel_diff";

#ifdef QUADCHECK_LIBFUZZER
// Extra feedback for libFuzzer: which branch each quadric took, which
// quadric won, and what kind of value each output word holds. An input
// reaching a new combination is kept in the corpus.
__attribute__((section("__libfuzzer_extra_counters"))) std::uint8_t g_extra[512];
void note(std::size_t k) { g_extra[k % sizeof g_extra] = 1; }
#else
void note(std::size_t) {}
#endif

std::size_t word_kind(float x) {
  const std::uint32_t u = core::bits(x);
  if (core::is_nan_bits(u)) return 0;
  if ((u & ~core::kSignBit) == core::kExpMask) return 1;
  if (core::is_subnormal_bits(u)) return 2;
  if ((u & ~core::kSignBit) == 0) return 3;
  return 4;
}

std::string words_hex(const core::Words8& w) {
  std::string s;
  char b[12];
  for (float x : w) {
    std::snprintf(b, sizeof b, " %08X", static_cast<unsigned>(core::bits(x)));
    s += b;
  }
  return s;
}

void expect_same(const char* what, const quadcheck::vectors::Vector& v, const core::Words8& listing,
                 const core::Words8& model) {
  for (std::size_t k = 0; k < layout::kOutWords; ++k)
    if (core::bits(listing[k]) != core::bits(model[k]))
      qf::fail(kTarget, std::string(what) + ": word " + std::to_string(k) + " differs\n  listing" +
                            words_hex(listing) + "\n  model  " + words_hex(model) + "\n  vector " +
                            qb::describe(v));
}

core::Words8 run_listing(void (*fn)(volatile float*, int), const core::Buffer& buf, std::int32_t n) {
  core::Buffer work = buf;  // the kernel writes words 0-7
  fn(work.data(), n);
  core::Words8 w{};
  for (std::size_t k = 0; k < layout::kOutWords; ++k) w[k] = work[k];
  return w;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  qb::Bytes in(data, size);
  const quadcheck::vectors::Vector v = qb::build_vector(in, layout::kMaxQuads);

  core::Buffer buf{};
  for (std::size_t k = 0; k < layout::kBufferWords; ++k)
    buf[k] = core::from_bits(0x7F80DEADu + static_cast<std::uint32_t>(k));
  for (std::size_t k = 0; k < layout::kOutWords; ++k) buf[k] = v.out_init[k];
  for (std::size_t k = 0; k < 3; ++k) {
    buf[layout::kRayOrigin + k] = v.ray.origin[k];
    buf[layout::kRayDirection + k] = v.ray.direction[k];
  }
  for (std::size_t x = 0; x < v.quads.size(); ++x)
    for (std::size_t k = 0; k < layout::kCoeffsPerQuad; ++k) buf[layout::quad_word(x, k)] = v.quads[x][k];

  const core::KernelInput input = v.input();
  const core::Profile intended = *core::find_preset("intended");
  const core::Profile csim = *core::find_preset("csim-lp64");

  core::Trace tr;
  const core::Output m32 = core::evaluate(input, intended, &tr);
  const core::Output m32_plain = core::evaluate(input, intended);
  const core::Output m64 = core::evaluate(input, csim);

  const core::Status want = v.num_quads < 0 ? core::Status::kCountNegative : core::Status::kOk;
  if (m32.status != want || m64.status != want)
    qf::fail(kTarget, std::string("status ") + core::status_name(m32.status) + "/" +
                          core::status_name(m64.status) + ", expected " + core::status_name(want));
  expect_same("traced vs untraced core (intended)", v, m32.words, m32_plain.words);
  expect_same("listing_int32 vs core(intended)", v, run_listing(&quadcheck_listing_int32, buf, v.num_quads),
              m32.words);
  expect_same("listing_lp64 vs core(csim-lp64)", v, run_listing(&quadcheck_listing_lp64, buf, v.num_quads),
              m64.words);

  for (std::int32_t x = 0; x < tr.evaluated; ++x)
    note(static_cast<std::size_t>(x) * core::kBranchCount + static_cast<std::size_t>(tr.quads[static_cast<std::size_t>(x)].branch));
  note(300 + static_cast<std::size_t>(tr.index + 1));
  for (std::size_t k = 0; k < layout::kOutWords; ++k) note(360 + 5 * k + word_kind(m32.words[k]));
  return 0;
}

#ifdef QUADCHECK_LIBFUZZER
// The structure-aware mutator (fuzz_mutator.hpp); no prefix before the vector.
namespace {
void no_prefix(qb::Bytes&) {}
}  // namespace
QUADCHECK_FUZZ_CUSTOM_MUTATOR(layout::kMaxQuads, no_prefix)
#endif
