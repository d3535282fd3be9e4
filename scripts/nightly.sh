#!/usr/bin/env bash
# The nightly fuzzing job with a persistent corpus (docs/fuzzing.md, "The
# nightly job"). Each night builds on the one before: every target fuzzes
# its persistent corpus (in fork mode, or as one process per core for the
# parser targets), the night's new inputs are merged into
# that corpus (-merge=1: only inputs with new features are added, nothing is
# ever deleted), every finding is minimised, deduplicated and written as a
# regression input with a note, and a summary (JSON and Markdown) is written.
# The parser targets fuzz on the fast build (fuzz-fast: UBSan, no ASan);
# then every input the night added to their corpus is replayed under the
# ASan build (-runs=1 per input), so no memory error goes unseen, and their
# findings (the fast build's and the replay's) are triaged under ASan.
#
#   QUADCHECK_NIGHTLY_DIR=/srv/quadcheck-fuzz bash scripts/nightly.sh            # every target
#   QUADCHECK_NIGHTLY_DIR=/srv/quadcheck-fuzz bash scripts/nightly.sh oracle_judge
#
# Environment:
#   QUADCHECK_NIGHTLY_DIR      (required) the operator's state directory: the
#                              persistent corpora and every night's summary
#   QUADCHECK_NIGHTLY_SECONDS  seconds per target, default 3600
#   QUADCHECK_NIGHTLY_PARSER_SECONDS  seconds for the parser targets
#                              (vector_reader, profile_spec), default the same
#   QUADCHECK_NIGHTLY_PARSER_EXECS    executions a parser target must reach
#                              (issue 15's budget), default 10000000: below it
#                              after QUADCHECK_NIGHTLY_PARSER_SECONDS, further
#                              rounds run, sized by the measured execs/s, up to
#                              QUADCHECK_NIGHTLY_PARSER_MAX_SECONDS in all
#                              (default 4 x the parser seconds); the summary
#                              says whether it was met (parser_budget_met)
#   QUADCHECK_NIGHTLY_FORK     libFuzzer -fork=N workers, default nproc; 0 runs
#                              one process (which stops at the first finding)
#   QUADCHECK_NIGHTLY_PARSER_PROCS  the parser targets run as N independent
#                              processes (no fork mode: its workers reload the
#                              corpus, which costs these fast targets most of
#                              their time), default nproc
#   QUADCHECK_NIGHTLY_FAST_ASAN  1 (default): while fuzzing, ASan keeps no
#                              allocation stacks and does not fill new memory
#                              (malloc_context_size=0:max_malloc_fill_size=0,
#                              1.7x the executions of the parser); triage
#                              reruns every finding with ASAN_OPTIONS as set
#   QUADCHECK_NIGHTLY_BUILD    the libFuzzer build directory (ASan + UBSan, the
#                              `fuzz` preset), default build/fuzz;
#                              QUADCHECK_NIGHTLY_NO_BUILD=1 uses it as it is
#   QUADCHECK_NIGHTLY_FAST_BUILD  the fast libFuzzer build (the `fuzz-fast`
#                              preset), default build/fuzz-fast (built too)
#   QUADCHECK_NIGHTLY_FAST_TARGETS  the targets fuzzed on the fast build, then
#                              replayed and triaged under ASan, default
#                              "vector_reader profile_spec oracle_judge"
#   QUADCHECK_NIGHTLY_REGRESSIONS  where findings go, default fuzz/regressions
#   QUADCHECK_NIGHTLY_TARGETS  the default target list (else every target below)
#
# State under $QUADCHECK_NIGHTLY_DIR:
#   corpus/<t>/          the persistent corpus (files named by their SHA-1)
#   work/<t>/            the running night's new inputs, until merged
#   artifacts/<t>/       findings not yet triaged; triaged/<t>/ afterwards
#   classes/<t>.json     each divergence class: when it was first reached
#   nights/<stamp>/      summary.json, summary.md, logs/, targets/<t>.json
#   current              the stamp of a night in progress
# Kill -9 safety: every file the job keeps is written under a temporary name
# and renamed into place (rename is atomic); libFuzzer's merge writes into a
# scratch directory and its output is moved in only after it exits 0. A
# rerun after a kill continues the same night: finished targets are skipped,
# an interrupted target's unmerged inputs are merged first, then it runs again.
# Exit status: 0 no new finding, 1 new findings (listed), 2 set-up failure.
set -euo pipefail
cd "$(dirname "$0")/.."
repo=$(pwd)
source fuzz/options.sh

