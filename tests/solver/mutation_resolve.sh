#!/usr/bin/env bash
# tests/solver/mutation_resolve.sh QUADCHECK SOURCE_DIR DIR [different]
# The mutation run's solver step (gate/mutation/mutate.py --resolve): a mutant
# listed in equivalent.txt is proved equivalent, with the solver and seconds
# recorded; one without a solver form stays unresolved (exit 1). With
# `different` (nightly): a mutant the gate kills is separated by a vector,
# written as a new gate vector: its header records the replay that found the
# words different, and on it eps=double and eps=float give other words (the
# mutant changes one epsilon compare to the float one).
set -u
qc=$1 src=$2 dir=$3 what=${4:-}
rm -rf "$dir" && mkdir -p "$dir" || exit 1
fail() { echo "FAIL: $*"; exit 1; }
command -v python3 >/dev/null || fail "python3 is needed for gate/mutation/mutate.py"
m="$src/gate/mutation/mutate.py"
eq='L131:lit:17:0.0008->0.0008F'
grep -qF "$eq " "$src/gate/mutation/equivalent.txt" || fail "$eq is no longer listed as equivalent"

if [ "$what" = different ]; then
  id='L127:lit:17:0.0008->0.0008F'
  python3 "$m" --quadcheck "$qc" --source-dir "$src" --work "$dir" --resolve "$id" > "$dir/d.txt"; rc=$?
  [ $rc = 1 ] || fail "different mutant: exit $rc"
  grep -q '^different ' "$dir/d.txt" || fail "different mutant: $(cat "$dir/d.txt")"
  v=$(ls "$dir"/new-vectors/*.jsonl | head -1)
  [ -s "$v" ] || fail "no new gate vector written"
  grep -q '"solver":"z3' "$v" || fail "no solver in the vector's provenance"
  grep -q '"replayed":"words differ"' "$v" || fail "the vector's header does not record a replay that differs"
  # The mutant turns one epsilon compare into the float one: the vector sits
  # on that boundary, so eps=double and eps=float give other words on it.
  "$qc" eval --in "$v" --out "$dir/r.jsonl" --profile csim-lp64 > /dev/null || fail "eval of the new vector"
  "$qc" eval --in "$v" --out "$dir/rf.jsonl" --profile csim-lp64,eps=float > /dev/null || fail "eval (eps=float)"
  w() { grep -o '"words":\[[^]]*\]' "$1"; }
  [ -n "$(w "$dir/r.jsonl")" ] || fail "no words in the result"
  [ "$(w "$dir/r.jsonl")" != "$(w "$dir/rf.jsonl")" ] || fail "the vector is not on an epsilon boundary: $(w "$dir/r.jsonl")"
  echo "mutation_resolve: ok (different)"
  exit 0
fi

python3 "$m" --quadcheck "$qc" --source-dir "$src" --work "$dir" --resolve "$eq" > "$dir/e.txt"; rc=$?
[ $rc = 0 ] || fail "equivalent mutant: exit $rc: $(cat "$dir/e.txt")"
grep -q "^equivalent .*proved by quadcheck equiv: csim-lp64: equivalent (local, z3 [0-9.]*, [0-9.]* s); intended: equivalent" \
  "$dir/e.txt" || fail "equivalent mutant: $(cat "$dir/e.txt")"

python3 "$m" --quadcheck "$qc" --source-dir "$src" --work "$dir" --resolve 'L34:lit:29:1.5F->1.5' > "$dir/u.txt"; rc=$?
[ $rc = 1 ] || fail "mutant without a solver form: exit $rc"
grep -q '^unresolved ' "$dir/u.txt" || fail "mutant without a solver form: $(cat "$dir/u.txt")"
echo "mutation_resolve: ok"
