# quadcheck::gate - the release gate: the gate vector set, the verdict of
# `quadcheck gate` (policies, fail-closed pairing, JUnit and Markdown), and
# `quadcheck identify` (docs/gate.md).
find_package(tomlplusplus REQUIRED)
file(GLOB QUADCHECK_GATE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(quadcheck_gate STATIC ${QUADCHECK_GATE_SOURCES})
add_library(quadcheck::gate ALIAS quadcheck_gate)
target_include_directories(quadcheck_gate PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(quadcheck_gate PUBLIC quadcheck::core quadcheck::vectors quadcheck::oracle
                      PRIVATE tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json
                              quadcheck_warnings)

# The gate's mutation run (gate/mutation/mutate.py, docs/gate.md): every
# mutant of the listing built as the host test bench, run on the gate set and
# judged by `quadcheck gate`. About 26 minutes on 2 busy cores: labels
# mutation and nightly (scripts/test.sh skips nightly).
if(QUADCHECK_BUILD_TESTS)
  find_package(Python3 COMPONENTS Interpreter)
  if(Python3_Interpreter_FOUND)
    add_test(NAME gate_mutation
      COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/mutation/mutate.py
        --quadcheck $<TARGET_FILE:quadcheck> --source-dir ${PROJECT_SOURCE_DIR}
        --work ${CMAKE_CURRENT_BINARY_DIR}/mutation --cxx ${CMAKE_CXX_COMPILER} --cc gcc)
  else()
    # Fails loudly: the run needs Python 3.
    add_test(NAME gate_mutation COMMAND ${CMAKE_COMMAND} -E echo "gate_mutation needs Python 3 (not found)")
    set_tests_properties(gate_mutation PROPERTIES WILL_FAIL FALSE PASS_REGULAR_EXPRESSION "^$")
  endif()
  set_tests_properties(gate_mutation PROPERTIES LABELS "mutation;nightly" TIMEOUT 7200)
endif()
