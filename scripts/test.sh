#!/usr/bin/env bash
# Installs the dependencies, builds quadcheck and runs every test.
#   bash scripts/test.sh            # release, clang, matrix, sanitizer and fuzz builds; every ctest label but nightly
# QUADCHECK_SCALE=100 raises the case counts of property and fuzz-replay tests.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
jobs=$(nproc)
# The release build (g++ -O3) is the matrix reference (label matrix,
# docs/builds.md); CI compares the clang preset (clang -O3) and g++ -O0 with
# it. scripts/nightly-tests.sh runs all six configurations, the tsan preset
# and the label nightly.
matrix_configs=${QUADCHECK_MATRIX_CONFIGS:-gcc-O0}
cmake --preset release -DQUADCHECK_MATRIX_REFERENCE=ON \
  -DQUADCHECK_MATRIX_BUILDS="clang=$PWD/build/clang;${matrix_configs// /;}" >/dev/null
cmake --build --preset release -j "$jobs"
# clang 14, the whole tree with -Werror (a matrix point too; its own ctest run
# is in scripts/nightly-tests.sh), and the compiler/flags matrix: the
# `quadcheck` command alone in each extra configuration.
cmake --preset clang >/dev/null
cmake --build --preset clang -j "$jobs"
# shellcheck disable=SC2086
QUADCHECK_MATRIX_JOBS="$jobs" bash scripts/matrix.sh build $matrix_configs
# Sanitizer build of the parts that read files and the core: bad input must
# never crash, and the core has no undefined behaviour of its own.
cmake --preset asan-ubsan >/dev/null
cmake --build --preset asan-ubsan -j "$jobs"
# Fuzz smoke: the fuzz preset (clang 14, libFuzzer, ASan + UBSan) and ~15 s
# per target through the nightly script (docs/fuzzing.md); a finding fails
# the run. The seed corpora also replay in both builds above (label fuzz).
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
echo "== ctest: asan-ubsan (label unit) =="
ctest --preset asan-ubsan -j "$jobs" -L unit || status=1
exit $status
