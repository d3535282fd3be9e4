# tests/judge - `quadcheck judge` and `eval --backend oracle` end to end, through the binary.
quadcheck_add_test(NAME test_judge_cli
  SOURCES test_judge_cli.cpp
  LIBS quadcheck::vectors quadcheck::core nlohmann_json::nlohmann_json
  LABELS unit)
target_compile_definitions(test_judge_cli PRIVATE QUADCHECK_EXE="$<TARGET_FILE:quadcheck>")
add_dependencies(test_judge_cli quadcheck)

# The judge library in process (no files): summaries, merges, JSON.
quadcheck_add_test(NAME test_judge_lib
  SOURCES test_judge_lib.cpp
  LIBS quadcheck::judge quadcheck::vectors quadcheck::core
  LABELS unit)
