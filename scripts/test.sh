#!/usr/bin/env bash
# Installs the dependencies, builds quadcheck and runs every test.
#   bash scripts/test.sh            # release build, all ctest labels
# QUADCHECK_SCALE=100 raises the case counts of property and fuzz-replay tests.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
jobs=$(nproc)
cmake --preset release >/dev/null
cmake --build --preset release -j "$jobs"
# Sanitizer build of the parts that read files and the core: bad input must
# never crash, and the core has no undefined behaviour of its own.
cmake --preset asan-ubsan >/dev/null
cmake --build --preset asan-ubsan -j "$jobs"
status=0
echo "== ctest: release (all labels) =="
ctest --preset release -j "$jobs" || status=1
echo "== ctest: asan-ubsan (label unit) =="
ctest --preset asan-ubsan -j "$jobs" -L unit || status=1
exit $status
