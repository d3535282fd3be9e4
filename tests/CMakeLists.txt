# One folder per area; each registers its executables with quadcheck_add_test.
file(GLOB QUADCHECK_TEST_AREAS LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(area IN LISTS QUADCHECK_TEST_AREAS)
  if(IS_DIRECTORY ${area} AND EXISTS ${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
