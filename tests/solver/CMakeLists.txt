# The solver library (label unit; the long queries: label nightly): the symbolic path on concrete
# inputs gives the model's words; small queries of solve and equiv.
quadcheck_add_test(NAME solver_unit_tests
  SOURCES symbolic_concrete_test.cpp solve_test.cpp
  LIBS quadcheck::solver quadcheck::gate quadcheck::vectors quadcheck::core
  LABELS unit)

# Every 7th vector of the default set and the whole gate set (minutes on 2 cores): nightly.
quadcheck_add_test(NAME solver_concrete_nightly_test
  SOURCES symbolic_concrete_test.cpp
  LIBS quadcheck::solver quadcheck::gate quadcheck::vectors quadcheck::core
  LABELS nightly)
target_compile_definitions(solver_concrete_nightly_test PRIVATE QUADCHECK_SOLVER_STRIDE=7
                                                                QUADCHECK_SOLVER_GATE_STRIDE=1)

quadcheck_add_test(NAME solver_nightly_tests
  SOURCES solve_nightly_test.cpp
  LIBS quadcheck::solver quadcheck::vectors quadcheck::core
  LABELS nightly)

# `quadcheck equiv` on variants and mutants: exit codes, nothing written on a
# time-out or bad input, the mutant catalogue against mutate.py (a few seconds).
add_test(NAME solver_equiv_cli
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/equiv_cli.sh $<TARGET_FILE:quadcheck> ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/equiv-cli)
set_tests_properties(solver_equiv_cli PROPERTIES LABELS unit TIMEOUT 120)

# The mutation run's solver step (mutate.py --resolve): an equivalent mutant
# proved (label unit, seconds); a killed one separated by a new gate vector
# (label nightly, about 20 s).
add_test(NAME solver_mutation_resolve
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mutation_resolve.sh $<TARGET_FILE:quadcheck> ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/mutation-resolve)
set_tests_properties(solver_mutation_resolve PROPERTIES LABELS unit TIMEOUT 120)
add_test(NAME solver_mutation_resolve_different
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mutation_resolve.sh $<TARGET_FILE:quadcheck> ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/mutation-resolve-different different)
set_tests_properties(solver_mutation_resolve_different PROPERTIES LABELS "nightly;solver" TIMEOUT 600)
