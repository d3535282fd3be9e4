# tests/reports - the error-bound report: its tally, and `quadcheck bounds` end to end.
quadcheck_add_test(NAME test_bounds_report SOURCES test_bounds_report.cpp
                   LIBS quadcheck::reports nlohmann_json::nlohmann_json LABELS unit)
target_compile_definitions(test_bounds_report PRIVATE QUADCHECK_EXE="$<TARGET_FILE:quadcheck>")
add_dependencies(test_bounds_report quadcheck)
# One campaign (with its report) for the report tests and the browser test:
# the ctest fixture report_campaign.
set(QUADCHECK_REPORT_CAMPAIGN ${CMAKE_CURRENT_BINARY_DIR}/report-campaign)
add_test(NAME report_campaign_setup
         COMMAND $<TARGET_FILE:quadcheck> campaign --out-dir ${QUADCHECK_REPORT_CAMPAIGN})
set_tests_properties(report_campaign_setup PROPERTIES LABELS unit FIXTURES_SETUP report_campaign TIMEOUT 300)
add_executable(test_report test_report.cpp)
target_link_libraries(test_report PRIVATE quadcheck::reports quadcheck::vectors nlohmann_json::nlohmann_json
                      GTest::gtest GTest::gtest_main quadcheck_warnings)
target_compile_definitions(test_report PRIVATE QUADCHECK_EXE="$<TARGET_FILE:quadcheck>"
                           QUADCHECK_REPORT_CAMPAIGN="${QUADCHECK_REPORT_CAMPAIGN}")
add_dependencies(test_report quadcheck)
gtest_discover_tests(test_report PROPERTIES LABELS unit FIXTURES_REQUIRED report_campaign DISCOVERY_TIMEOUT 60)
# The report page in headless chromium (tests/reports/browser_test.sh): ~10 s.
add_test(NAME report_browser
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/browser_test.sh ${QUADCHECK_REPORT_CAMPAIGN}/report/index.html
                 $<IF:$<BOOL:${QUADCHECK_PLOT_PYTHON}>,${QUADCHECK_PLOT_PYTHON},python3>)
set_tests_properties(report_browser PROPERTIES LABELS "unit;browser" FIXTURES_REQUIRED report_campaign TIMEOUT 180)
