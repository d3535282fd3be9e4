#!/usr/bin/env bash
# Installs the dependencies, builds quadcheck and runs the main job on its
# built-in default: the verification campaign (see README).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)" --target quadcheck
exec build/release/cli/quadcheck campaign --out-dir out/campaign "$@"
