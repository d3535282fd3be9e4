#!/usr/bin/env bash
# Vitis HLS C simulation, C/RTL co-simulation and IP export of dma_master_test
# on quadcheck vector files (docs/hardware.md, "Runbook").
#
#   hw/vitis/run_csim.sh VECTORS.jsonl RESULTS.jsonl [--flow auto|tcl|cfg] [--work DIR]
#       [--backend NAME] [--expect FILE] [--cosim N] [--cosim-out FILE]
#       [--profile P] [--quadcheck EXE] [--synth] [--config-only]
#
# C simulation builds the paper's listing (hw/kernel/dma_master_test.cpp) and
# the test bench (hw/tb/tb_dma_master_test.cpp), and runs the test bench on
# VECTORS, writing RESULTS (backend vitis-csim). Two flows (UG1399):
#   tcl  `vitis_hls -f hw/vitis/csim.tcl` (Vitis HLS up to 2023.1), run in DIR
#        with the paths in QC_* environment variables;
#   cfg  the config-file flow of 2023.2 on: DIR/hls_config.cfg is written with
#        this checkout's absolute paths, then
#          vitis-run --mode hls --csim    --config CFG --work_dir DIR/dma_master_test
#          v++ -c --mode hls              --config CFG --work_dir DIR/dma_master_test   (synthesis)
#          vitis-run --mode hls --cosim   --config CFG --work_dir DIR/dma_master_test
#          vitis-run --mode hls --package --config CFG --work_dir DIR/dma_master_test
# --flow auto (the default) takes cfg when vitis-run and v++ are on PATH, else
# tcl when vitis_hls is.
# Both flows pin: the part xc7z020clg400-1, a 10 ns clock, 64-bit m_axi
# addresses (the register map hw/pynq/run_board.py expects), no fused
# multiply-adds, and the test bench's flags -std=c++14 -ffp-contract=off
# -fno-fast-math (the kernel gets -ffp-contract=off -fno-fast-math in csim).
#
# --expect FILE   compare RESULTS bit for bit with FILE (hw/pynq/compare.py),
#                 e.g. `quadcheck eval --backend core --profile csim-lp64`.
# --cosim N       also synthesise and co-simulate the first N vectors of VECTORS
#                 (DIR/cosim-vectors.jsonl): the RTL run writes --cosim-out
#                 (default RESULTS with .cosim.jsonl, backend vitis-cosim),
#                 which is compared bit for bit with the csim results of the same
#                 vectors and judged (`quadcheck judge --profile P`, default
#                 csim-lp64; judgement in DIR/cosim-judge.jsonl).
# --synth         also synthesise and export the IP for Vivado (ip_catalog).
# --config-only   (cfg flow) write DIR/hls_config.cfg, print its path, run nothing.
#
# Exit status: 0 ran and every comparison matched; 1 a tool failed, a result
# file is missing, or a comparison found differences (printed); 2 bad
# arguments, a missing input, no Vitis tool on PATH, no quadcheck for --cosim.
set -u
prog=run_csim.sh
die() { echo "$prog: $*" >&2; exit 2; }
fail() { echo "$prog: $*" >&2; exit 1; }
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
usage() {
  echo "usage: run_csim.sh VECTORS RESULTS [--flow auto|tcl|cfg] [--work DIR] [--backend NAME] [--expect FILE]" \
       "[--cosim N] [--cosim-out FILE] [--profile P] [--quadcheck EXE] [--synth] [--config-only]" >&2
  exit 2
}
flow=auto; work="$root/build/vitis"; backend=vitis-csim; expect=""; synth=0; cosim=0; cosim_out=""
profile=csim-lp64; quadcheck=""; config_only=0; pos=()
while [ $# -gt 0 ]; do
  case "$1" in
    --flow) [ $# -ge 2 ] || usage; flow=$2; shift 2 ;;
    --work) [ $# -ge 2 ] || usage; work=$2; shift 2 ;;
    --backend) [ $# -ge 2 ] || usage; backend=$2; shift 2 ;;
    --expect) [ $# -ge 2 ] || usage; expect=$2; shift 2 ;;
    --cosim) [ $# -ge 2 ] || usage; cosim=$2; shift 2 ;;
    --cosim-out) [ $# -ge 2 ] || usage; cosim_out=$2; shift 2 ;;
    --profile) [ $# -ge 2 ] || usage; profile=$2; shift 2 ;;
    --quadcheck) [ $# -ge 2 ] || usage; quadcheck=$2; shift 2 ;;
    --synth) synth=1; shift ;;
    --config-only) config_only=1; shift ;;
    -h|--help) sed -n '2,/^set -u/p' "$0" | sed '$d; s/^# \{0,1\}//'; exit 0 ;;
    -*) echo "$prog: unknown option $1" >&2; usage ;;
    *) pos+=("$1"); shift ;;
  esac
