# The C simulation test bench (tb_dma_master_test.cpp), built on the host
# against the two host builds of the listing (hw/kernel):
#
#  tb_dma_master_test_lp64   the listing as Vitis csim compiles it on LP64
#                            Linux (`long` is 64 bits); backend "csim-host"
#  tb_dma_master_test_int32  the listing with `long` read as `int`, the
#                            author's intended reading; backend "csim-host-int32"
#
# The same source is what hw/vitis/csim.tcl hands to Vitis HLS (add_files -tb),
# where the kernel keeps its own name. It is self-contained C++14 (standard
# library only; no quadcheck library: hw/ is what the core is checked against),
# and is compiled here with -std=c++14 to keep it so.
#
# Flags as Vitis csim compiles: unoptimised, no contraction, no fast-math. The
# test bench itself is clean and may be sanitized (the ASan/UBSan preset's
# CMAKE_CXX_FLAGS reach it); the listing it links never is (hw/kernel adds
# -fno-sanitize=all to it), and the buffer the test bench hands the listing
# is the full 514 words the listing's memcpy reads.
set(_tb_flags -O0 -ffp-contract=off -fno-fast-math)

foreach(v lp64 int32)
  set(t tb_dma_master_test_${v})
  add_executable(${t} tb_dma_master_test.cpp)
  target_link_libraries(${t} PRIVATE quadcheck::listing_${v} quadcheck_warnings)
  target_compile_options(${t} PRIVATE ${_tb_flags})
  target_compile_definitions(${t} PRIVATE
    QC_TB_KERNEL=quadcheck_listing_${v}
    QC_TB_VERSION="${PROJECT_VERSION}")
  set_target_properties(${t} PROPERTIES CXX_STANDARD 14 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
endforeach()
target_compile_definitions(tb_dma_master_test_lp64 PRIVATE QC_TB_DEFAULT_BACKEND="csim-host")
target_compile_definitions(tb_dma_master_test_int32 PRIVATE QC_TB_DEFAULT_BACKEND="csim-host-int32")
