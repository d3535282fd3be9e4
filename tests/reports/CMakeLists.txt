# tests/reports - the error-bound report: its tally, and `quadcheck bounds` end to end.
quadcheck_add_test(NAME test_bounds_report SOURCES test_bounds_report.cpp
                   LIBS quadcheck::reports nlohmann_json::nlohmann_json LABELS unit)
target_compile_definitions(test_bounds_report PRIVATE QUADCHECK_EXE="$<TARGET_FILE:quadcheck>")
add_dependencies(test_bounds_report quadcheck)
