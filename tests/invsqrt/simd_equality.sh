#!/usr/bin/env bash
# `quadcheck invsqrt` writes the same JSON with the scalar row passes and with
# the SIMD kernels on every target this CPU runs (all but "seconds" and
# "command", which record the run), on sub-ranges that hold every input class:
# +-0, +-subnormals, the lowest binades (where x4 scale invariance breaks), the
# binade below 1, the largest normals, +-inf and the NaNs, and the negative
# binades where whole rows start to give one infinity (the uniform rows).
#   simd_equality.sh QUADCHECK WORKDIR
set -euo pipefail
q=$1 work=$2
rm -rf "$work" && mkdir -p "$work" && cd "$work"
targets=$("$q" invsqrt --simd-targets)
[ -n "$targets" ] || { echo "simd_equality: no SIMD target listed" >&2; exit 1; }
strip() { grep -v -e '"seconds"' -e '"command"' "$1"; }
for range in "0x00000000 0x00100000" "0x007F0000 0x01010000" "0x3F000000 0x3F800000" \
             "0x7F700000 0x7FC10000" "0x80000000 0x80100000" "0xBDF00000 0xBE080000" "0xFF700000 0x100000000"; do
  set -- $range
  "$q" invsqrt --begin "$1" --end "$2" --threads 2 --scalar --out scalar.json >/dev/null
  for t in $targets; do
    "$q" invsqrt --begin "$1" --end "$2" --threads 2 --simd-target "$t" --out "$t.json" >/dev/null
    if ! cmp <(strip scalar.json) <(strip "$t.json"); then
      echo "simd_equality: [$1, $2): $t differs from the scalar passes:" >&2
      diff <(strip scalar.json) <(strip "$t.json") | head -20 >&2
      exit 1
    fi
  done
  echo "[$1, $2): scalar = $(echo $targets)"
done
