# quadcheck::oracle - the multiprecision judge. The only module that includes
# Boost.Multiprecision (mpz_int over GMP); MPFR for 256-bit approximations.
# Public headers expose plain types only; Boost, GMP and MPFR stay PRIVATE.
file(GLOB QUADCHECK_ORACLE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(FILTER QUADCHECK_ORACLE_SOURCES EXCLUDE REGEX "/invsqrt_check\\.cpp$")
add_library(quadcheck_oracle STATIC ${QUADCHECK_ORACLE_SOURCES})
add_library(quadcheck::oracle ALIAS quadcheck_oracle)
target_include_directories(quadcheck_oracle PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# Under libFuzzer: coverage counters, but no comparison tracing. The
# integer comparisons traced here (interval ends' encodings in next_up, loop
# bounds, expansion lengths) are of computed values, never input bytes that
# libFuzzer's comparison-guided mutation could match, and the tracing calls
# were 16% of oracle_judge's time on 50-quadric inputs (docs/fuzzing.md,
# "Throughput per CPU second").
if(QUADCHECK_LIBFUZZER)
  target_compile_options(quadcheck_oracle PRIVATE -fno-sanitize-coverage=trace-cmp)
endif()
# src/stage1_simd.cpp: the filter's stage 1 on SIMD lanes (Highway, runtime
# dispatch), which includes itself once per target by the path
# "src/stage1_simd.cpp" from this directory; the targets of core_batch.
find_package(hwy 1.0 CONFIG REQUIRED)
target_include_directories(quadcheck_oracle PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/stage1_simd.cpp PROPERTIES
                            COMPILE_DEFINITIONS "HWY_DISABLED_TARGETS=(HWY_SSSE3|HWY_SSE4)")

find_path(QUADCHECK_MPFR_INCLUDE mpfr.h REQUIRED)
find_library(QUADCHECK_MPFR_LIB mpfr REQUIRED)
find_library(QUADCHECK_GMP_LIB gmp REQUIRED)
target_include_directories(quadcheck_oracle SYSTEM PRIVATE ${QUADCHECK_MPFR_INCLUDE})
target_link_libraries(quadcheck_oracle PUBLIC quadcheck::core quadcheck::vectors
                      PRIVATE hwy::hwy Boost::headers ${QUADCHECK_MPFR_LIB} ${QUADCHECK_GMP_LIB} quadcheck_warnings)

# quadcheck::oracle_invsqrt - the exhaustive inverse-sqrt check
# (invsqrt_check.hpp), a library of its own: only `quadcheck invsqrt` and its
# tests need it and its Highway SIMD kernels (hwy, runtime dispatch). The
# file includes itself once per SIMD target (Highway's foreach_target.h), by
# the path "src/invsqrt_check.cpp" from this directory.
add_library(quadcheck_oracle_invsqrt STATIC ${CMAKE_CURRENT_SOURCE_DIR}/src/invsqrt_check.cpp)
add_library(quadcheck::oracle_invsqrt ALIAS quadcheck_oracle_invsqrt)
target_include_directories(quadcheck_oracle_invsqrt PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(quadcheck_oracle_invsqrt SYSTEM PRIVATE ${QUADCHECK_MPFR_INCLUDE})
target_link_libraries(quadcheck_oracle_invsqrt PUBLIC quadcheck_oracle
                      PRIVATE hwy::hwy Boost::headers ${QUADCHECK_MPFR_LIB} ${QUADCHECK_GMP_LIB} quadcheck_warnings)
