# quadcheck::variants - kernel variants behind the core's interface and their
# run time against error (`quadcheck variants`, docs/variants.md). The kernels
# and the operator-counting arithmetic are headers over core's templates
# (include/quadcheck/variants/variants.hpp, ops.hpp); the measurement (oracle,
# bench file, JSON, Markdown, plots) is compiled (src/table.cpp).
find_package(Threads REQUIRED)
add_library(quadcheck_variants STATIC src/table.cpp)
add_library(quadcheck::variants ALIAS quadcheck_variants)
target_include_directories(quadcheck_variants PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(quadcheck_variants PUBLIC quadcheck::core quadcheck::vectors quadcheck::oracle
                      quadcheck::reports nlohmann_json::nlohmann_json PRIVATE Threads::Threads quadcheck_warnings)
