# quadcheck::vectors - the one vector/result file format and the generators.
file(GLOB QUADCHECK_VECTORS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(quadcheck_vectors STATIC ${QUADCHECK_VECTORS_SOURCES})
add_library(quadcheck::vectors ALIAS quadcheck_vectors)
target_include_directories(quadcheck_vectors PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(quadcheck_vectors PUBLIC quadcheck::core
                      PRIVATE nlohmann_json::nlohmann_json glm::glm quadcheck_warnings)
# digest.cpp: SHA-256 of vector files (OpenSSL's libcrypto)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
target_link_libraries(quadcheck_vectors PRIVATE OpenSSL::Crypto)
target_compile_definitions(quadcheck_vectors PRIVATE QUADCHECK_VERSION="${PROJECT_VERSION}")
