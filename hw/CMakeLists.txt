# hw/ - the kernel listing as the device under test on the host, and the
# scripts that drive Vitis HLS C simulation and the PYNQ board.
#
# hw/kernel builds the paper's listing (hw/kernel/dma_master_test.cpp) twice
# as host "csim" libraries, compiled the way Vitis HLS C simulation compiles
# the kernel: unoptimised (-O0), no FP contraction, no fast-math.
#
# NEVER build the listing with a sanitizer. `long i = *(long *)&y` reads 8
# bytes of a 4-byte float: AddressSanitizer reports a stack-buffer-overflow
# READ of size 8 in calcInvSqRoot (expected: it is the listing's undefined
# behaviour, the thing under test). The kernel targets therefore add
# -fno-sanitize=all even when CMAKE_CXX_FLAGS asks for sanitizers.
add_subdirectory(kernel)
add_subdirectory(tb)     # the C simulation test bench, host builds

# Tests of the flow (label hw): the host test bench against `quadcheck eval`,
# its bad-input behaviour, and the PYNQ driver against a fake overlay.
if(QUADCHECK_BUILD_TESTS)
  add_subdirectory(tests)
endif()