die() { echo "nightly: $*" >&2; exit 2; }
[ -n "${QUADCHECK_NIGHTLY_DIR:-}" ] || die "QUADCHECK_NIGHTLY_DIR is not set (name the directory that keeps the corpus)"
command -v jq >/dev/null || die "jq is missing (bash scripts/install-deps.sh)"
command -v sha1sum >/dev/null || die "sha1sum is missing"
mkdir -p "$QUADCHECK_NIGHTLY_DIR" || die "cannot create $QUADCHECK_NIGHTLY_DIR"
D=$(cd "$QUADCHECK_NIGHTLY_DIR" && pwd)
seconds=${QUADCHECK_NIGHTLY_SECONDS:-3600}
parser_seconds=${QUADCHECK_NIGHTLY_PARSER_SECONDS:-$seconds}
parser_execs=${QUADCHECK_NIGHTLY_PARSER_EXECS:-10000000}
parser_max_seconds=${QUADCHECK_NIGHTLY_PARSER_MAX_SECONDS:-$((4 * parser_seconds))}
fork=${QUADCHECK_NIGHTLY_FORK:-$(nproc)}
parser_procs=${QUADCHECK_NIGHTLY_PARSER_PROCS:-$(nproc)}
case "$fork" in ''|*[!0-9]*) die "QUADCHECK_NIGHTLY_FORK must be a number >= 0, got '$fork'" ;; esac
case "$parser_procs" in ''|*[!0-9]*|0) die "QUADCHECK_NIGHTLY_PARSER_PROCS must be a number >= 1, got '$parser_procs'" ;; esac
build=${QUADCHECK_NIGHTLY_BUILD:-build/fuzz}
fast_build=${QUADCHECK_NIGHTLY_FAST_BUILD:-build/fuzz-fast}
fast_targets=" ${QUADCHECK_NIGHTLY_FAST_TARGETS-vector_reader profile_spec oracle_judge} "
regressions=${QUADCHECK_NIGHTLY_REGRESSIONS:-fuzz/regressions}
all_targets=(${QUADCHECK_NIGHTLY_TARGETS:-vector_reader kernel_diff oracle_judge profile_spec})
if [ "$#" -gt 0 ]; then targets=("$@"); else targets=("${all_targets[@]}"); fi
case "$build" in /*) ;; *) build="$repo/$build" ;; esac
case "$fast_build" in /*) ;; *) fast_build="$repo/$fast_build" ;; esac
case "$regressions" in /*) ;; *) regressions="$repo/$regressions" ;; esac

if [ "${QUADCHECK_NIGHTLY_NO_BUILD:-0}" != 1 ]; then
  bash scripts/install-deps.sh
  echo "== nightly: configure and build the fuzz preset ($build) =="
  cmake --preset fuzz -B "$build" >/dev/null || exit 2
  cmake --build "$build" --target quadcheck_fuzzers -j "${QUADCHECK_FUZZ_JOBS:-1}" || exit 2
  if [ "$fast_targets" != "  " ]; then
    echo "== nightly: configure and build the fuzz-fast preset ($fast_build) =="
    cmake --preset fuzz-fast -B "$fast_build" >/dev/null || exit 2
    cmake --build "$fast_build" --target quadcheck_fuzzers -j "${QUADCHECK_FUZZ_JOBS:-1}" || exit 2
  fi
fi
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
export ASAN_OPTIONS=${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1:quarantine_size_mb=64}
fuzz_asan=$ASAN_OPTIONS
if [ "${QUADCHECK_NIGHTLY_FAST_ASAN:-1}" = 1 ]; then fuzz_asan="$ASAN_OPTIONS:malloc_context_size=0:max_malloc_fill_size=0"; fi

# write_atomic DEST: stdin to DEST through a temporary file and a rename.
write_atomic() {
  local tmp
  tmp="$1.tmp.$$"
  cat >"$tmp" && mv -f "$tmp" "$1"
}

mkdir -p "$D/tmp"
if [ -f "$D/current" ]; then
  stamp=$(cat "$D/current")
  echo "== nightly: continuing the night $stamp (a previous run was interrupted) =="
else
  stamp=$(date -u +%Y%m%dT%H%M%SZ)
  echo "$stamp" | write_atomic "$D/current"
  echo "== nightly: night $stamp in $D =="
fi
night="$D/nights/$stamp"
mkdir -p "$night/logs" "$night/targets"
rm -rf "$D/tmp"/*  # scratch of an interrupted run (never part of the corpus)

# merge T EXE: the inputs of work/T that add features go into corpus/T.
# libFuzzer writes them into a scratch directory; only after it exits 0 is
# each one renamed into the corpus (atomic; existing files are never touched).
# Prints the names of the files added.
merge() {
  local t=$1 exe=$2 corpus="$D/corpus/$1" work="$D/work/$1" next="$D/tmp/$1.merge"
  [ -n "$(ls -A "$work" 2>/dev/null)" ] || return 0
  rm -rf "$next" && mkdir -p "$next"
  if ! "$exe" -merge=1 -timeout=10 -rss_limit_mb=2048 "$next" "$corpus" "$work" >"$D/tmp/$t.merge.log" 2>&1; then
    cat "$D/tmp/$t.merge.log" >&2
    die "merge of $t failed (its log is above); the corpus is unchanged"
  fi
  local f
  for f in "$next"/*; do
    [ -f "$f" ] || continue
    local name
    name=$(basename "$f")
    [ -e "$corpus/$name" ] && continue
    # The discovery time is the work copy's (same SHA-1 name) when it has one.
    if [ -e "$work/$name" ]; then touch -r "$work/$name" "$f"; fi
    mv "$f" "$corpus/$name"
    echo "$name"
  done
  rm -rf "$next"
  find "$work" -maxdepth 1 -type f -delete  # merged: the work copy is scratch
}

# signature T EXE INPUT KIND: the deduplication key of one finding.
signature() {
  local log="$D/tmp/sig.log" sig
  timeout 120 "$2" -runs=1 "$3" >"$log" 2>&1 || true
  sig=$(grep -m1 -o 'PROPERTY FAILED: .*' "$log" | sed -E 's/^PROPERTY FAILED: //; s/( -- |;|\().*$//' || true)
  if [ -z "$sig" ]; then
    sig=$(grep -m1 -E '^SUMMARY: ' "$log" | sed -E 's/^SUMMARY: //; s#(/[^ :]*/)?([^/ :]+:[0-9]+)(:[0-9]+)?#\2#g' || true)
  fi
  if [ -z "$sig" ]; then
    local frame
    frame=$(grep -E '^ *#[0-9]+ 0x[0-9a-f]+ in ' "$log" |
            grep -vE ' in (fuzzer::|__sanitizer|__asan|__ubsan|__interceptor|abort|raise|gsignal|__libc|_start|main|LLVMFuzzerRunDriver|std::)' |
            head -n1 | sed -E 's/^ *#[0-9]+ 0x[0-9a-f]+ in ([^ ]+).*/\1/' || true)
    sig="$4 in ${frame:-unknown}"
  fi
  # Numbers vary from input to input; the kind of failure does not.
  echo "$sig" | sed -E 's/0x[0-9a-fA-Fp.+-]+/N/g; s/[0-9]+(\.[0-9]+)?([eE][+-]?[0-9]+)?/N/g' | tr -s ' ' | cut -c1-200
}

