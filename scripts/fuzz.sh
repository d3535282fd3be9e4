#!/usr/bin/env bash
# The nightly fuzzing job (docs/fuzzing.md): installs the dependencies, builds
# the `fuzz` preset (clang 14, libFuzzer, ASan + UBSan) into build/fuzz, then
# runs every fuzz target for QUADCHECK_FUZZ_SECONDS seconds on a work copy of
# its seed corpus.
#
#   bash scripts/fuzz.sh                          # every target, 60 s each
#   QUADCHECK_FUZZ_SECONDS=600 bash scripts/fuzz.sh kernel_diff oracle_judge
#
# Environment:
#   QUADCHECK_FUZZ_SECONDS  seconds per target (-max_total_time), default 60
#   QUADCHECK_FUZZ_JOBS     build parallelism, default 1 (a shared machine)
#   QUADCHECK_FUZZ_OUT      output root, default out/fuzz
# Output, per target, under out/fuzz/<name>/: corpus/ (the work copy: the
# seeds plus what the run found interesting), log.txt (libFuzzer's output),
# and any crash-*/leak-*/timeout-*/oom-* input (those of an earlier run are
# moved to previous/). The checked-in corpus fuzz/corpus/<name>/ is never
# written.
# Exit status: 0 when no target found anything, 1 when one did (the
# reproducer command is printed), 2 on a build or set-up failure.
set -euo pipefail
cd "$(dirname "$0")/.."
source fuzz/options.sh

seconds=${QUADCHECK_FUZZ_SECONDS:-60}
jobs=${QUADCHECK_FUZZ_JOBS:-1}
out_root=${QUADCHECK_FUZZ_OUT:-out/fuzz}
all_targets=(vector_reader kernel_diff oracle_judge profile_spec)
if [ "$#" -gt 0 ]; then targets=("$@"); else targets=("${all_targets[@]}"); fi

bash scripts/install-deps.sh
echo "== fuzz: configure and build the fuzz preset (build/fuzz, -j$jobs) =="
cmake --preset fuzz >/dev/null || exit 2
cmake --build --preset fuzz -j "$jobs" || exit 2

# UBSan and ASan must abort (libFuzzer then saves the input); the build has
# -fno-sanitize-recover=all, the options make the reports complete. A 64 MB
# quarantine (ASan's default is 256 MB) keeps the RSS of a long run far from
# -rss_limit_mb: with the default, oracle_judge passed 1 GB in 4 minutes
# and kept growing; with 16 MB it stayed near 160 MB (docs/fuzzing.md).
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
export ASAN_OPTIONS=${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1:quarantine_size_mb=64}

found=0
for name in "${targets[@]}"; do
  exe="build/fuzz/fuzz/fuzz_$name"
  seeds="fuzz/corpus/$name"
  if [ ! -x "$exe" ] || [ ! -d "$seeds" ]; then
    echo "fuzz: unknown target '$name' (have: ${all_targets[*]})" >&2
    exit 2
  fi
  dir="$out_root/$name"
  rm -rf "$dir/corpus"
  mkdir -p "$dir/corpus"
  # Findings of an earlier run are kept aside, not reported again.
  for old in "$dir"/crash-* "$dir"/leak-* "$dir"/timeout-* "$dir"/oom-*; do
    if [ -f "$old" ]; then mkdir -p "$dir/previous" && mv "$old" "$dir/previous/"; fi
  done
  cp "$seeds"/* "$dir/corpus/"
  dict=()
  if [ -f "fuzz/$name.dict" ]; then dict=(-dict="fuzz/$name.dict"); fi
  opts_text=$(fuzz_options "$name") || exit 2  # fuzz/<name>.options (fuzz/options.sh)
  opts=()
  if [ -n "$opts_text" ]; then mapfile -t opts <<<"$opts_text"; fi
  echo "== fuzz: $name for ${seconds}s ($(ls "$dir/corpus" | wc -l) seed inputs${dict:+, dictionary fuzz/$name.dict}) =="
  start=$(date +%s)
  set +e
  # -print_final_stats gives execs/s; progress lines (#N ... exec/s) go to the log
  # and, every ~10 s, a summary line to the terminal.
  "$exe" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="$dir/" "${dict[@]}" "${opts[@]}" "$dir/corpus" >"$dir/log.txt" 2>&1 &
  pid=$!
  tick=0
  while kill -0 "$pid" 2>/dev/null; do
    sleep 1
    tick=$((tick + 1))
    if [ $((tick % 10)) -eq 0 ]; then
      line=$(grep -E '^#[0-9]+' "$dir/log.txt" | tail -n 1 || true)
      if kill -0 "$pid" 2>/dev/null && [ -n "$line" ]; then
        echo "  [$name ${tick}s] $line"
      fi
    fi
  done
  wait "$pid"
  rc=$?
  set -e
  stats=$(grep -E '^stat::(number_of_executed_units|average_exec_per_sec|new_units_added|peak_rss_mb)' "$dir/log.txt" |
          sed 's/^stat:://' | tr -s ' ' | tr '\n' ' ' || true)
  crashes=$(find "$dir" -maxdepth 1 -type f \( -name 'crash-*' -o -name 'leak-*' -o -name 'timeout-*' -o -name 'oom-*' \) | sort)
  if [ "$rc" -ne 0 ] || [ -n "$crashes" ]; then
    found=1
    echo "!! fuzz: $name FAILED (exit $rc) after $(($(date +%s) - start))s: $stats"
    grep -E 'PROPERTY FAILED|ERROR: (AddressSanitizer|LeakSanitizer|libFuzzer)|runtime error:' "$dir/log.txt" | head -n 5 | sed 's/^/   /' || true
    echo "   log: $dir/log.txt"
    for c in $crashes; do
      echo "   reproduce: $exe $c"
      echo "   (replay build: build/<dir>/fuzz/fuzz_$name $c; keep it as fuzz/corpus/$name/regression-<what> once fixed)"
    done
  else
    echo "   ok: $name, $(($(date +%s) - start))s: $stats"
  fi
done

if [ "$found" -ne 0 ]; then
  echo "fuzz: FINDINGS (see above); inputs are under $out_root/<name>/"
  exit 1
fi
echo "fuzz: no findings in ${#targets[@]} target(s), ${seconds}s each"
