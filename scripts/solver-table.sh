#!/usr/bin/env bash
# The figures of docs/solver.md: every goal on each small template, one query
# each with a time limit (default 60 s), under nice, one at a time: the
# verdict, the query's seconds, and the share solved (sat or unsat) within
# the limit.
# Usage: bash scripts/solver-table.sh [QUADCHECK_BINARY] [TIMEOUT_S] [TEMPLATES]
#   TEMPLATES: space-separated (default "sphere cylinder plane-pair axis")
set -uo pipefail
qc=${1:-build/release/cli/quadcheck}
timeout=${2:-60}
templates=${3:-sphere cylinder plane-pair axis}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
solved=0 total=0
echo "| goal | template | verdict | seconds |"
echo "|---|---|---|---|"
for g in t0-at t1-at disc-zero tiny-a-hit t-under-initial t-at-initial profile-diff; do
  for t in $templates; do
    line=$(nice "$qc" solve --goal "$g" --template "$t" --timeout "$timeout" --out "$out/$g-$t.jsonl" | head -1)
    verdict=$(sed -E 's/.*: (sat|unsat|unknown) in .*/\1/' <<<"$line")
    secs=$(sed -E 's/.* in ([0-9.]+) s.*/\1/' <<<"$line")
    total=$((total + 1))
    [ "$verdict" != unknown ] && solved=$((solved + 1))
    echo "| $g | $t | $verdict | $secs |"
  done
done
echo
echo "solved (sat or unsat) within ${timeout} s: $solved of $total"
