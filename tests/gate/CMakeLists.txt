# tests/gate - the gate set's coverage claims (library) and `quadcheck gate` /
# `quadcheck identify` end to end through the binary, every fail-closed case.
quadcheck_add_test(NAME test_gate_set
  SOURCES test_gate_set.cpp
  LIBS quadcheck::gate quadcheck::vectors quadcheck::core
  LABELS unit)
quadcheck_add_test(NAME test_gate_cli
  SOURCES test_gate_cli.cpp
  LIBS quadcheck::vectors quadcheck::core nlohmann_json::nlohmann_json
  LABELS unit)
target_compile_definitions(test_gate_cli PRIVATE QUADCHECK_EXE="$<TARGET_FILE:quadcheck>")
add_dependencies(test_gate_cli quadcheck)
