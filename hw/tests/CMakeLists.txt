# Tests of the hw/ flow, label "hw;unit" (under 10 s in all):
#
#  hw_tb_equals_core_lp64   the host test bench on the LP64 listing equals
#                           `quadcheck eval --backend core --profile csim-lp64`
#                           bit for bit (and in the decoded text), on generated
#                           vector files; and differs from profile lp64-odd
#  hw_tb_equals_core_int32  the same for the int32 listing and profile intended
#  hw_tb_bad_input          bad vector files and arguments: exit 2, one line
#                           FILE:LINE: message (the same FILE:LINE as
#                           `quadcheck eval` reports), no result file, an old
#                           one untouched, no temporary file left
#  hw_pynq_unittest         hw/pynq/test_run_board.py: the board driver against
#                           a fake pynq overlay, and compare.py
#  hw_run_csim_script       hw/vitis/run_csim.sh without Vitis (exit 2) and with
#                           a stand-in vitis_hls that runs the host test bench
#
# The comparison is hw/pynq/compare.py, so all but the bad-input test need
# Python 3 (3.8 or newer, the PYNQ v2.7 image's): configure fails without it
# (scripts/install-deps.sh installs python3), so no test drops out silently.
find_package(Python3 3.8 COMPONENTS Interpreter)
if(NOT Python3_Interpreter_FOUND)
  message(FATAL_ERROR "hw/tests: no Python 3 interpreter (3.8+) found; the hw tests need one "
    "(install python3: scripts/install-deps.sh), or configure with -DQUADCHECK_BUILD_TESTS=OFF")
endif()

set(_hw_work ${CMAKE_CURRENT_BINARY_DIR}/work)
set(_compare ${PROJECT_SOURCE_DIR}/hw/pynq/compare.py)

if(Python3_Interpreter_FOUND)
  foreach(pair "lp64;csim-lp64" "int32;intended")
    list(GET pair 0 v)
    list(GET pair 1 profile)
    add_test(NAME hw_tb_equals_core_${v}
      COMMAND ${CMAKE_COMMAND}
        -DQUADCHECK=$<TARGET_FILE:quadcheck>
        -DTB=$<TARGET_FILE:tb_dma_master_test_${v}>
        -DPROFILE=${profile}
        -DDIFFERENT_PROFILE=lp64-odd
        -DPYTHON=${Python3_EXECUTABLE}
        -DCOMPARE=${_compare}
        -DDIR=${_hw_work}/equivalence_${v}
        -P ${CMAKE_CURRENT_SOURCE_DIR}/equivalence.cmake)
    set_tests_properties(hw_tb_equals_core_${v} PROPERTIES LABELS "hw;unit" TIMEOUT 60)
  endforeach()

  add_test(NAME hw_pynq_unittest
    COMMAND ${Python3_EXECUTABLE} -m unittest -v test_run_board
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/hw/pynq)
  set_tests_properties(hw_pynq_unittest PROPERTIES LABELS "hw;unit" TIMEOUT 60
    ENVIRONMENT "QUADCHECK=$<TARGET_FILE:quadcheck>;QUADCHECK_TB_LP64=$<TARGET_FILE:tb_dma_master_test_lp64>;PYTHONDONTWRITEBYTECODE=1")
  find_program(QUADCHECK_BASH bash)
  if(QUADCHECK_BASH)
    add_test(NAME hw_run_csim_script
      COMMAND ${CMAKE_COMMAND}
        -DSCRIPT=${PROJECT_SOURCE_DIR}/hw/vitis/run_csim.sh
        -DTB=$<TARGET_FILE:tb_dma_master_test_lp64>
        -DQUADCHECK=$<TARGET_FILE:quadcheck>
        -DBASH=${QUADCHECK_BASH}
        -DDIR=${_hw_work}/run_csim
        -P ${CMAKE_CURRENT_SOURCE_DIR}/run_csim_script.cmake)
    set_tests_properties(hw_run_csim_script PROPERTIES LABELS "hw;unit" TIMEOUT 60)
  endif()
else()
  message(STATUS "hw/tests: no Python 3 interpreter; hw_tb_equals_core_* and hw_pynq_unittest not registered")
endif()

add_test(NAME hw_tb_bad_input
  COMMAND ${CMAKE_COMMAND}
    -DQUADCHECK=$<TARGET_FILE:quadcheck>
    -DTB=$<TARGET_FILE:tb_dma_master_test_lp64>
    -DDIR=${_hw_work}/bad_input
    -P ${CMAKE_CURRENT_SOURCE_DIR}/bad_input.cmake)
set_tests_properties(hw_tb_bad_input PROPERTIES LABELS "hw;unit" TIMEOUT 60)
