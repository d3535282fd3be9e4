#!/usr/bin/env bash
# Regenerates the gate set's solver vectors (gate/solver-vectors/*.jsonl,
# docs/solver.md "Gate-set holes closed"): one `quadcheck solve` query per
# goal, one at a time under nice; a vector is written only when found
# (replayed through the model and its goal checked by solve itself). A query
# that is unsat or unknown keeps the file it had and is reported.
# Usage: bash scripts/solver-gate-vectors.sh [QUADCHECK_BINARY] [TIMEOUT_S] [OUT_DIR] [NAME_REGEX]
set -uo pipefail
qc=${1:-build/release/cli/quadcheck}
timeout=${2:-120}
dir=${3:-gate/solver-vectors}
only=${4:-.}
mkdir -p "$dir"
status=0
# name | goal | template | extra flags
while IFS='|' read -r name goal tmpl extra; do
  [ -z "$name" ] && continue
  [[ $name =~ $only ]] || continue
  # shellcheck disable=SC2086
  if SOURCE_DATE_EPOCH=0 nice "$qc" solve --goal "$goal" --template "$tmpl" --timeout "$timeout" $extra \
       --out "$dir/$name.jsonl"; then
    :
  else
    echo "solver-gate-vectors: $name not found (exit $?); $dir/$name.jsonl kept as it was" >&2
    status=1
  fi
done <<'LIST'
t1-at-eps-plane-pair|t1-at|plane-pair|--value 0x3A51B717
t0-at-eps-plane-pair|t0-at|plane-pair|--value 0x3A51B717
t1-at-eps-sphere|t1-at|sphere|--value 0x3A51B717
t-under-initial-plane-pair|t-under-initial|plane-pair|
t-at-initial-plane-pair|t-at-initial|plane-pair|
disc-zero-plane-pair|disc-zero|plane-pair|
tiny-a-hit-axis|tiny-a-hit|axis|--threshold 0x0C000000
eps-double-float-plane-pair|profile-diff|plane-pair|--profile intended --other intended,eps=float
LIST
exit $status
