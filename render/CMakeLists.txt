# quadcheck::render - the paper's ray caster (`quadcheck render`, docs/reports.md,
# "Render"): scenes, batches of 50 quadrics, the kernel's hits (batch core)
# and the geometric truth (oracle reference (b)), Phong shading, an error
# map; the pictures through reports/plot.hpp (matplotlib).
file(GLOB QUADCHECK_RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(quadcheck_render STATIC ${QUADCHECK_RENDER_SOURCES})
add_library(quadcheck::render ALIAS quadcheck_render)
target_include_directories(quadcheck_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(quadcheck_render PUBLIC quadcheck::core quadcheck::vectors
                      PRIVATE quadcheck::core_batch quadcheck::oracle quadcheck::reports
                              nlohmann_json::nlohmann_json quadcheck_warnings)
