# Warnings for quadcheck's own code (not carried to users of the targets).
add_library(quadcheck_warnings INTERFACE)
target_compile_options(quadcheck_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
  # g++ 12 at -O3 reports -Wrestrict inside libstdc++'s std::string for plain
  # `"v" + std::to_string(k)` and string::insert (GCC bug 105651).
  $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>
  $<$<BOOL:${QUADCHECK_WERROR}>:-Werror>)

# quadcheck_add_test(NAME name SOURCES ... [LIBS ...] [LABELS ...])
# One GoogleTest executable registered as one ctest test per test case.
include(GoogleTest)
function(quadcheck_add_test)
  cmake_parse_arguments(T "" "NAME" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main quadcheck_warnings)
  if(NOT T_LABELS)
    set(T_LABELS unit)
  endif()
  list(LENGTH T_LABELS n_labels)
  if(n_labels GREATER 1)
    # gtest_discover_tests (CMake 3.25) splits a property value at every
    # `;`, escaped or not, so a test would keep only its first label. With
    # more than one label, list the tests at configure time instead (from
    # the TEST(...) lines of the sources: plain TESTs only) and set the
    # labels on them directly.
    gtest_add_tests(TARGET ${T_NAME} SOURCES ${T_SOURCES} TEST_LIST T_TESTS)
    if(NOT T_TESTS)
      message(FATAL_ERROR "quadcheck_add_test(${T_NAME}): no TEST(...) found in its sources")
    endif()
    set_tests_properties(${T_TESTS} PROPERTIES LABELS "${T_LABELS}")
  else()
    gtest_discover_tests(${T_NAME}
      PROPERTIES LABELS "${T_LABELS}"
      DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

# ---- Fuzz targets (fuzz/, docs/fuzzing.md) ---------------------------------
# QUADCHECK_BUILD_FUZZ=ON means "link libFuzzer": when the compiler supports
# -fsanitize=fuzzer (clang), every target is instrumented for coverage
# (-fsanitize=fuzzer-no-link, so the libraries the fuzzers call give feedback
# too) and the fuzz targets link libFuzzer's main. Otherwise (g++, or the
# option OFF) the fuzz targets link fuzz/replay_main.cpp, which runs each file
# given on the command line once: the targets are built in every build so
# they never rot, and their seed corpora replay as tests.
# (The listing in hw/kernel adds -fno-sanitize=all after these flags, which
# also removes the coverage instrumentation there.)
# QUADCHECK_FUZZ_ENGINE (OSS-Fuzz, ClusterFuzzLite: .clusterfuzzlite/build.sh)
# names the engine's link flags, $LIB_FUZZING_ENGINE; the compile flags then
# come from the caller's CFLAGS/CXXFLAGS (which carry -fsanitize=fuzzer-no-link).
set(QUADCHECK_FUZZ_ENGINE "" CACHE STRING "Link flags of an external fuzzing engine ($LIB_FUZZING_ENGINE); empty: -fsanitize=fuzzer")
set(QUADCHECK_LIBFUZZER OFF)
set(_quadcheck_engine -fsanitize=fuzzer)
# Coverage only of our own code (fuzz/coverage.ignorelist names the library
# templates left out), for both kinds of build. The list is copied under a
# name holding its hash: ccache does not hash the list's contents, but it
# does hash the flag, so an edited list recompiles everything.
function(quadcheck_coverage_ignorelist out)
  set(_ignorelist ${PROJECT_SOURCE_DIR}/fuzz/coverage.ignorelist)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_ignorelist})
  file(SHA256 ${_ignorelist} _hash)
  string(SUBSTRING ${_hash} 0 12 _hash)
  set(_copy ${PROJECT_BINARY_DIR}/coverage-${_hash}.ignorelist)
  configure_file(${_ignorelist} ${_copy} COPYONLY)
  set(${out} -fsanitize-coverage-ignorelist=${_copy} PARENT_SCOPE)
endfunction()
if(QUADCHECK_FUZZ_ENGINE)
  set(QUADCHECK_LIBFUZZER ON)
  separate_arguments(_quadcheck_engine UNIX_COMMAND "${QUADCHECK_FUZZ_ENGINE}")
  # The engine's CFLAGS carry the coverage flags; the list applies to them.
  quadcheck_coverage_ignorelist(_ignore_flag)
  add_compile_options(${_ignore_flag})
