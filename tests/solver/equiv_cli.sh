#!/usr/bin/env bash
# tests/solver/equiv_cli.sh QUADCHECK SOURCE_DIR DIR
# `quadcheck equiv` on kernel versions, end to end: the listing variant is the
# model (exit 0, path); a mutant listed as equivalent is proved locally
# (exit 0); a time-out is unknown (exit 3) and writes nothing; bad versions
# exit 2 and write nothing; every mutant with a solver form is one that
# gate/mutation/mutate.py --list prints, with the same mutated line.
set -u
qc=$1 src=$2 dir=$3
rm -rf "$dir" && mkdir -p "$dir" || exit 1
fail() { echo "FAIL: $*"; exit 1; }

"$qc" equiv intended listing --template general > "$dir/a.txt"; rc=$?
[ $rc = 0 ] || fail "intended vs listing: exit $rc"
grep -q 'equivalent (path' "$dir/a.txt" || fail "intended vs listing: $(cat "$dir/a.txt")"

"$qc" equiv listing 'mutant:L131:lit:17:0.0008->0.0008F' --profile csim-lp64 > "$dir/b.txt"; rc=$?
[ $rc = 0 ] || fail "equivalent mutant: exit $rc"
grep -q 'equivalent (local' "$dir/b.txt" || fail "equivalent mutant: $(cat "$dir/b.txt")"

"$qc" equiv listing stable-roots --template general --timeout 0.001 --out "$dir/t.jsonl" > "$dir/t.txt"; rc=$?
[ $rc = 3 ] || fail "time-out: exit $rc, expected 3"
grep -q ': unknown (' "$dir/t.txt" || fail "time-out: $(cat "$dir/t.txt")"
[ -e "$dir/t.jsonl" ] && fail "time-out wrote a vector"

for bad in "listing double" "listing mutant:L1:none" "listing nonesuch" "intended listing --profile nonesuch" \
           "listing mutant:L127:ror:15:<-><= --profile intended,eps=float"; do
  # shellcheck disable=SC2086
  "$qc" equiv $bad --out "$dir/bad.jsonl" > "$dir/bad.txt" 2>&1; rc=$?
  [ $rc = 2 ] || fail "'$bad': exit $rc, expected 2"
  [ -e "$dir/bad.jsonl" ] && fail "'$bad' wrote a vector"
done

command -v python3 >/dev/null || fail "python3 is needed to list the mutants"
python3 "$src/gate/mutation/mutate.py" --quadcheck "$qc" --source-dir "$src" --work "$dir/m" --list > "$dir/list.txt" \
  || fail "mutate.py --list"
"$qc" equiv --help > "$dir/help.txt" 2>&1
n=0
while read -r id line; do
  n=$((n + 1))
  want=$(grep -F "$id |" "$dir/list.txt" | head -1 | sed 's/^[^|]*| //')
  [ -n "$want" ] || fail "mutant $id is not one mutate.py makes"
  [ "$want" = "$line" ] || fail "mutant $id: mutate.py has '$want', the solver '$line'"
done < <(sed -n 's/^ *mutant:\([^ ]*\)  \(.*\)$/\1 \2/p' "$dir/help.txt")
[ $n -ge 10 ] || fail "only $n mutants in equiv --help"
echo "equiv_cli: ok ($n mutants)"
