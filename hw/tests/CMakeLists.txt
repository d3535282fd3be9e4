# Tests of the hw/ flow, label "hw;unit" (durations: docs/hardware.md, "Tested here"):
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
#                           a fake pynq overlay whose register map comes from a
#                           fixture .hwh; fault injection (hang, busy IP, failed
#                           sync, wrong offsets, kill/SIGTERM then --resume);
#                           compare.py
#  hw_run_csim_script       hw/vitis/test_run_csim.py: run_csim.sh (Tcl and
#                           config-file flows, cosim, synth) against stand-ins
#                           for vitis_hls, vitis-run and v++ (hw/vitis/stubs):
#                           the script's plumbing, not Vitis
#
# The comparison is hw/pynq/compare.py, so all but the bad-input test need
# Python 3 (3.8 or newer, the PYNQ v2.7 image's); the Vitis stand-ins need
# tclsh and bash. Configure fails without them (scripts/install-deps.sh
# installs them), so no test drops out silently.
find_package(Python3 3.8 COMPONENTS Interpreter)
if(NOT Python3_Interpreter_FOUND)
  message(FATAL_ERROR "hw/tests: no Python 3 interpreter (3.8+) found; the hw tests need one "
    "(install python3: scripts/install-deps.sh), or configure with -DQUADCHECK_BUILD_TESTS=OFF")
endif()
find_program(QUADCHECK_BASH bash)
find_program(QUADCHECK_TCLSH tclsh)
if(NOT QUADCHECK_BASH OR NOT QUADCHECK_TCLSH)
  message(FATAL_ERROR "hw/tests: bash and tclsh are needed by hw_run_csim_script "
    "(install bash and tcl: scripts/install-deps.sh), or configure with -DQUADCHECK_BUILD_TESTS=OFF")
endif()

set(_hw_work ${CMAKE_CURRENT_BINARY_DIR}/work)
set(_compare ${PROJECT_SOURCE_DIR}/hw/pynq/compare.py)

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
set_tests_properties(hw_pynq_unittest PROPERTIES LABELS "hw;unit" TIMEOUT 120
  ENVIRONMENT "QUADCHECK=$<TARGET_FILE:quadcheck>;QUADCHECK_TB_LP64=$<TARGET_FILE:tb_dma_master_test_lp64>;PYTHONDONTWRITEBYTECODE=1")

add_test(NAME hw_run_csim_script
  COMMAND ${Python3_EXECUTABLE} -m unittest -v test_run_csim
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/hw/vitis)
set_tests_properties(hw_run_csim_script PROPERTIES LABELS "hw;unit" TIMEOUT 300
  ENVIRONMENT "QUADCHECK=$<TARGET_FILE:quadcheck>;QUADCHECK_BASH=${QUADCHECK_BASH};PYTHONDONTWRITEBYTECODE=1")

add_test(NAME hw_tb_bad_input
  COMMAND ${CMAKE_COMMAND}
    -DQUADCHECK=$<TARGET_FILE:quadcheck>
    -DTB=$<TARGET_FILE:tb_dma_master_test_lp64>
    -DDIR=${_hw_work}/bad_input
    -P ${CMAKE_CURRENT_SOURCE_DIR}/bad_input.cmake)
set_tests_properties(hw_tb_bad_input PROPERTIES LABELS "hw;unit" TIMEOUT 60)
