#!/usr/bin/env bash
# fuzz/nightly_test.sh BUILD_DIR FAST_BUILD_DIR - the test of scripts/nightly.sh
# (ctest fuzz_nightly_script, labels fuzz, nightly, nightly-fuzz) on a tiny
# budget, with the libFuzzer builds BUILD_DIR (the `fuzz` preset, ASan) and
# FAST_BUILD_DIR (the `fuzz-fast` preset, no ASan); both targets are fuzzed
# on the fast build, as the parser targets are every night:
#  1. a night of profile_spec (2 processes side by side, executions summed)
#     and nightly_selftest (planted failures): the
#     job exits 1, the three planted checks are new findings (one regression
#     input each, however many crash files the workers wrote): A and B abort
#     in the fast build, C is a heap-buffer-overflow that only the ASan
#     replay of the night's corpus inputs sees (it fails when that replay is
#     skipped); each regression input reproduces its check (C under ASan
#     only), the summary has execs/s, coverage, features, the replay and
#     the first time each class was reached, and the corpus grew;
#  2. a night killed with kill -9 in the middle of fuzzing: the corpus holds
#     only complete files named by their SHA-1, nothing was lost, and a rerun
#     continues the same night, finishes it and writes its summary;
#  3. another night of nightly_selftest: the same failures are duplicates,
#     not new findings (exit 0), and the corpus never shrank.
set -euo pipefail
build=$1 fast=${2:-}
here=$(cd "$(dirname "$0")/.." && pwd)
for b in "$build" "$fast"; do
  for t in profile_spec nightly_selftest; do
    [ -n "$b" ] && [ -x "$b/fuzz/fuzz_$t" ] || {
      echo "FAIL: no libFuzzer build of fuzz_$t in '$b' (usage: nightly_test.sh BUILD_DIR FAST_BUILD_DIR;" \
           "cmake --preset fuzz && cmake --build --preset fuzz; cmake --preset fuzz-fast && cmake --build --preset fuzz-fast)" >&2
      exit 1
    }
  done
