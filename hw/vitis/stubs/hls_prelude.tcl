# Prelude of the vitis_hls stand-in (hlsstub.py): the HLS Tcl commands that
# hw/vitis/csim.tcl uses, recorded, with csim_design / cosim_design run by
# compiling on the host. Arguments: SCRIPT PYTHON HLSSTUB.
lassign $argv ::stub_script ::stub_python ::stub_helper
set ::kernel ""; set ::kflags ""; set ::tb ""; set ::tbflags ""; set ::synth 0; set ::solution 0
proc stub_log {args} {
  if {![info exists ::env(HLS_STUB_LOG)]} return
  set f [open $::env(HLS_STUB_LOG) a]
  puts $f [join [linsert $args 0 tcl] "\t"]
  close $f
}
proc open_project {args} { stub_log open_project {*}$args }
proc set_top {name} { stub_log set_top $name }
proc add_files {args} {
  stub_log add_files {*}$args
  set tb 0; set cflags ""; set csimflags ""; set file ""
  for {set i 0} {$i < [llength $args]} {incr i} {
    set a [lindex $args $i]
    switch -- $a {
      -tb { set tb 1 }
      -cflags { incr i; set cflags [lindex $args $i] }
      -csimflags { incr i; set csimflags [lindex $args $i] }
      default { set file $a }
    }
  }
  if {$tb} { set ::tb $file; set ::tbflags $cflags } else { set ::kernel $file; set ::kflags "$cflags $csimflags" }
}
proc open_solution {args} { stub_log open_solution {*}$args; set ::solution 1 }
proc set_part {part} { stub_log set_part $part }
proc create_clock {args} { stub_log create_clock {*}$args }
proc config_interface {args} { stub_log config_interface {*}$args }
proc config_op {args} { stub_log config_op {*}$args }
proc argv_of {args} {
  set i [lsearch -exact $args -argv]
  if {$i < 0} { error "no -argv" }
  return [lindex $args [expr {$i + 1}]]
}
proc csim_design {args} {
  stub_log csim_design {*}$args
  if {!$::solution} { error "csim_design before open_solution" }
  exec $::stub_python $::stub_helper run csim $::kernel [string trim $::kflags] $::tb $::tbflags [argv_of {*}$args] >@ stdout 2>@ stderr
}
proc csynth_design {args} { stub_log csynth_design {*}$args; set ::synth 1 }
proc cosim_design {args} {
  stub_log cosim_design {*}$args
  if {!$::synth} { error "cosim_design before csynth_design" }
  exec $::stub_python $::stub_helper run cosim $::kernel [string trim $::kflags] $::tb $::tbflags [argv_of {*}$args] >@ stdout 2>@ stderr
}
proc export_design {args} {
  stub_log export_design {*}$args
  if {!$::synth} { error "export_design before csynth_design" }
  file mkdir qc_dma_master_test/sol1/impl/ip
  set f [open qc_dma_master_test/sol1/impl/ip/xilinx_com_hls_dma_master_test_1_0.zip w]; puts $f stub; close $f
}
set argv {}
source $::stub_script
