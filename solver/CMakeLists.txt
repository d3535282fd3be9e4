# quadcheck::solver - the model's arithmetic on SMT terms (z3's C++ API,
# theory QF_FP), goals and templates for `quadcheck solve`, equivalence of
# kernel versions for `quadcheck equiv` (docs/solver.md). Debian: libz3-dev.
# quadcheck::solver_goals - the goals and their purpose check on the model's
# replay, without z3 (the gate set checks the solver's vectors with it).
add_library(quadcheck_solver_goals STATIC src/goal.cpp)
add_library(quadcheck::solver_goals ALIAS quadcheck_solver_goals)
target_include_directories(quadcheck_solver_goals PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(quadcheck_solver_goals PUBLIC quadcheck::core quadcheck::vectors PRIVATE quadcheck_warnings)

find_path(Z3_INCLUDE_DIR z3++.h)
find_library(Z3_LIBRARY z3)
if(NOT Z3_INCLUDE_DIR OR NOT Z3_LIBRARY)
  message(FATAL_ERROR "z3 (libz3-dev) not found: run scripts/install-deps.sh")
endif()
file(GLOB QUADCHECK_SOLVER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(REMOVE_ITEM QUADCHECK_SOLVER_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/goal.cpp)
add_library(quadcheck_solver STATIC ${QUADCHECK_SOLVER_SOURCES})
add_library(quadcheck::solver ALIAS quadcheck_solver)
target_include_directories(quadcheck_solver PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(quadcheck_solver SYSTEM PUBLIC ${Z3_INCLUDE_DIR})
target_link_libraries(quadcheck_solver PUBLIC quadcheck::solver_goals quadcheck::core quadcheck::vectors
                      quadcheck::variants ${Z3_LIBRARY} PRIVATE quadcheck_warnings)
