#!/usr/bin/env bash
# The nightly job's tests: what CI leaves out for time (docs/builds.md).
#   bash scripts/nightly-tests.sh
# Builds release and clang's whole tree, the clang Debug preset (every
# target, -Werror; built, not tested), all six compiler/flags matrix
# configurations, the asan-ubsan (g++) and ThreadSanitizer presets; runs the
# clang build's tests (every label but nightly), asan-ubsan's label unit
# (the exhaustive sweeps included), the labels matrix and tsan, and the label
# nightly (mutation run, solver suites, OSS-Fuzz build), and in the fuzz
# and fuzz-fast builds the nightly fuzzing job's own test (label
# nightly-fuzz). Fuzzing itself is scripts/nightly.sh (docs/fuzzing.md).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
jobs=$(nproc)
configs="gcc-O0 gcc-O2 gcc-O3-native clang-O0 clang-O2 clang-O3-native"
cmake --preset release -DQUADCHECK_MATRIX_REFERENCE=ON \
  -DQUADCHECK_MATRIX_BUILDS="clang=$PWD/build/clang;${configs// /;}" >/dev/null
cmake --build --preset release -j "$jobs"
cmake --preset clang >/dev/null
cmake --build --preset clang -j "$jobs"
cmake --preset clang-debug >/dev/null
cmake --build --preset clang-debug -j "$jobs"
# shellcheck disable=SC2086
QUADCHECK_MATRIX_JOBS="$jobs" bash scripts/matrix.sh build $configs
cmake --preset asan-ubsan >/dev/null
cmake --build --preset asan-ubsan -j "$jobs"
cmake --preset tsan >/dev/null
cmake --build --preset tsan -j "$jobs"
# The libFuzzer builds (ASan + UBSan, and UBSan only) for the nightly
# fuzzing job's own test, fuzz/nightly_test.sh (registered in the fuzz
# build only: it needs both).
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz -j "$jobs"
cmake --preset fuzz-fast >/dev/null
cmake --build --preset fuzz-fast -j "$jobs"
status=0
echo "== ctest: release, labels matrix and nightly =="
ctest --preset release -j "$jobs" -L 'matrix|nightly' || status=1
echo "== ctest: clang (the same tests as release) =="
ctest --preset clang -j "$jobs" -LE nightly || status=1
echo "== ctest: asan-ubsan, g++ (label unit, the exhaustive sweeps included) =="
ctest --preset asan-ubsan -j "$jobs" -L unit || status=1
echo "== ctest: tsan (label tsan) =="
ctest --preset tsan -j "$jobs" || status=1
echo "== ctest: fuzz, the nightly fuzzing job's test (label nightly-fuzz) =="
ctest --preset fuzz -L nightly-fuzz || status=1
exit $status
