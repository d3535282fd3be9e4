quadcheck_add_test(NAME test_campaign SOURCES test_campaign.cpp
                   LIBS quadcheck::vectors quadcheck::core quadcheck::reports nlohmann_json::nlohmann_json LABELS unit)
target_compile_definitions(test_campaign PRIVATE QUADCHECK_BIN="$<TARGET_FILE:quadcheck>")
add_dependencies(test_campaign quadcheck)
