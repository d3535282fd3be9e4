# quadcheck::solver - the model's arithmetic on SMT terms (z3's C++ API,
# theory QF_FP), goals and templates for `quadcheck solve`, profile
# equivalence for `quadcheck equiv` (docs/solver.md). Debian: libz3-dev.
find_path(Z3_INCLUDE_DIR z3++.h)
find_library(Z3_LIBRARY z3)
if(NOT Z3_INCLUDE_DIR OR NOT Z3_LIBRARY)
  message(FATAL_ERROR "z3 (libz3-dev) not found: run scripts/install-deps.sh")
endif()
file(GLOB QUADCHECK_SOLVER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(quadcheck_solver STATIC ${QUADCHECK_SOLVER_SOURCES})
add_library(quadcheck::solver ALIAS quadcheck_solver)
target_include_directories(quadcheck_solver PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(quadcheck_solver SYSTEM PUBLIC ${Z3_INCLUDE_DIR})
target_link_libraries(quadcheck_solver PUBLIC quadcheck::core quadcheck::vectors quadcheck::variants ${Z3_LIBRARY}
                      PRIVATE quadcheck_warnings)