done
D=$(mktemp -d "${TMPDIR:-/tmp}/quadcheck-nightly-test.XXXXXX")
trap 'rm -rf "$D"' EXIT
export QUADCHECK_NIGHTLY_DIR="$D/state" QUADCHECK_NIGHTLY_BUILD="$build" QUADCHECK_NIGHTLY_NO_BUILD=1
export QUADCHECK_NIGHTLY_REGRESSIONS="$D/regressions" QUADCHECK_NIGHTLY_FORK=2 QUADCHECK_NIGHTLY_MINIMIZE_RUNS=2000
export QUADCHECK_NIGHTLY_PARSER_PROCS=2
export QUADCHECK_NIGHTLY_FAST_BUILD="$fast" QUADCHECK_NIGHTLY_FAST_TARGETS="profile_spec nightly_selftest"
fail() { echo "FAIL: $*" >&2; exit 1; }
night() {  # night SECONDS LOG TARGET...: one run of the job; sets rc, shows its output
  local secs=$1 log=$2
  shift 2
  set +e
  QUADCHECK_NIGHTLY_SECONDS=$secs bash "$here/scripts/nightly.sh" "$@" >"$log" 2>&1
  rc=$?
  set -e
  cat "$log"
}
check_corpus() {  # every corpus file is complete: its name is the SHA-1 of its bytes
  local f n=0
  for f in "$QUADCHECK_NIGHTLY_DIR/corpus/$1"/*; do
    [ -f "$f" ] || continue
    [ "$(sha1sum <"$f" | cut -c1-40)" = "$(basename "$f")" ] || fail "corpus/$1/$(basename "$f") is not a complete file"
    n=$((n + 1))
  done
  echo "$n"
}

echo "-- 1. a night with planted failures (profile_spec: rounds until 300000 executions)"
export QUADCHECK_NIGHTLY_PARSER_SECONDS=3 QUADCHECK_NIGHTLY_PARSER_EXECS=300000 QUADCHECK_NIGHTLY_PARSER_MAX_SECONDS=200
night 10 "$D/run1.log" profile_spec nightly_selftest
# Later nights: one round of QUADCHECK_NIGHTLY_SECONDS (a budget of 1).
export QUADCHECK_NIGHTLY_PARSER_EXECS=1
unset QUADCHECK_NIGHTLY_PARSER_SECONDS QUADCHECK_NIGHTLY_PARSER_MAX_SECONDS
[ "$rc" -eq 1 ] || fail "expected exit 1 (new findings), got $rc"
night=$(ls "$D/state/nights" | head -n1)
S="$D/state/nights/$night/summary.json"
[ -f "$S" ] && [ -f "$D/state/nights/$night/summary.md" ] || fail "no summary"
[ ! -e "$D/state/current" ] || fail "the night is still marked in progress"
jq -e '.targets | length == 2' "$S" >/dev/null || fail "summary does not list both targets"
jq -e '.targets[] | select(.target == "profile_spec") | .executions > 1000 and .execs_per_sec > 0 and .coverage > 0
       and .features > 0 and .corpus_after > 0 and .parser_budget_execs == 300000
       and .executions >= 300000 and .parser_budget_met and .processes == 2 and .fork == 0' "$S" >/dev/null ||
  fail "profile_spec: missing executions, coverage or features: $(jq -c '.targets[0]' "$S")"
# The parser ran as 2 processes side by side, and the executions are their sum.
plog="$D/state/nights/$night/logs/profile_spec.log"
grep -q "process 2 of 2" "$plog" || fail "profile_spec did not run as 2 processes"
sum=$(grep -E '^== round [0-9]+, process' "$plog" | sed -E 's/.* ([0-9]+) executions ==$/\1/' | awk '{s += $1} END {print s + 0}')
jq -e --argjson s "$sum" '.targets[] | select(.target == "profile_spec") | .executions == $s' "$S" >/dev/null ||
  fail "profile_spec: executions are not the sum of the processes' ($sum)"
jq -e '[.targets[] | select(.target == "nightly_selftest") | .new_findings[].check | sub(" fuzz_nightly_selftest.*"; "")] | sort ==
       ["AddressSanitizer: heap-buffer-overflow", "planted check A", "planted check B at N"]' "$S" >/dev/null ||
  fail "the three planted checks are not exactly the new findings: $(jq -c '.targets[] | select(.target == "nightly_selftest") | .new_findings' "$S")"
# Planted C was found by the ASan replay (the fast build runs through it).
jq -e '.targets[] | select(.target == "nightly_selftest") | .fuzzed_build == "'"$(basename "$fast")"'" and
       .asan_replay.inputs > 0 and .asan_replay.failures >= 1 and
       ([.new_findings[] | select(.check | startswith("AddressSanitizer")) | .artifact | startswith("crash-asan-")] == [true])' \
  "$S" >/dev/null || fail "planted C was not found by the ASan replay: $(jq -c '.targets[] | select(.target == "nightly_selftest") | {fuzzed_build, asan_replay, new_findings}' "$S")"
jq -e '.targets[] | select(.target == "profile_spec") | .asan_replay.inputs == .corpus_after' "$S" >/dev/null ||
  fail "the ASan replay did not run every input added to profile_spec's corpus: $(jq -c '.targets[] | select(.target == "profile_spec") | {asan_replay, corpus_after}' "$S")"
jq -e '.targets[] | select(.target == "nightly_selftest") | (.classes | length) >= 2 and
       all(.classes[]; .night != null and .utc != null and .seconds_into_run >= 0)' "$S" >/dev/null ||
  fail "classes not recorded: $(jq -c '.targets[1].classes' "$S")"
n=$(ls "$D/regressions/nightly_selftest/inputs" | wc -l)
[ "$n" -eq 3 ] || fail "expected 3 regression inputs, found $n"
for f in "$D/regressions/nightly_selftest/inputs"/*; do
  id=$(basename "$f")
  [ -s "$D/regressions/nightly_selftest/notes/$id.md" ] || fail "no note for $id"
  if "$build/fuzz/fuzz_nightly_selftest" "$f" >"$D/replay.log" 2>&1; then fail "regression $id does not reproduce"; fi
  if grep -q 'AddressSanitizer: heap-buffer-overflow' "$D/replay.log"; then
    "$fast/fuzz/fuzz_nightly_selftest" "$f" >"$D/replay.log" 2>&1 || fail "regression $id (planted C) fails without ASan too"
  else
    grep -q 'PROPERTY FAILED: planted check' "$D/replay.log" || fail "regression $id fails for another reason"
  fi
done
ps_count=$(check_corpus profile_spec)
[ "$ps_count" -gt 0 ] || fail "profile_spec corpus is empty"

echo "-- 2. kill -9 in the middle of a night, then a rerun"
QUADCHECK_NIGHTLY_SECONDS=60 setsid bash "$here/scripts/nightly.sh" profile_spec >"$D/run2.log" 2>&1 &
pid=$!
sleep 8
kill -9 -- "-$pid" 2>/dev/null || kill -9 "$pid"
wait "$pid" 2>/dev/null || true
[ -f "$D/state/current" ] || fail "the killed night is not marked in progress"
stamp=$(cat "$D/state/current")
after_kill=$(check_corpus profile_spec)
[ "$after_kill" -ge "$ps_count" ] || fail "the corpus shrank after kill -9 ($ps_count -> $after_kill)"
night 3 "$D/run3.log" profile_spec
[ "$rc" -eq 0 ] || fail "the rerun exited $rc"
grep -q "continuing the night $stamp" "$D/run3.log" || fail "the rerun did not continue the night $stamp"
[ -f "$D/state/nights/$stamp/summary.json" ] || fail "the continued night has no summary"
[ ! -e "$D/state/current" ] || fail "the continued night is still marked in progress"
after_rerun=$(check_corpus profile_spec)
[ "$after_rerun" -ge "$after_kill" ] || fail "the corpus shrank ($after_kill -> $after_rerun)"
if find "$D/state/corpus" -name '*.tmp.*' | grep -q .; then fail "temporary files left in the corpus"; fi

echo "-- 3. the same failures again: duplicates"
night 5 "$D/run4.log" nightly_selftest
[ "$rc" -eq 0 ] || fail "known findings were reported as new (exit $rc)"
last=$(ls "$D/state/nights" | sort | tail -n1)
jq -e '.targets[0] | (.new_findings | length) == 0 and (.duplicate_findings | length) >= 1' \
  "$D/state/nights/$last/summary.json" >/dev/null || fail "expected duplicates only: $(jq -c '.targets[0]' "$D/state/nights/$last/summary.json")"
[ "$(ls "$D/regressions/nightly_selftest/inputs" | wc -l)" -eq 3 ] || fail "a duplicate was written as a new regression"
echo "PASS: nightly job (persistent corpus, triage, kill -9 and rerun)"