# triage T EXE: minimise, deduplicate and record every artifact of T.
# Prints one JSON object per finding.
triage() {
  local t=$1 exe=$2 arts="$D/artifacts/$1" a
  mkdir -p "$D/triaged/$t" "$regressions/$t/inputs" "$regressions/$t/notes"
  for a in "$arts"/*; do
    [ -f "$a" ] || continue
    local base kind input="$a" min="$D/tmp/$t.min" sig key id new=false
    base=$(basename "$a")
    kind=${base%%-*}
    # Deduplicate first: a known failure is not minimised again.
    sig=$(signature "$t" "$exe" "$a" "$kind")
    key="$t|$kind|$sig"
    id=$(printf '%s' "$key" | sha1sum | cut -c1-12)
    if [ ! -e "$regressions/$t/inputs/$id" ]; then
      new=true
      rm -f "$min"
      if [ "$kind" = crash ] || [ "$kind" = leak ]; then
        # symbolize=0: each minimisation step is a crash, symbolising it costs seconds.
        if ASAN_OPTIONS="$ASAN_OPTIONS:symbolize=0" UBSAN_OPTIONS="$UBSAN_OPTIONS:symbolize=0" \
             timeout 300 "$exe" -minimize_crash=1 -runs="${QUADCHECK_NIGHTLY_MINIMIZE_RUNS:-20000}" \
             -exact_artifact_path="$min" "$a" >"$D/tmp/$t.minimize.log" 2>&1 && [ -s "$min" ] &&
           [ "$(signature "$t" "$exe" "$min" "$kind")" = "$sig" ]; then
          input=$min  # (a minimised input that fails differently is not kept)
        else
          signature "$t" "$exe" "$a" "$kind" >/dev/null  # the note's log: the original's
        fi
      fi
      cp "$input" "$regressions/$t/inputs/$id.tmp.$$" && mv "$regressions/$t/inputs/$id.tmp.$$" "$regressions/$t/inputs/$id"
      {
        echo "# $t: $kind ($id)"
        echo
        echo "- failing check: \`$sig\`"
        echo "- found: night $stamp, artifact \`$base\` ($(stat -c %s "$a") bytes; kept: $(stat -c %s "$input") bytes)"
        echo "- deduplication key (target | kind | check, class or stack): \`$key\`"
        echo "- reproduce: \`build/fuzz/fuzz/fuzz_$t fuzz/regressions/$t/inputs/$id\`"
        echo "- replayed by ctest as \`fuzz_regressions_$t\` (it fails until the bug is fixed)"
        echo
        echo "Log of the failing run (first lines):"
        echo
        echo '```'
        head -n 40 "$D/tmp/sig.log" | sed -e "s#$repo/##g; s#$D/#\$QUADCHECK_NIGHTLY_DIR/#g"
        echo '```'
      } | write_atomic "$regressions/$t/notes/$id.md"
    fi
    mv "$a" "$D/triaged/$t/$base"
    jq -cn --arg id "$id" --arg kind "$kind" --arg check "$sig" --arg artifact "$base" --argjson new "$new" \
      '{id: $id, kind: $kind, check: $check, artifact: $artifact, new: $new}'
  done
}

# classes T EXE NAMES-FILE START: replay the corpus files named (one a line)
# with QUADCHECK_FUZZ_REPORT=1 and record in classes/T.json the first time
# each divergence class printed by the target was reached.
classes() {
  local t=$1 exe=$2 names=$3 start=$4 state="$D/classes/$1.json" log="$D/tmp/$1.classes.log"
  mkdir -p "$D/classes"
  [ -f "$state" ] || echo '{}' | write_atomic "$state"
  [ -s "$names" ] || return 0
  : >"$log"
  (cd "$D/corpus/$t" && QUADCHECK_FUZZ_REPORT=1 xargs -n 200 "$exe" -runs=1 <"$names" >>"$log" 2>&1) || true
  local reached="$D/tmp/$t.reached"
  awk '/^Running: /{f=$2; sub(/.*\//, "", f)} /^quadcheck-fuzz: class /{print $3, f}' "$log" | sort -u -k1,1 >"$reached" || true
  local cls file when
  while read -r cls file; do
    if jq -e --arg c "$cls" 'has($c)' "$state" >/dev/null; then continue; fi
    when=$(stat -c %Y "$D/corpus/$t/$file")
    jq --arg c "$cls" --arg f "$file" --arg n "$stamp" --argjson w "$when" --argjson s "$start" \
      '. + {($c): {night: $n, input: $f, utc: ($w | todate), seconds_into_run: ([($w - $s), 0] | max)}}' "$state" |
      write_atomic "$state"
  done <"$reached"
}

is_parser() { [ "$1" = vector_reader ] || [ "$1" = profile_spec ]; }
is_fast() { [[ "$fast_targets" == *" $1 "* ]]; }

# asan_replay T EXE NAMES-FILE: runs each corpus file of T named (one a line)
# once under the ASan build EXE. An input that fails (crash, timeout, OOM,
# leak) is copied to artifacts/T/<kind>-asan-<name>, for triage, and the
# replay goes on with the next. Prints the number of inputs replayed.
asan_replay() {
  local t=$1 exe=$2 names=$3 log="$D/tmp/$1.replay.log" n f
  local -a files=()
  while read -r n; do
    [ -n "$n" ] && [ -f "$D/corpus/$t/$n" ] && files+=("$D/corpus/$t/$n")
  done < <(sort -u "$names")
  mkdir -p "$D/tmp/replay-artifacts"
  local i=0 total=${#files[@]}
  while [ "$i" -lt "$total" ]; do
    local -a chunk=("${files[@]:i:200}")
    if "$exe" -runs=1 -timeout=10 -rss_limit_mb=2048 -artifact_prefix="$D/tmp/replay-artifacts/" \
         "${chunk[@]}" >"$log" 2>&1; then
      i=$((i + ${#chunk[@]}))
      continue
    fi
    # The input that failed: the last one started and not finished; a run
    # that failed after its last input (a leak found at exit) is redone one
    # input at a time.
    local bad last
    last=$(grep -E '^(Running|Executed) ' "$log" | tail -n1 || true)
    case "$last" in
      "Running: "*) bad=${last#Running: } ;;
      *) bad= ;;
    esac
    if [ -z "$bad" ]; then
      for f in "${chunk[@]}"; do
        "$exe" -runs=1 -timeout=10 -rss_limit_mb=2048 -artifact_prefix="$D/tmp/replay-artifacts/" "$f" >"$log" 2>&1 ||
          { replay_finding "$t" "$f" "$log"; }
      done
      i=$((i + ${#chunk[@]}))
      continue
    fi
    replay_finding "$t" "$bad" "$log"
    local j
    for j in "${!chunk[@]}"; do [ "${chunk[$j]}" = "$bad" ] && break; done
    i=$((i + j + 1))
  done
  echo "$total"
}

# replay_finding T INPUT LOG: the input that failed under ASan, as an artifact.
replay_finding() {
  local kind=crash dest
  if grep -q 'ERROR: libFuzzer: timeout' "$3"; then kind=timeout
  elif grep -q 'ERROR: libFuzzer: out-of-memory' "$3"; then kind=oom
  elif grep -q 'ERROR: LeakSanitizer' "$3"; then kind=leak
  fi
  dest="$D/artifacts/$1/$kind-asan-$(basename "$2")"
  cp "$2" "$dest.tmp.$$" && mv -f "$dest.tmp.$$" "$dest"
  echo "   $1: the ASan replay fails on $(basename "$2") ($kind)" >&2
}

new_findings=0
for t in "${targets[@]}"; do
  asan_exe="$build/fuzz/fuzz_$t"
  [ -x "$asan_exe" ] && [ -d "fuzz/corpus/$t" ] || die "unknown target '$t' (no $asan_exe or fuzz/corpus/$t)"
  # exe fuzzes, merges and replays for classes; asan_exe triages (the same
  # binary unless T is fuzzed on the fast build).
  exe=$asan_exe
  if is_fast "$t"; then
    exe="$fast_build/fuzz/fuzz_$t"
    [ -x "$exe" ] || die "no fast build of '$t' ($exe; build the fuzz-fast preset)"
  fi
  if [ -f "$night/targets/$t.json" ]; then
    echo "== nightly: $t already done this night =="
    continue
  fi
  mkdir -p "$D/corpus/$t" "$D/work/$t" "$D/artifacts/$t"
  added="$night/targets/$t.added"
  # An interrupted run's inputs first (a rerun continues where it stopped).
  merge "$t" "$exe" >>"$added"
  secs=$seconds
  if is_parser "$t"; then secs=$parser_seconds; fi
  dict=()
  [ -f "fuzz/$t.dict" ] && dict=(-dict="fuzz/$t.dict")
  # fuzz/<t>.options (fuzz/options.sh), for the fuzzing runs.
  opts_text=$(fuzz_options "$t") || die "bad options file fuzz/$t.options"
  opts=()
  if [ -n "$opts_text" ]; then mapfile -t opts <<<"$opts_text"; fi
  mode=()
  procs=1
  if is_parser "$t"; then
    procs=$parser_procs
  elif [ "$fork" -gt 0 ]; then
    mode=(-fork="$fork" -ignore_crashes=1 -ignore_timeouts=1 -ignore_ooms=1)
  fi
  before=$(find "$D/corpus/$t" -type f | wc -l)
  how="fork ${fork}"
  [ ${#mode[@]} -gt 0 ] || how="$procs process(es)"
  echo "== nightly: $t for ${secs}s (corpus $before inputs, $how) =="
  log="$night/logs/$t.log"
  start=$(date +%s)
  # A parser target runs in rounds until it has QUADCHECK_NIGHTLY_PARSER_EXECS
  # executions: after each round below the budget, another round of the time
  # the rest needs at the round's own execs/s (plus 10%), never past
  # QUADCHECK_NIGHTLY_PARSER_MAX_SECONDS in all. Other targets: one round.
  execs=0
  round=0
  : >"$log"
  while :; do
    round=$((round + 1))
    rstart=$(date +%s)
    # $procs processes side by side (1 unless a parser target), each writing
    # its new inputs into work/T; rc is the first non-zero exit status.
    pids=()
    for w in $(seq 1 "$procs"); do
      ASAN_OPTIONS=$fuzz_asan "$exe" "${mode[@]}" -max_total_time="$secs" -timeout=10 -rss_limit_mb=2048 \
        -print_final_stats=1 -artifact_prefix="$D/artifacts/$t/" "${dict[@]}" "${opts[@]}" \
        "$D/work/$t" "$D/corpus/$t" "fuzz/corpus/$t" >"$log.round.$w" 2>&1 &
      pids+=($!)
    done
    rc=0
    for p in "${pids[@]}"; do
      set +e
      wait "$p"
      prc=$?
      set -e
      [ "$rc" -ne 0 ] || rc=$prc
    done
    relapsed=$(( $(date +%s) - rstart ))
    # The round's executions: per process, its last status line "#N ..." (one
    # process or fork mode), summed over the processes.
    rexecs=0
    for w in $(seq 1 "$procs"); do
      n=$(grep -oE '^#[0-9]+' "$log.round.$w" | tr -d '#' | sort -n | tail -n1 || true)
      rexecs=$((rexecs + ${n:-0}))
      { echo "== round $round, process $w of $procs: ${secs}s asked, ${relapsed}s, ${n:-0} executions =="
        cat "$log.round.$w"; } >>"$log"
      rm -f "$log.round.$w"
    done
    execs=$((execs + rexecs))
    is_parser "$t" || break
    [ ${#mode[@]} -gt 0 ] || [ "$rc" -eq 0 ] || break  # a process stops at a finding
    [ "$execs" -lt "$parser_execs" ] || break
    spent=$(( $(date +%s) - start ))
    [ "$spent" -lt "$parser_max_seconds" ] && [ "$rexecs" -gt 0 ] || break
    rate=$(( rexecs / (relapsed > 0 ? relapsed : 1) ))
    [ "$rate" -gt 0 ] || rate=1
    secs=$(( (parser_execs - execs) * 11 / 10 / rate + 1 ))
    [ "$secs" -le $((parser_max_seconds - spent)) ] || secs=$((parser_max_seconds - spent))
    echo "   $t: $execs of $parser_execs executions after round $round; another ${secs}s"
  done
  elapsed=$(( $(date +%s) - start ))
  merge "$t" "$exe" >>"$added"
  after=$(find "$D/corpus/$t" -type f | wc -l)
  # The first night replays the whole corpus for classes; later nights the new inputs.
  if [ ! -f "$D/classes/$t.json" ]; then (cd "$D/corpus/$t" && ls) >"$D/tmp/$t.names"; else sort -u "$added" >"$D/tmp/$t.names"; fi
  classes "$t" "$exe" "$D/tmp/$t.names" "$start"
  replay=null
  if is_fast "$t"; then
    # Every input the night added (on a continued night: all of its runs'),
    # under ASan; its failures join the night's findings.
    rn=$(asan_replay "$t" "$asan_exe" "$added")
    replay=$(jq -cn --arg b "$build" --argjson n "$rn" --argjson f "$(ls "$D/artifacts/$t" | grep -c -- '-asan-' || true)" \
      '{build: ($b | sub(".*/"; "")), inputs: $n, failures: $f}')
    echo "   $t: $rn input(s) replayed under ASan ($asan_exe)"
  fi
  findings=$(triage "$t" "$asan_exe" | jq -s '.')
  n_new=$(echo "$findings" | jq '[.[] | select(.new)] | length')
  new_findings=$((new_findings + n_new))
  # Coverage and features: the highest of the status lines "#N ... cov: C ft: F"
  # (one process) or "#N: cov: C ft: F" (fork mode), over rounds and processes
  # (with several processes: one process's count, not their union).
  status=$(grep -E '^#[0-9]+.*cov: [0-9]+ ft: [0-9]+' "$log" || true)
  cov=$(echo "$status" | sed -nE 's/.*cov: ([0-9]+).*/\1/p' | sort -n | tail -n1)
  ft=$(echo "$status" | sed -nE 's/.*ft: ([0-9]+).*/\1/p' | sort -n | tail -n1)
  budget=null
  if is_parser "$t"; then budget=$parser_execs; fi
  jq -n --arg t "$t" --argjson rc "$rc" --argjson secs "$elapsed" --argjson execs "${execs:-0}" \
    --argjson cov "${cov:-0}" --argjson ft "${ft:-0}" --argjson before "$before" --argjson after "$after" \
    --argjson fork "$( [ ${#mode[@]} -gt 0 ] && echo "$fork" || echo 0)" --argjson procs "$procs" --argjson budget "$budget" --argjson findings "$findings" \
    --arg fuzzed "$(basename "$(dirname "$(dirname "$exe")")")" --argjson replay "$replay" \
    --argjson classes "$(cat "$D/classes/$t.json")" --arg stamp "$stamp" '
    {target: $t, exit_status: $rc, seconds: $secs, executions: $execs,
     execs_per_sec: (if $secs > 0 then ($execs / $secs | floor) else $execs end),
     coverage: $cov, features: $ft, corpus_before: $before, corpus_after: $after, fork: $fork, processes: $procs,
     parser_budget_execs: $budget,
     parser_budget_met: (if $budget == null then null else $execs >= $budget end),
     fuzzed_build: $fuzzed, asan_replay: $replay,
     new_findings: [$findings[] | select(.new)], duplicate_findings: [$findings[] | select(.new | not)],
     classes: ($classes | to_entries | map(.value + {class: .key, new_tonight: (.value.night == $stamp)}))}' |
    write_atomic "$night/targets/$t.json"
  echo "   $t: $(jq -r '"\(.executions) executions, \(.execs_per_sec)/s, cov \(.coverage), ft \(.features), corpus \(.corpus_before) -> \(.corpus_after), \(.new_findings | length) new finding(s)"' "$night/targets/$t.json")"
done

# The night's summary: every target done this night (also those of a run
# that was interrupted and continued).
jq -s --arg stamp "$stamp" '{night: $stamp, targets: .}' "$night"/targets/*.json | write_atomic "$night/summary.json"
jq -r '
  "# Nightly fuzzing, night \(.night)\n",
  "| target | seconds | executions | execs/s | coverage | features | corpus | new findings | classes reached |",
  "|---|---|---|---|---|---|---|---|---|",
  (.targets[] | "| `\(.target)` | \(.seconds) | \(.executions)\(if .parser_budget_met == false then " (below the \(.parser_budget_execs) budget)" else "" end) | \(.execs_per_sec) | \(.coverage) | \(.features) | \(.corpus_before) -> \(.corpus_after) | \(.new_findings | length) | \(.classes | length) |"),
  "",
  (.targets[] | select((.new_findings | length) > 0) |
    "## New findings of `\(.target)`\n", (.target as $t | .new_findings[] | "- `\(.id)` \(.kind): `\(.check)` (regressions/\($t)/inputs/\(.id))"), ""),
  (.targets[] | select((.classes | length) > 0) |
    "## Divergence classes of `\(.target)`: first reached\n",
    "| class | night | UTC | seconds into the run | input |", "|---|---|---|---|---|",
    (.classes | sort_by(.utc)[] | "| \(.class)\(if .new_tonight then " (new)" else "" end) | \(.night) | \(.utc) | \(.seconds_into_run) | \(.input) |"), "")
' "$night/summary.json" | write_atomic "$night/summary.md"
rm -f "$D/current"
echo "== nightly: summary $night/summary.md =="
if [ "$new_findings" -gt 0 ]; then
  echo "nightly: $new_findings NEW finding(s); regression inputs and notes under $regressions/<target>/"
  exit 1
fi
echo "nightly: no new finding"
