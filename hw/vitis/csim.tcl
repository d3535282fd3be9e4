# Vitis HLS Tcl flow (up to 2023.1) for dma_master_test with the quadcheck test
# bench: C simulation, and optionally C synthesis, C/RTL co-simulation and IP
# export.
#
#   vitis_hls -f csim.tcl        (run by run_csim.sh, which sets the variables)
#
# Environment (absolute paths; no blanks: -argv is split on them):
#   QC_VECTORS        vector file to read                      (required)
#   QC_RESULTS        result file to write                     (required)
#   QC_BACKEND        backend name in the results              (default vitis-csim)
#   QC_COSIM_VECTORS  vectors for C/RTL co-simulation          (optional: cosim runs when set)
#   QC_COSIM_RESULTS  result file of the RTL run               (with QC_COSIM_VECTORS)
#   QC_SYNTH          1: export the IP for Vivado (ip_catalog) (optional)
#
# Commands and options: UG1399, "Vitis HLS Command Reference" (open_project,
# set_top, add_files -tb -cflags / -csimflags, open_solution -flow_target,
# set_part, create_clock, config_interface -m_axi_addr64, config_op,
# csim_design -argv, csynth_design, cosim_design -argv, export_design -format).
# NOT RUN: Vitis HLS is not installed where this was written (docs/hardware.md).
set here [file dirname [file normalize [info script]]]
set root [file normalize [file join $here .. ..]]

proc env_or {name default} {
  if {[info exists ::env($name)] && $::env($name) ne ""} { return $::env($name) }
  return $default
}
foreach v {QC_VECTORS QC_RESULTS} {
  if {[env_or $v ""] eq ""} {
    puts stderr "csim.tcl: $v is not set (use hw/vitis/run_csim.sh)"
    exit 2
  }
}
set vectors $::env(QC_VECTORS)
set results $::env(QC_RESULTS)
set backend [env_or QC_BACKEND vitis-csim]
set cosim_vectors [env_or QC_COSIM_VECTORS ""]
set cosim_results [env_or QC_COSIM_RESULTS ""]
set synth [env_or QC_SYNTH 0]

open_project -reset qc_dma_master_test
set_top dma_master_test
# The listing as the paper has it; csim compiles it unoptimised (-O0) by
# default, which is what the host builds in hw/kernel reproduce.
add_files [file join $root hw kernel dma_master_test.cpp] -csimflags "-ffp-contract=off -fno-fast-math"
# The test bench keeps to C++14 and must not contract or reassociate.
add_files -tb [file join $root hw tb tb_dma_master_test.cpp] -cflags "-std=c++14 -ffp-contract=off -fno-fast-math"
open_solution -reset sol1 -flow_target vivado
set_part {xc7z020clg400-1}
create_clock -period 10
# 64-bit m_axi addresses, pinned (the Vivado flow's default differs between
# releases): arr takes two registers, 0x10 and 0x14, num_quads 0x1C.
config_interface -m_axi_addr64=true
# No fused multiply-adds: the C model has none.
config_op fmadd -impl none

# main() returns 0 when every vector ran and the result file is complete;
# anything else fails csim_design (and this script).
csim_design -argv "--backend $backend $vectors $results"

if {$cosim_vectors ne "" || $synth eq "1"} {
  csynth_design
}
if {$cosim_vectors ne ""} {
  # The test bench runs against the RTL of the synthesised kernel.
  cosim_design -argv "--backend vitis-cosim $cosim_vectors $cosim_results"
}
if {$synth eq "1"} {
  export_design -format ip_catalog
}
exit
