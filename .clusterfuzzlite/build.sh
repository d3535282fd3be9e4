#!/usr/bin/env bash
# OSS-Fuzz / ClusterFuzzLite build script (docs/fuzzing.md, "Scale-out").
# Builds every fuzz target with the engine's compilers and flags and puts
# into $OUT, per target fuzz_<name>: the binary, its seed corpus
# (fuzz_<name>_seed_corpus.zip: fuzz/corpus/<name> and the kept regression
# inputs), its dictionary (fuzz_<name>.dict) and its libFuzzer options
# (fuzz_<name>.options) when there are.
# Inputs (OSS-Fuzz's contract): $CC $CXX $CFLAGS $CXXFLAGS $LIB_FUZZING_ENGINE
# $OUT, and $SRC/quadcheck or the directory above this script as the source;
# $WORK (optional) holds the build tree.
#   CC=clang-14 CXX=clang++-14 CFLAGS=... CXXFLAGS="-fsanitize=address,fuzzer-no-link" \
#   LIB_FUZZING_ENGINE=-fsanitize=fuzzer OUT=/tmp/out bash .clusterfuzzlite/build.sh
set -euo pipefail
for v in CC CXX LIB_FUZZING_ENGINE OUT; do
  if [ -z "${!v:-}" ]; then echo "build.sh: \$$v is not set (OSS-Fuzz sets it)" >&2; exit 2; fi
done
src=$(cd "$(dirname "$0")/.." && pwd)
work=${WORK:-$(mktemp -d)}/quadcheck-build
mkdir -p "$OUT"
cmake -S "$src" -B "$work" -G Ninja \
  -DCMAKE_C_COMPILER="$CC" -DCMAKE_CXX_COMPILER="$CXX" \
  -DCMAKE_C_FLAGS="${CFLAGS:-}" -DCMAKE_CXX_FLAGS="${CXXFLAGS:-}" \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo -DQUADCHECK_FUZZ_ENGINE="$LIB_FUZZING_ENGINE" \
  -DQUADCHECK_BUILD_TESTS=ON -DQUADCHECK_BUILD_BENCH=OFF -DQUADCHECK_WERROR=OFF
cmake --build "$work" --target quadcheck_fuzzers -j "$(nproc)"
zipdir() {  # zipdir ZIP DIR...: the regular files of each DIR, flat
  local zip=$1 d
  shift
  rm -f "$zip"
  for d in "$@"; do
    [ -d "$d" ] || continue
    (cd "$d" && find . -maxdepth 1 -type f -print0 | xargs -0r zip -q -j "$zip")
  done
}
for exe in "$work"/fuzz/fuzz_*; do
  [ -x "$exe" ] && [ -f "$exe" ] || continue
  name=$(basename "$exe"); name=${name#fuzz_}
  [ -d "$src/fuzz/corpus/$name" ] || continue  # fuzz_make_corpus is a tool, not a target
  [ "$name" = nightly_selftest ] && continue   # planted failures: the nightly job's test only
  cp "$exe" "$OUT/fuzz_$name"
  zipdir "$OUT/fuzz_${name}_seed_corpus.zip" "$src/fuzz/corpus/$name" "$src/fuzz/regressions/$name/inputs"
  if [ -f "$src/fuzz/$name.dict" ]; then cp "$src/fuzz/$name.dict" "$OUT/fuzz_$name.dict"; fi
  if [ -f "$src/fuzz/$name.options" ]; then cp "$src/fuzz/$name.options" "$OUT/fuzz_$name.options"; fi
done
echo "build.sh: $(find "$OUT" -maxdepth 1 -type f -name 'fuzz_*' ! -name '*.*' | wc -l) fuzz targets in $OUT"