done
[ ${#pos[@]} -eq 2 ] || usage
case "$cosim" in ''|*[!0-9]*) die "--cosim needs a positive number of vectors, got '$cosim'" ;; esac
case "$flow" in
  auto)
    if command -v vitis-run >/dev/null 2>&1 && command -v v++ >/dev/null 2>&1; then flow=cfg
    elif command -v vitis_hls >/dev/null 2>&1; then flow=tcl
    elif [ "$config_only" = 1 ]; then flow=cfg
    else die "neither vitis-run and v++ (2023.2 on) nor vitis_hls (up to 2023.1) is on PATH (source Vitis's settings64.sh first); nothing was run"
    fi ;;
  tcl) [ "$config_only" = 0 ] || die "--config-only is for the cfg flow"
       command -v vitis_hls >/dev/null 2>&1 || die "--flow tcl: vitis_hls is not on PATH; nothing was run" ;;
  cfg) [ "$config_only" = 1 ] || { command -v vitis-run >/dev/null 2>&1 && command -v v++ >/dev/null 2>&1; } ||
         die "--flow cfg: vitis-run and v++ must be on PATH; nothing was run" ;;
  *) die "--flow must be auto, tcl or cfg, got '$flow'" ;;
esac

vectors=$(realpath -m "${pos[0]}"); results=$(realpath -m "${pos[1]}"); work=$(realpath -m "$work")
[ -f "$vectors" ] || die "$vectors:0: cannot open: No such file or directory"
[ -z "$expect" ] || [ -f "$expect" ] || die "$expect:0: cannot open: No such file or directory"
if [ "$cosim" -gt 0 ]; then
  [ -n "$cosim_out" ] || cosim_out="${results%.jsonl}.cosim.jsonl"
  cosim_out=$(realpath -m "$cosim_out")
  cosim_vectors="$work/cosim-vectors.jsonl"
  if [ -z "$quadcheck" ]; then
    quadcheck=$(command -v quadcheck 2>/dev/null || true)
    [ -n "$quadcheck" ] || [ ! -x "$root/build/release/cli/quadcheck" ] || quadcheck="$root/build/release/cli/quadcheck"
  fi
  [ -n "$quadcheck" ] && [ -x "$quadcheck" ] ||
    die "--cosim judges the RTL results: quadcheck is not on PATH nor in build/release (give --quadcheck EXE)"
else
  cosim_vectors=""; cosim_out=""
fi
# csim_design -argv / csim.argv split on blanks.
case "$vectors$results$cosim_vectors$cosim_out$work$root" in
  *[[:space:]]*) die "paths must not contain blanks (the test bench's argv is split on them)" ;;
esac
mkdir -p "$work" || die "cannot create $work"

# first_n N IN OUT: the first N records of IN, its header line kept, byte for byte.
first_n() {
  awk -v n="$1" 'NR == 1 && /^[ \t]*\{[ \t]*"quadcheck"/ { print; next }
                 /^[ \t\r]*$/ { next }
                 k < n { print; k++ }' "$2" > "$3" || fail "cannot write $3"
}
[ "$cosim" -eq 0 ] || first_n "$cosim" "$vectors" "$cosim_vectors"