elseif(QUADCHECK_BUILD_FUZZ)
  include(CheckCXXSourceCompiles)
  set(CMAKE_REQUIRED_FLAGS -fsanitize=fuzzer)
  set(CMAKE_REQUIRED_LINK_OPTIONS -fsanitize=fuzzer)
  check_cxx_source_compiles([=[
#include <cstddef>
#include <cstdint>
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t*, std::size_t) { return 0; }
]=] QUADCHECK_HAVE_LIBFUZZER)
  unset(CMAKE_REQUIRED_FLAGS)
  unset(CMAKE_REQUIRED_LINK_OPTIONS)
  if(QUADCHECK_HAVE_LIBFUZZER)
    set(QUADCHECK_LIBFUZZER ON)
    quadcheck_coverage_ignorelist(_ignore_flag)
    add_compile_options(-fsanitize=fuzzer-no-link ${_ignore_flag})
  else()
    message(WARNING "QUADCHECK_BUILD_FUZZ: ${CMAKE_CXX_COMPILER_ID} cannot link -fsanitize=fuzzer; "
                    "the fuzz targets link the replay driver (fuzz/replay_main.cpp) instead")
  endif()
endif()

# quadcheck_add_fuzzer(<name> <source> [LIBS ...] [CORPUS <dir>])
# Builds the executable fuzz_<name> from <source> (which defines
# LLVMFuzzerTestOneInput) with libFuzzer or the replay driver (above), and
# registers the ctest test fuzz_replay_<name> (labels `fuzz` and `unit`),
# which runs every file of the seed corpus once. CORPUS defaults to
# corpus/<name> beside the source; it must exist and hold at least one file.
# Every fuzzer is also a dependency of the target `quadcheck_fuzzers`.
function(quadcheck_add_fuzzer name source)
  cmake_parse_arguments(F "" "CORPUS" "LIBS" ${ARGN})
  if(F_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "quadcheck_add_fuzzer(${name}): unexpected arguments ${F_UNPARSED_ARGUMENTS}")
  endif()
  if(NOT F_CORPUS)
    set(F_CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  endif()
  get_filename_component(F_CORPUS "${F_CORPUS}" ABSOLUTE BASE_DIR ${CMAKE_CURRENT_SOURCE_DIR})
  if(NOT IS_DIRECTORY "${F_CORPUS}")
    message(FATAL_ERROR "quadcheck_add_fuzzer(${name}): no seed corpus at ${F_CORPUS}")
  endif()
  set(exe fuzz_${name})
  add_executable(${exe} ${source})
  target_link_libraries(${exe} PRIVATE ${F_LIBS} quadcheck_warnings)
  if(QUADCHECK_LIBFUZZER)
    if(NOT QUADCHECK_FUZZ_ENGINE)
      target_compile_options(${exe} PRIVATE -fsanitize=fuzzer)
    endif()
    target_link_options(${exe} PRIVATE ${_quadcheck_engine})
    target_compile_definitions(${exe} PRIVATE QUADCHECK_LIBFUZZER=1)
    # -runs=0: run the corpus once and stop; crashes land in the build tree.
    set(replay_args -runs=0 -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/${exe}- ${F_CORPUS})
  else()
    if(NOT TARGET quadcheck_fuzz_replay)  # compiled once, linked into every fuzzer
      add_library(quadcheck_fuzz_replay OBJECT ${PROJECT_SOURCE_DIR}/fuzz/replay_main.cpp)
      target_link_libraries(quadcheck_fuzz_replay PRIVATE quadcheck_warnings)
    endif()
    target_link_libraries(${exe} PRIVATE quadcheck_fuzz_replay)
    set(replay_args ${F_CORPUS})
  endif()
  add_test(NAME fuzz_replay_${name} COMMAND ${exe} ${replay_args})
  set_tests_properties(fuzz_replay_${name} PROPERTIES LABELS "fuzz;unit" TIMEOUT 300)
  # Findings of the nightly job (scripts/nightly.sh) kept as regression
  # inputs: fuzz/regressions/<name>/inputs/, replayed from then on.
  file(GLOB _regressions CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/fuzz/regressions/${name}/inputs/*)
  if(_regressions)
    set(_rdir ${PROJECT_SOURCE_DIR}/fuzz/regressions/${name}/inputs)
    if(QUADCHECK_LIBFUZZER)
      set(_rargs -runs=0 -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/${exe}-regression- ${_rdir})
    else()
      set(_rargs ${_rdir})
    endif()
    add_test(NAME fuzz_regressions_${name} COMMAND ${exe} ${_rargs})
    set_tests_properties(fuzz_regressions_${name} PROPERTIES LABELS "fuzz;unit" TIMEOUT 300)
  endif()
  if(NOT TARGET quadcheck_fuzzers)
    add_custom_target(quadcheck_fuzzers)
  endif()
  add_dependencies(quadcheck_fuzzers ${exe})
endfunction()
