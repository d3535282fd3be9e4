# quadcheck::reports - tallies and tables the jobs print and write.
file(GLOB QUADCHECK_REPORTS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(quadcheck_reports STATIC ${QUADCHECK_REPORTS_SOURCES})
add_library(quadcheck::reports ALIAS quadcheck_reports)
target_include_directories(quadcheck_reports PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(quadcheck_reports PUBLIC quadcheck::core
                      PRIVATE nlohmann_json::nlohmann_json quadcheck_warnings)
