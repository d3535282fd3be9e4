#!/usr/bin/env bash
# tests/variants/variants_cli.sh QUADCHECK BENCH_VARIANTS DIR
# End to end: bench_variants -> quadcheck variants --bench -> the table, JSON
# and both Pareto plots -> quadcheck report --variants shows them; bad flags
# and a bad bench file exit 2 and write nothing.
set -u
qc=$1 bench=$2 dir=$3
rm -rf "$dir" && mkdir -p "$dir" || exit 1
fail() { echo "FAIL: $*"; exit 1; }

QUADCHECK_VARIANT_STRESS=typical QUADCHECK_VARIANT_COUNT=60 "$bench" \
  --benchmark_filter='BM_Variant/(listing|fixed|double)/stress:typical' --benchmark_min_time=0.01 \
  --benchmark_out="$dir/bench.json" --benchmark_out_format=json >/dev/null || fail "bench_variants"
"$qc" variants --no-default --stress typical --count 60 --variants listing,fixed,double \
  --bench "$dir/bench.json" --out-dir "$dir/v" > "$dir/v.txt" || fail "variants exit $?"
grep -q '| listing | stress:typical |' "$dir/v.txt" || fail "no listing row"
for f in variants.json variants.md variants-ops-vs-error.png variants-time-vs-error.png; do
  test -s "$dir/v/$f" || fail "no $f"
done
python3 - "$dir/v/variants.json" <<'PY' || fail "variants.json"
import json, sys
d = json.load(open(sys.argv[1]))
rows = {r["variant"]: r for r in d["rows"]}
assert set(rows) == {"listing", "fixed", "double"}, rows.keys()
assert all(r["ns_per_test"] and r["ns_per_test"] > 0 for r in rows.values())
assert rows["listing"]["ops_per_quad"]["mul"] == 59
PY

"$qc" gen --family sphere --count 40 --out "$dir/vec.jsonl" >/dev/null || fail "gen"
"$qc" eval --in "$dir/vec.jsonl" --out "$dir/res.jsonl" >/dev/null || fail "eval"
"$qc" judge --in "$dir/vec.jsonl" --results "$dir/res.jsonl" --out "$dir/j.jsonl" >/dev/null || fail "judge"
"$qc" report --vectors "$dir/vec.jsonl" --judgements "$dir/j.jsonl" --variants "$dir/v" --out-dir "$dir/r" \
  >/dev/null || fail "report"
grep -q 'Kernel variants: run time against error' "$dir/r/report.md" || fail "no variants section"
grep -q 'variants-time-vs-error.png' "$dir/r/index.html" || fail "no time plot in the page"
test -s "$dir/r/variants-ops-vs-error.png" || fail "plot not copied"

# Bad input: exit 2, one line, nothing written.
bad() {
  local name=$1; shift
  rm -rf "$dir/bad"
  "$qc" "$@" --out-dir "$dir/bad" >/dev/null 2>"$dir/err.txt"
  local rc=$?
  [ "$rc" = 2 ] || fail "$name: exit $rc, not 2"
  [ -s "$dir/err.txt" ] || fail "$name: no message"
  [ ! -e "$dir/bad/variants.json" ] || fail "$name: wrote output"
}
bad "unknown variant" variants --variants listing,nope --no-default --stress typical --count 5
bad "unknown family" variants --stress nope --no-default --count 5
bad "zero count" variants --stress typical --no-default --count 0
bad "bad profile" variants --profile bogus --no-default --stress typical --count 5
bad "no bench file" variants --bench "$dir/missing.json" --no-default --stress typical --count 5
echo '{"benchmarks": []}' > "$dir/empty.json"
bad "bench lacks rows" variants --bench "$dir/empty.json" --no-default --stress typical --count 5
grep -q 'empty.json' "$dir/err.txt" || fail "the message names no file"
bad "unknown flag" variants --frobnicate
rm -rf "$dir/bad"
"$qc" report --vectors "$dir/vec.jsonl" --judgements "$dir/j.jsonl" --variants "$dir/nowhere" --out-dir "$dir/bad" \
  >/dev/null 2>&1
[ $? = 2 ] || fail "report --variants of a missing folder: not exit 2"
[ ! -e "$dir/bad/index.html" ] || fail "report wrote a page"
echo "variants_cli: 1 passed, 0 failed"
