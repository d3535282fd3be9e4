# quadcheck::sweep - stability sweeps (`quadcheck sweep`, docs/reports.md):
# constructed vector families along one conditioning parameter, judged by the
# oracle, tallied and plotted.
file(GLOB QUADCHECK_SWEEP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(quadcheck_sweep STATIC ${QUADCHECK_SWEEP_SOURCES})
add_library(quadcheck::sweep ALIAS quadcheck_sweep)
target_include_directories(quadcheck_sweep PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(quadcheck_sweep PUBLIC quadcheck::core quadcheck::vectors quadcheck::oracle quadcheck::reports
                      PRIVATE nlohmann_json::nlohmann_json quadcheck_warnings)
