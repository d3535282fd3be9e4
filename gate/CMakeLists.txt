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
