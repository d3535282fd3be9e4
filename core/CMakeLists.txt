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
