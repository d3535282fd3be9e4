#!/usr/bin/env bash
# Compares Google Benchmark rows on a shared (loaded) machine: runs each
# named benchmark in turn, ROUNDS times round-robin (so that a burst of
# load hits every row alike), and prints per row the least and the median
# CPU time per iteration over the rounds. The least is the figure least
# disturbed by other processes; docs/core-model.md quotes it for A/B pairs.
#
#   scripts/bench-min.sh BINARY ROUNDS REGEX...
#   e.g. scripts/bench-min.sh build/release/bench/bench_core 8 'BM_Batch50Hidden/0/1$' 'BM_Batch50Hidden/0/0$'
#
# Each REGEX is passed to --benchmark_filter and must select exactly one row.
# Exit status: 0, or 2 for bad arguments or a REGEX that selects no row or
# more than one.
set -euo pipefail

usage() {
  echo "usage: scripts/bench-min.sh BINARY ROUNDS REGEX..." >&2
  exit 2
}
[ $# -ge 3 ] || usage
bin=$1 rounds=$2
shift 2
[ -x "$bin" ] || { echo "scripts/bench-min.sh: $bin: not an executable" >&2; exit 2; }
[[ "$rounds" =~ ^[1-9][0-9]*$ ]] || { echo "scripts/bench-min.sh: ROUNDS: bad \"$rounds\" (a positive integer)" >&2; exit 2; }

tmp=$(mktemp)
trap 'rm -f "$tmp"' EXIT
for ((r = 0; r < rounds; ++r)); do
  for re in "$@"; do
    rows=$("$bin" --benchmark_filter="$re" --benchmark_min_time=0.2 --benchmark_format=csv 2>/dev/null |
      awk -F, '/^"BM_/ { gsub(/"/, "", $1); print $1, $4, $5 }')
    n=$(printf '%s\n' "$rows" | grep -c . || true)
    if [ "$n" -ne 1 ]; then
      echo "scripts/bench-min.sh: --benchmark_filter='$re' selects $n rows, not 1" >&2
      exit 2
    fi
    printf '%s\n' "$rows" >>"$tmp"
  done
done
# name, cpu_time, time_unit per line; least and median per name, in the order given
for re in "$@"; do
  name=$("$bin" --benchmark_list_tests=true --benchmark_filter="$re" 2>/dev/null | head -1)
  awk -v n="$name" '$1 == n { print $2, $3 }' "$tmp" | sort -g |
    awk -v n="$name" -v k="$rounds" '{ t[NR] = $1; u = $2 }
      END { printf "%-40s least %12.1f %s   median %12.1f %s   (%d rounds)\n", n, t[1], u, t[int((NR + 1) / 2)], u, k }'
done
