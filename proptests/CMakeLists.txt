# proptests/ - RapidCheck properties (label `property`) and the regression
# vectors their searches found (label `unit`). docs/properties.md.
find_package(rapidcheck CONFIG REQUIRED)

function(quadcheck_add_proptest name label)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE quadcheck::oracle rapidcheck_gtest rapidcheck
                        GTest::gtest GTest::gtest_main quadcheck_warnings)
  gtest_discover_tests(${name} PROPERTIES LABELS "${label}" DISCOVERY_TIMEOUT 60)
endfunction()

quadcheck_add_proptest(proptest_invariance property invariance_test.cpp)
quadcheck_add_proptest(proptest_model property model_test.cpp)
quadcheck_add_proptest(proptest_bounds property bounds_test.cpp)
quadcheck_add_proptest(proptest_regressions unit regressions_test.cpp)
quadcheck_add_proptest(proptest_batch property batch_test.cpp)
target_link_libraries(proptest_batch PRIVATE quadcheck::core_batch)
quadcheck_add_proptest(proptest_taxonomy property taxonomy_test.cpp)
