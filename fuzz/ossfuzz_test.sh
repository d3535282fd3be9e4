#!/usr/bin/env bash
# fuzz/ossfuzz_test.sh - the test of .clusterfuzzlite/build.sh (ctest
# fuzz_ossfuzz_build, labels fuzz, nightly, ossfuzz): runs it as OSS-Fuzz
# would, with $CC $CXX $CFLAGS $CXXFLAGS $LIB_FUZZING_ENGINE $OUT $WORK set
# (clang 14, AddressSanitizer, libFuzzer), then checks that $OUT holds every
# fuzz target with its seed corpus zip, that each binary runs its seeds
# (-runs=0) and fuzzes for a few hundred runs, and that the dictionaries and
# options files came.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
for tool in clang-14 clang++-14 unzip zip; do
  command -v "$tool" >/dev/null || { echo "FAIL: $tool is missing (bash scripts/install-deps.sh)" >&2; exit 1; }
done
T=$(mktemp -d "${TMPDIR:-/tmp}/quadcheck-ossfuzz-test.XXXXXX")
trap 'rm -rf "$T"' EXIT
flags="-O1 -fno-omit-frame-pointer -gline-tables-only -fsanitize=address -fsanitize-address-use-after-scope -fsanitize=fuzzer-no-link"
CC=clang-14 CXX=clang++-14 CFLAGS="$flags" CXXFLAGS="$flags" LIB_FUZZING_ENGINE=-fsanitize=fuzzer \
  OUT="$T/out" WORK="$T/work" SRC="$here" bash "$here/.clusterfuzzlite/build.sh"
fail() { echo "FAIL: $*" >&2; exit 1; }
n=0
for c in "$here"/fuzz/corpus/*/; do
  name=$(basename "$c")
  [ "$name" = nightly_selftest ] && continue
  exe="$T/out/fuzz_$name"
  [ -x "$exe" ] || fail "no $exe"
  zip="$T/out/fuzz_${name}_seed_corpus.zip"
  [ -s "$zip" ] || fail "no seed corpus $zip"
  mkdir -p "$T/seeds/$name" && unzip -q "$zip" -d "$T/seeds/$name"
  [ "$(ls "$T/seeds/$name" | wc -l)" -ge "$(find "$c" -maxdepth 1 -type f | wc -l)" ] || fail "$zip lacks seeds"
  "$exe" -runs=0 "$T/seeds/$name" >"$T/$name.log" 2>&1 || { cat "$T/$name.log"; fail "$name: the seeds do not replay"; }
  "$exe" -runs=300 -seed=1 "$T/seeds/$name" >"$T/$name.log" 2>&1 || { cat "$T/$name.log"; fail "$name: 300 runs failed"; }
  if [ -f "$here/fuzz/$name.dict" ]; then [ -f "$T/out/fuzz_$name.dict" ] || fail "no dictionary for $name"; fi
  if [ -f "$here/fuzz/$name.options" ]; then cmp -s "$here/fuzz/$name.options" "$T/out/fuzz_$name.options" || fail "no options file for $name"; fi
  n=$((n + 1))
done
[ ! -e "$T/out/fuzz_nightly_selftest" ] || fail "the planted-failure target is in \$OUT"
[ "$n" -ge 4 ] || fail "only $n targets"
echo "PASS: OSS-Fuzz build script: $n targets in \$OUT, seeds replayed"
