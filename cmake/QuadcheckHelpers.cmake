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
  gtest_discover_tests(${T_NAME}
    PROPERTIES LABELS "${T_LABELS}"
    DISCOVERY_TIMEOUT 60)
endfunction()
