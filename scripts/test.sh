#!/usr/bin/env bash
# Installs the dependencies, builds quadcheck and runs every test.
#   bash scripts/test.sh            # release, sanitizer/fuzz, clang and g++ -O0 builds; every ctest label but nightly
# QUADCHECK_SCALE=100 raises the case counts of property and fuzz-replay tests.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
jobs=$(nproc)
# Four builds, each with its own job (docs/builds.md, "CI cost"):
# - release (g++ -O3, every target): the tests, and the matrix reference;
# - fuzz (clang 14, libFuzzer coverage, ASan + UBSan, -Werror, every target
#   but the benchmarks): the sanitizer run of label unit, the fuzz smoke, and
#   the proof that the whole tree builds with clang;
# - clang (clang -O3) and g++ -O0: the `quadcheck` command alone (clang also
#   the benchmarks), as points of the compiler/flags matrix (label matrix).
# scripts/nightly-tests.sh builds the rest: all six matrix configurations,
# clang's whole tree and its tests, asan-ubsan (g++), tsan, and the label
# nightly.
matrix_configs=${QUADCHECK_MATRIX_CONFIGS:-gcc-O0}
cmake --preset release -DQUADCHECK_MATRIX_REFERENCE=ON \
  -DQUADCHECK_MATRIX_BUILDS="clang=$PWD/build/clang;${matrix_configs// /;}" >/dev/null
cmake --build --preset release -j "$jobs"
cmake --preset clang >/dev/null
cmake --build --preset clang -j "$jobs" --target quadcheck quadcheck_benches
# shellcheck disable=SC2086
QUADCHECK_MATRIX_JOBS="$jobs" bash scripts/matrix.sh build $matrix_configs
# The sanitizer build of every test and fuzzer: bad input must never crash,
# and the core has no undefined behaviour of its own.
cmake --preset fuzz >/dev/null
cmake --build build/fuzz -j "$jobs"
# Fuzz smoke: ~15 s per target through the nightly script (docs/fuzzing.md);
# a finding fails the run. The seed corpora also replay as tests (label fuzz).
fuzz_status=0
echo "== fuzz smoke: scripts/fuzz.sh, ${QUADCHECK_FUZZ_SMOKE_SECONDS:-15} s per target =="
QUADCHECK_FUZZ_SECONDS="${QUADCHECK_FUZZ_SMOKE_SECONDS:-15}" QUADCHECK_FUZZ_JOBS="$jobs" \
  QUADCHECK_FUZZ_OUT=out/fuzz-smoke bash scripts/fuzz.sh || fuzz_status=1
status=0
if [ "$fuzz_status" -ne 0 ]; then status=1; fi
# Label `nightly` marks the slow suites (the nightly job runs them with
# `ctest --preset release -L nightly`); every other label runs here.
echo "== ctest: release (every label but nightly) =="
ctest --preset release -j "$jobs" -LE nightly || status=1
# The exhaustive 2^32 sweeps (label exhaustive) run in the release build
# above; under the sanitizers they run in the nightly job (asan-ubsan).
echo "== ctest: fuzz preset, clang ASan + UBSan (label unit but exhaustive) =="
ctest --test-dir build/fuzz --output-on-failure -j "$jobs" -L unit -LE 'exhaustive|nightly' || status=1
exit $status
