#!/usr/bin/env bash
# Vitis HLS C simulation of dma_master_test on a quadcheck vector file.
#
#   hw/vitis/run_csim.sh VECTORS.jsonl RESULTS.jsonl [--work DIR] [--backend NAME]
#                        [--expect CORE_RESULTS.jsonl] [--synth]
#
# Runs `vitis_hls -f hw/vitis/csim.tcl` in DIR (default build/vitis), which
# builds the paper's listing and hw/tb/tb_dma_master_test.cpp and runs the test
# bench on VECTORS, writing RESULTS (backend "vitis-csim"). --expect compares
# RESULTS bit for bit with another result file (hw/pynq/compare.py), e.g.
# `quadcheck eval --backend core --profile csim-lp64`. --synth also runs
# C synthesis and exports the IP.
# Exit status: 0 ran (and matched); 1 mismatch or csim failed; 2 bad arguments
# or no vitis_hls on PATH.
set -u
if ! command -v vitis_hls >/dev/null 2>&1; then
  echo "run_csim.sh: vitis_hls is not on PATH (source the Vitis settings64.sh first); nothing was run" >&2
  exit 2
fi
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
usage() { echo "usage: run_csim.sh VECTORS RESULTS [--work DIR] [--backend NAME] [--expect FILE] [--synth]" >&2; exit 2; }
work="$root/build/vitis"; backend=vitis-csim; expect=""; synth=0; pos=()
while [ $# -gt 0 ]; do
  case "$1" in
    --work) [ $# -ge 2 ] || usage; work=$2; shift 2 ;;
    --backend) [ $# -ge 2 ] || usage; backend=$2; shift 2 ;;
    --expect) [ $# -ge 2 ] || usage; expect=$2; shift 2 ;;
    --synth) synth=1; shift ;;
    -*) usage ;;
    *) pos+=("$1"); shift ;;
  esac
done
[ ${#pos[@]} -eq 2 ] || usage
vectors=$(realpath -m "${pos[0]}"); results=$(realpath -m "${pos[1]}")
[ -f "$vectors" ] || { echo "$vectors:0: cannot open: No such file or directory" >&2; exit 2; }
case "$vectors$results" in *" "*) echo "run_csim.sh: paths must not contain spaces (csim_design -argv)" >&2; exit 2 ;; esac
mkdir -p "$work" || exit 2
rm -f "$results"
( cd "$work" && QC_VECTORS=$vectors QC_RESULTS=$results QC_BACKEND=$backend QC_SYNTH=$synth \
    vitis_hls -f "$here/csim.tcl" ) || { echo "run_csim.sh: vitis_hls failed (log in $work)" >&2; exit 1; }
[ -f "$results" ] || { echo "run_csim.sh: csim wrote no $results (log in $work)" >&2; exit 1; }
if [ -n "$expect" ]; then
  python3 "$root/hw/pynq/compare.py" "$expect" "$results" || exit $?
fi
exit 0
