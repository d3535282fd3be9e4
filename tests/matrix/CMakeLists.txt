# tests/matrix - the compiler/flags matrix (label matrix, docs/builds.md).
# Registered where QUADCHECK_MATRIX_REFERENCE is ON (the release preset): this
# build writes the reference outputs (matrix_reference), and each other build
# -- the clang preset and the `quadcheck`-only builds of scripts/matrix.sh
# build -- must give the same bytes (matrix_<build>). A missing build fails.
option(QUADCHECK_MATRIX_REFERENCE "Register the matrix tests (label matrix) with this build as the reference" OFF)
if(QUADCHECK_MATRIX_REFERENCE)
  set(QUADCHECK_MATRIX_BUILDS
      "clang=${PROJECT_SOURCE_DIR}/build/clang;gcc-O0;gcc-O2;gcc-O3-native;clang-O0;clang-O2;clang-O3-native"
      CACHE STRING "Builds compared with this one: NAME (build/matrix/NAME) or NAME=BUILD_DIR")
  set(_matrix ${PROJECT_SOURCE_DIR}/scripts/matrix.sh)
  add_test(NAME matrix_reference
           COMMAND bash ${_matrix} outputs $<TARGET_FILE:quadcheck> ${CMAKE_CURRENT_BINARY_DIR}/reference)
  set_tests_properties(matrix_reference PROPERTIES FIXTURES_SETUP matrix_ref LABELS matrix TIMEOUT 600)
  foreach(entry IN LISTS QUADCHECK_MATRIX_BUILDS)
    if(entry MATCHES "^([^=]+)=(.+)$")
      set(_name ${CMAKE_MATCH_1})
      set(_dir ${CMAKE_MATCH_2})
    else()
      set(_name ${entry})
      set(_dir ${PROJECT_SOURCE_DIR}/build/matrix/${entry})
    endif()
    add_test(NAME matrix_${_name}
             COMMAND bash ${_matrix} check ${_dir}/cli/quadcheck ${_name}
                     ${CMAKE_CURRENT_BINARY_DIR}/reference ${CMAKE_CURRENT_BINARY_DIR}/${_name})
    set_tests_properties(matrix_${_name} PROPERTIES FIXTURES_REQUIRED matrix_ref LABELS matrix TIMEOUT 1200)
  endforeach()
endif()
