#!/usr/bin/env bash
# fuzz/throughput.sh - executions per CPU second of one libFuzzer target
# (docs/fuzzing.md, "Throughput per CPU second").
#
#   bash fuzz/throughput.sh BUILD_DIR TARGET [RUNS] [WARM] [-- LIBFUZZER_FLAGS...]
#   bash fuzz/throughput.sh build/fuzz vector_reader 100000 20000
#   bash fuzz/throughput.sh build/fuzz oracle_judge 8000 2000 -- -entropic=0
#
# On a work copy of the seed corpus (fuzz/corpus/TARGET, or
# QUADCHECK_TP_CORPUS), WARM executions (-seed=1) first grow the corpus past
# its first, expensive phase (every execution adds inputs) and are not
# counted; then RUNS executions (-seed=2) are timed by their user + sys CPU
# time, less that of replaying the grown corpus (-runs=0: start-up and
# corpus load). CPU time, not wall time: the machine is shared. libFuzzer is
# deterministic for a given binary, corpus and seed, so a rerun repeats the
# same inputs. ASAN_OPTIONS defaults to scripts/fuzz.sh's.
# The target's fuzz/<target>.options are passed (as scripts/fuzz.sh and
# scripts/nightly.sh pass them), before LIBFUZZER_FLAGS.
# QUADCHECK_TP_REPEAT=N (default 1) times the RUNS N times, each from the
# same warm corpus, and keeps the least CPU time (on a shared machine the
# other processes only ever slow a run: the same command varied by 2x here).
# Prints: TARGET RUNS CPU_SECONDS EXECS_PER_CPU_SECOND [(median of N: E)]
# (for an even N the median is the slower of the middle two).
# Exit status 2 on a missing binary or corpus, or when the target fails.
set -euo pipefail

if [ "$#" -lt 2 ]; then
  echo "usage: fuzz/throughput.sh BUILD_DIR TARGET [RUNS] [WARM] [-- LIBFUZZER_FLAGS...]" >&2
  exit 2
fi
build=$1 target=$2
shift 2
runs=10000 warm=2000
if [ "$#" -gt 0 ] && [ "$1" != "--" ]; then runs=$1; shift; fi
if [ "$#" -gt 0 ] && [ "$1" != "--" ]; then warm=$1; shift; fi
if [ "$#" -gt 0 ] && [ "$1" = "--" ]; then shift; fi
here=$(cd "$(dirname "$0")" && pwd)
exe=$build/fuzz/fuzz_$target
seeds=${QUADCHECK_TP_CORPUS:-$here/corpus/$target}
if [ ! -x "$exe" ]; then echo "fuzz/throughput.sh: no libFuzzer binary $exe" >&2; exit 2; fi
if [ ! -d "$seeds" ]; then echo "fuzz/throughput.sh: no corpus $seeds" >&2; exit 2; fi
repeat=${QUADCHECK_TP_REPEAT:-1}
for n in "$runs" "$warm" "$repeat"; do
  case $n in ''|*[!0-9]*) echo "fuzz/throughput.sh: RUNS, WARM and QUADCHECK_TP_REPEAT must be counts, got '$n'" >&2; exit 2 ;; esac
done
# The target's own libFuzzer options (fuzz/<target>.options, as the scripts
# pass them) first; flags after -- come later and so win.
source "$here/options.sh"
opts_text=$(fuzz_options "$target") || exit 2
if [ -n "$opts_text" ]; then mapfile -t opts <<<"$opts_text"; set -- "${opts[@]}" "$@"; fi
export ASAN_OPTIONS=${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1:quarantine_size_mb=64}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}

if [ "$repeat" -lt 1 ]; then echo "fuzz/throughput.sh: QUADCHECK_TP_REPEAT must be at least 1" >&2; exit 2; fi

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir "$work/corpus"
cp "$seeds"/* "$work/corpus/"

# cpu_of CMD...: runs CMD (output to $work/log) and prints its user + sys seconds.
cpu_of() {
  local t
  TIMEFORMAT='%U %S'
  if ! t=$( { time "$@" >"$work/log" 2>&1; } 2>&1 ); then
    echo "fuzz/throughput.sh: the target failed: $*" >&2
    tail -20 "$work/log" >&2
    exit 2
  fi
  awk '{ printf "%.3f\n", $1 + $2 }' <<<"$t"
}

if [ "$warm" -gt 0 ]; then cpu_of "$exe" -seed=1 -reload=0 -runs="$warm" "$@" "$work/corpus" >/dev/null; fi
# -runs=N counts the corpus replay too: time N more than the corpus holds.
inputs=$(find "$work/corpus" -type f | wc -l)
cp -r "$work/corpus" "$work/warm"
# Each repeat starts from the same warm corpus, so it executes the same inputs.
results=()
for ((k = 0; k < repeat; k++)); do
  rm -rf "$work/corpus" && cp -r "$work/warm" "$work/corpus"
  base=$(cpu_of "$exe" -seed=2 -runs=0 "$@" "$work/corpus")
  total=$(cpu_of "$exe" -seed=2 -reload=0 -runs=$((runs + inputs)) "$@" "$work/corpus")
  results+=("$(awk -v a="$total" -v b="$base" 'BEGIN { c = a - b; if (c <= 0) c = 0.001; printf "%.3f", c }')")
done
# The least CPU time of the repeats (the other work on the cores only ever adds to it).
printf '%s\n' "${results[@]}" | sort -n | awk -v t="$target" -v n="$runs" -v r="$repeat" '
  { c[NR] = $1 } END { printf "%s %d %.2f %d", t, n, c[1], n / c[1]
                       if (r > 1) printf " (median of %d: %d)", r, n / c[int(r / 2) + 1]; printf "\n" }'
