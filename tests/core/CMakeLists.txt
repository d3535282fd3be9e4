# Unit tests of the core model (label unit). See each source's header comment.

quadcheck_add_test(NAME core_unit_tests
  SOURCES kernel_branches_test.cpp invsqrt_test.cpp profile_test.cpp float_semantics_test.cpp float_bits_test.cpp
  LIBS quadcheck::core
  LABELS unit)

# The float-semantics guard with -march=native (FMA available): it must still
# hold, because -ffp-contract=off comes from quadcheck::core. -O2 because GCC
# contracts only when optimising; without it this test would prove nothing.
quadcheck_add_test(NAME core_float_semantics_native_test
  SOURCES float_semantics_test.cpp
  LIBS quadcheck::core
  LABELS unit)
target_compile_options(core_float_semantics_native_test PRIVATE -O2 -march=native)
target_compile_definitions(core_float_semantics_native_test PRIVATE
  QUADCHECK_GUARD_SUITE=CoreFloatSemanticsNative)

# The same source WITHOUT quadcheck::core's flags: the include directory only,
# contraction forced on. The probe must detect the fused multiply-add (skipped
# when the CPU has no FMA): the guard can fail.
quadcheck_add_test(NAME core_float_semantics_fma_test
  SOURCES float_semantics_test.cpp
  LABELS unit)
target_include_directories(core_float_semantics_fma_test PRIVATE
  $<TARGET_PROPERTY:quadcheck_core,INTERFACE_INCLUDE_DIRECTORIES>)
target_compile_options(core_float_semantics_fma_test PRIVATE -O2 -march=native -ffp-contract=fast)
target_compile_definitions(core_float_semantics_fma_test PRIVATE
  QUADCHECK_GUARD_SUITE=CoreFloatSemanticsFma QUADCHECK_EXPECT_CONTRACTION=1)

# The core against the paper's listing built as Vitis C simulation builds it
# (hw/kernel). The listing libraries are built without sanitizers.
quadcheck_add_test(NAME core_listing_crosscheck_test
  SOURCES listing_crosscheck_test.cpp
  LIBS quadcheck::core quadcheck::listing_lp64 quadcheck::listing_int32
  LABELS unit)

# No allocation per call: the global operator new is counted in this
# executable alone (replacing it is allowed under ASan too: malloc/free pair up).
quadcheck_add_test(NAME core_no_allocation_test
  SOURCES no_allocation_test.cpp
  LIBS quadcheck::core
  LABELS unit)
