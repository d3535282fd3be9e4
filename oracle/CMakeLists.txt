# quadcheck::oracle - the multiprecision judge. The only module that includes
# Boost.Multiprecision.
file(GLOB QUADCHECK_ORACLE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(quadcheck_oracle STATIC ${QUADCHECK_ORACLE_SOURCES})
add_library(quadcheck::oracle ALIAS quadcheck_oracle)
target_include_directories(quadcheck_oracle PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(quadcheck_oracle PUBLIC quadcheck::core quadcheck::vectors
                      PRIVATE Boost::headers quadcheck_warnings)
