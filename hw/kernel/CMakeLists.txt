# The paper's listing as two host "csim" builds (see hw/CMakeLists.txt).
#
#  quadcheck_listing_lp64   the file as it is, on LP64 Linux: `long` is 64 bits
#                           and calcInvSqRoot reads the float and 4 bytes beyond.
#  quadcheck_listing_int32  the same file with `long` read as `int` (the
#                           author's intended 32-bit reading), via
#                           listing_int32.cpp: `-Dlong=int` on the command line
#                           would also rewrite `long` in the system headers
#                           (size_t, long double, ...) and does not compile, so
#                           the wrapper includes those headers first, then
#                           `#define long int`, then the listing.
#
# Symbols are renamed per build with -D (dma_master_test ->
# quadcheck_listing_<v>, calcInvSqRoot -> quadcheck_listing_<v>_invsqrt) so
# both link into one test; the declarations are in listing.hpp.
#
# The listing is exempt from quadcheck_warnings (it is not our code), and is
# not linked to quadcheck::core (it needs none of it); its float flags are set
# here explicitly.
set(_listing_flags
  -O0                 # Vitis csim compiles unoptimised unless -O / csim.O is given
  -ffp-contract=off   # one rounding per operation, as the core assumes
  -fno-fast-math
  -fno-sanitize=all   # never sanitize the listing: its 8-byte read is the UB under test
  -w)                 # unknown HLS pragmas, the UB read: not ours to fix

add_library(quadcheck_listing_lp64 STATIC dma_master_test.cpp)
target_compile_definitions(quadcheck_listing_lp64 PRIVATE
  dma_master_test=quadcheck_listing_lp64
  calcInvSqRoot=quadcheck_listing_lp64_invsqrt)

add_library(quadcheck_listing_int32 STATIC listing_int32.cpp)
target_compile_definitions(quadcheck_listing_int32 PRIVATE
  dma_master_test=quadcheck_listing_int32
  calcInvSqRoot=quadcheck_listing_int32_invsqrt)

foreach(t quadcheck_listing_lp64 quadcheck_listing_int32)
  target_compile_options(${t} PRIVATE ${_listing_flags})
  target_include_directories(${t} INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
  set_target_properties(${t} PROPERTIES CXX_STANDARD 20 CXX_EXTENSIONS OFF)
endforeach()
add_library(quadcheck::listing_lp64 ALIAS quadcheck_listing_lp64)
add_library(quadcheck::listing_int32 ALIAS quadcheck_listing_int32)
