# Vitis HLS C simulation of dma_master_test with the quadcheck test bench.
#
#   vitis_hls -f csim.tcl        (run by run_csim.sh, which sets the variables)
#
# Environment (absolute paths; no spaces: csim_design -argv splits on them):
#   QC_VECTORS   vector file to read           (required)
#   QC_RESULTS   result file to write           (required)
#   QC_BACKEND   backend name in the results    (default vitis-csim)
#   QC_SYNTH     1: also csynth_design and export the IP for Vivado (optional)
#
# The Tcl flow of AMD UG1399 (Vitis HLS user guide: the test bench and
# scripted C simulation). NOT RUN: Vitis HLS is not
# installed on the machine this was written on (docs/hardware.md).
set here [file dirname [file normalize [info script]]]
set root [file normalize [file join $here .. ..]]

foreach v {QC_VECTORS QC_RESULTS} {
  if {![info exists ::env($v)] || $::env($v) eq ""} {
    puts stderr "csim.tcl: $v is not set (use hw/vitis/run_csim.sh)"
    exit 2
  }
}
set vectors $::env(QC_VECTORS)
set results $::env(QC_RESULTS)
set backend vitis-csim
if {[info exists ::env(QC_BACKEND)] && $::env(QC_BACKEND) ne ""} { set backend $::env(QC_BACKEND) }

open_project -reset qc_dma_master_test
set_top dma_master_test
# The listing as the paper has it; csim compiles it unoptimised (-O0) by
# default, which is what the host builds in hw/kernel reproduce.
add_files [file join $root hw kernel dma_master_test.cpp]
# The test bench keeps to C++14 and must not contract or reassociate.
add_files -tb [file join $root hw tb tb_dma_master_test.cpp] -cflags "-std=c++14 -ffp-contract=off -fno-fast-math"
open_solution -reset sol1 -flow_target vivado
set_part {xc7z020clg400-1}
create_clock -period 10

# main() returns 0 when every vector ran and the result file is complete;
# anything else fails csim_design (and this script).
csim_design -argv "--backend $backend $vectors $results"

if {[info exists ::env(QC_SYNTH)] && $::env(QC_SYNTH) eq "1"} {
  # Rule out fused multiply-adds, which the C model does not have
  # (UG1399 config_op; whether they are inferred by default is UNCONFIRMED).
  config_op fmadd -impl none
  csynth_design
  export_design -format ip_catalog
}
exit
