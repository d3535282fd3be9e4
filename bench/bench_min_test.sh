#!/usr/bin/env bash
# scripts/bench-min.sh on bench_core: one row per REGEX with its least and
# median time; bad arguments and a REGEX matching no row or several exit 2.
set -uo pipefail
script=$1 bin=$2
fail() { echo "FAIL: $*" >&2; exit 1; }

out=$("$script" "$bin" 2 'BM_InvSqrt$') || fail "a good call exited $?"
echo "$out"
[[ "$out" =~ ^BM_InvSqrt\ +least\ +[0-9.]+\ ns\ +median\ +[0-9.]+\ ns\ +\(2\ rounds\)$ ]] || fail "output: $out"

for args in "$bin" "$bin x BM_InvSqrt" "$bin 0 BM_InvSqrt" "/nonexistent 1 BM_InvSqrt" "$bin 1 BM_NoSuchRow" "$bin 1 BM_Batch50Hidden"; do
  # shellcheck disable=SC2086
  err=$("$script" $args 2>&1 >/dev/null)
  rc=$?
  [ "$rc" -eq 2 ] || fail "'$args' exited $rc, not 2"
  [ "$(printf '%s\n' "$err" | grep -c .)" -eq 1 ] || fail "'$args': not one line of error: $err"
  echo "ok: '$args' -> $err"
done
echo "bench-min: all checks passed"
