# quadcheck - the command. One cmd_<name>.cpp per subcommand.
file(GLOB QUADCHECK_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(quadcheck ${QUADCHECK_CLI_SOURCES})
target_link_libraries(quadcheck PRIVATE quadcheck::core quadcheck::core_batch quadcheck::vectors quadcheck::oracle quadcheck::oracle_invsqrt quadcheck::reports quadcheck::sweep quadcheck::gate quadcheck::solver quadcheck::judge quadcheck::variants quadcheck::render
                      CLI11::CLI11 nlohmann_json::nlohmann_json quadcheck_warnings)
target_compile_definitions(quadcheck PRIVATE QUADCHECK_VERSION="${PROJECT_VERSION}")
