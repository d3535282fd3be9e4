# quadcheck::judge - the judging job as a library: the judgement record and its
# JSON line, the mergeable Summary, the in-memory and streaming file judges.
add_library(quadcheck_judge STATIC src/record.cpp src/summary.cpp src/run.cpp)
add_library(quadcheck::judge ALIAS quadcheck_judge)
target_include_directories(quadcheck_judge PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(quadcheck_judge PUBLIC quadcheck::oracle quadcheck::vectors quadcheck::core
                      nlohmann_json::nlohmann_json PRIVATE quadcheck_warnings)
