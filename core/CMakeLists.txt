# quadcheck::core - header-only bit-exact model of dma_master_test.
# Standard library only. Carries the float flags bit-exactness needs to every
# target that links it.
add_library(quadcheck_core INTERFACE)
add_library(quadcheck::core ALIAS quadcheck_core)
target_include_directories(quadcheck_core INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_compile_features(quadcheck_core INTERFACE cxx_std_20)
target_compile_options(quadcheck_core INTERFACE
  -ffp-contract=off      # no a*b+c -> fma; FLT_EVAL_METHOD is checked in guards.hpp
  -fno-fast-math)

# quadcheck::core_batch - the batch model (include/quadcheck/core/batch.hpp):
# many kernel calls at once with SIMD, word for word equal to core::evaluate.
# Compiled (not header-only) because Highway's runtime dispatch compiles
# src/batch.cpp once per target (AVX-512, AVX2, the EMU128 scalar fallback)
# and picks one for the CPU at run time. SSSE3 and SSE4 are left out (no
# machine we run on lacks AVX2 yet lacks nothing else: compile time saved).
find_package(hwy REQUIRED)
find_package(Threads REQUIRED)
add_library(quadcheck_core_batch STATIC src/batch.cpp)
add_library(quadcheck::core_batch ALIAS quadcheck_core_batch)
target_include_directories(quadcheck_core_batch PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_definitions(quadcheck_core_batch PRIVATE "HWY_DISABLED_TARGETS=(HWY_SSSE3|HWY_SSE4)")
target_link_libraries(quadcheck_core_batch PUBLIC quadcheck::core PRIVATE hwy::hwy Threads::Threads
                      quadcheck_warnings)
