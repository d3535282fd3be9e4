# Fast inverse square root (calcInvSqRoot): hand-derived values, sampled
# properties, and the exhaustive driver against a naive loop on sub-ranges.
quadcheck_add_test(NAME test_invsqrt SOURCES test_invsqrt.cpp LIBS quadcheck::oracle_invsqrt LABELS unit tsan)
# The SIMD kernels against the scalar row passes, JSON byte for byte, on every
# target the CPU runs (AVX-512, AVX2, SSE4, ... and Highway's scalar target).
add_test(NAME invsqrt_simd_equals_scalar
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/simd_equality.sh $<TARGET_FILE:quadcheck>
                 ${CMAKE_CURRENT_BINARY_DIR}/simd_equality)
set_tests_properties(invsqrt_simd_equals_scalar PROPERTIES LABELS "unit;exhaustive" TIMEOUT 600)
