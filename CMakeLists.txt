cmake_minimum_required(VERSION 3.25)
project(quadcheck VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(QUADCHECK_BUILD_TESTS "Build unit and property tests" ON)
option(QUADCHECK_BUILD_BENCH "Build Google Benchmark programs" ON)
option(QUADCHECK_BUILD_FUZZ "Link libFuzzer into the fuzz targets (clang only; otherwise they link a corpus replay driver)" OFF)
option(QUADCHECK_WERROR "Treat warnings as errors" OFF)

include(cmake/QuadcheckHelpers.cmake)

find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 2.1 REQUIRED)
find_package(glm REQUIRED)
find_package(Boost 1.74 REQUIRED)

# Before every add_subdirectory: a directory's tests (hw/tests, fuzz) are
# written out only where testing is already enabled.
if(QUADCHECK_BUILD_TESTS)
  enable_testing()
endif()

add_subdirectory(core)
add_subdirectory(vectors)
add_subdirectory(oracle)
add_subdirectory(judge)
add_subdirectory(hw)
add_subdirectory(reports)
add_subdirectory(sweep)
add_subdirectory(gate)
add_subdirectory(solver)
add_subdirectory(render)
add_subdirectory(variants)
add_subdirectory(cli)

if(QUADCHECK_BUILD_TESTS)
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
  add_subdirectory(proptests)
  add_subdirectory(fuzz)  # fuzz targets: built always, their corpora replay as tests
endif()
if(QUADCHECK_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