cfg="$work/hls_config.cfg"
write_config() {
  # Keys: UG1399 "HLS Config File Commands" (2023.2 on): part, [hls] clock,
  # flow_target, syn.top, syn.file, syn.csimflags, tb.file, tb.cflags,
  # syn.interface.m_axi_addr64, syn.op, csim.argv, cosim.argv,
  # package.output.format. Absolute paths: no rule about what they are
  # relative to is needed.
  {
    echo "# Written by hw/vitis/run_csim.sh for this checkout; regenerated on every run."
    echo "part=xc7z020clg400-1"
    echo
    echo "[hls]"
    echo "flow_target=vivado"
    echo "clock=10ns"
    echo "syn.top=dma_master_test"
    echo "syn.file=$root/hw/kernel/dma_master_test.cpp"
    echo "syn.csimflags=-ffp-contract=off -fno-fast-math"
    echo "tb.file=$root/hw/tb/tb_dma_master_test.cpp"
    echo "tb.cflags=-std=c++14 -ffp-contract=off -fno-fast-math"
    echo "syn.interface.m_axi_addr64=1"
    echo "syn.op=op:fmadd impl:none"
    echo "csim.argv=--backend $backend $vectors $results"
    if [ -n "$cosim_vectors" ]; then echo "cosim.argv=--backend vitis-cosim $cosim_vectors $cosim_out"; fi
    echo "package.output.format=ip_catalog"
  } > "$cfg"
}

if [ "$config_only" = 1 ]; then
  write_config || fail "cannot write $cfg"
  echo "$cfg"
  exit 0
fi

rm -f "$results" ${cosim_out:+"$cosim_out"}
log="$work/run_csim.log"
: > "$log" || die "cannot write $log"
step() {  # step NAME COMMAND...: runs it in $work, output to the log
  local name=$1; shift
  echo "$prog: $name: $*" >&2
  ( cd "$work" && "$@" ) >> "$log" 2>&1 || fail "$name failed (exit $?): $* (log: $log)"
}
if [ "$flow" = tcl ]; then
  steps="csim"
  [ "$cosim" -gt 0 ] && steps="$steps cosim"
  [ "$synth" = 1 ] && steps="$steps export"
  step "vitis_hls ($steps)" env QC_VECTORS="$vectors" QC_RESULTS="$results" QC_BACKEND="$backend" \
    QC_SYNTH="$synth" QC_COSIM_VECTORS="$cosim_vectors" QC_COSIM_RESULTS="$cosim_out" \
    vitis_hls -f "$here/csim.tcl"
else
  write_config || fail "cannot write $cfg"
  comp="$work/dma_master_test"
  step "csim" vitis-run --mode hls --csim --config "$cfg" --work_dir "$comp"
  if [ "$cosim" -gt 0 ] || [ "$synth" = 1 ]; then
    step "synthesis" v++ -c --mode hls --config "$cfg" --work_dir "$comp"
  fi
  [ "$cosim" -gt 0 ] && step "cosim" vitis-run --mode hls --cosim --config "$cfg" --work_dir "$comp"
  [ "$synth" = 1 ] && step "package" vitis-run --mode hls --package --config "$cfg" --work_dir "$comp"
fi

[ -f "$results" ] || fail "csim wrote no $results (log: $log)"
status=0
if [ -n "$expect" ]; then
  echo "$prog: csim against $expect:" >&2
  python3 "$root/hw/pynq/compare.py" "$expect" "$results" || status=1
fi
if [ "$cosim" -gt 0 ]; then
  [ -f "$cosim_out" ] || fail "cosim wrote no $cosim_out (log: $log)"
  csim_subset="$work/cosim-csim-results.jsonl"
  first_n "$cosim" "$results" "$csim_subset"
  echo "$prog: cosim (RTL) against csim, first $cosim vectors:" >&2
  python3 "$root/hw/pynq/compare.py" "$csim_subset" "$cosim_out" || status=1
  judged="$work/cosim-judge.jsonl"
  "$quadcheck" judge --in "$cosim_vectors" --results "$cosim_out" --out "$judged" --profile "$profile" ||
    fail "quadcheck judge of $cosim_out failed"
  echo "$prog: cosim judged against profile $profile: $judged" >&2
fi
exit $status
