#!/usr/bin/env bash
# Compiler/flags matrix (docs/builds.md): the model's words, the oracle's
# words and the judgements must be the same bytes whatever compiler and flags
# built quadcheck. The reference is the build whose ctest runs label `matrix`
# (the release preset, g++ -O3); every other build compares with it.
#   bash scripts/matrix.sh build [CFG...]       build the `quadcheck` command alone in
#                                               build/matrix/CFG (default: every CFG below)
#   bash scripts/matrix.sh outputs QUADCHECK DIR [VECTORS_DIR]
#                                               write every compared file of one build to DIR
#   bash scripts/matrix.sh check QUADCHECK NAME REF_DIR DIR
#                                               outputs of build NAME, compared with REF_DIR
# CFG is COMPILER-FLAGS: gcc | clang, O0 | O2 | O3-native (-O3 -march=native).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
all_configs="gcc-O0 gcc-O2 gcc-O3-native clang-O0 clang-O2 clang-O3-native"
# The vector sets compared, NAME:ARGUMENTS OF `quadcheck gen` (one entry per set).
sets=("default:")
sets+=("gate:--set gate")
export SOURCE_DATE_EPOCH=0  # the vector files' header date

presets() {  # the profile presets, as `quadcheck eval --help` lists them
  "$1" eval --help | sed -n '/^Profile presets/,/^[A-Z]/s/^  \([a-z0-9-]*\): .*/\1/p'
}

build() {
  local cfgs=("$@")
  [ ${#cfgs[@]} -gt 0 ] || read -r -a cfgs <<<"$all_configs"
  for cfg in "${cfgs[@]}"; do
    local cxx flags
    case "${cfg%%-*}" in
      gcc) cxx=g++ ;; clang) cxx=clang++-14 ;;
      *) echo "matrix.sh: unknown compiler in $cfg" >&2; exit 2 ;;
    esac
    case "${cfg#*-}" in
      O0) flags="-O0" ;; O2) flags="-O2" ;; O3-native) flags="-O3 -march=native" ;;
      *) echo "matrix.sh: unknown flags in $cfg" >&2; exit 2 ;;
    esac
    echo "== matrix build $cfg: $cxx $flags =="
    cmake -S "$root" -B "$root/build/matrix/$cfg" -G Ninja -DCMAKE_BUILD_TYPE= \
      -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_CXX_FLAGS="$flags" -DQUADCHECK_WERROR=ON \
      -DQUADCHECK_BUILD_TESTS=OFF -DQUADCHECK_BUILD_BENCH=OFF >/dev/null
    cmake --build "$root/build/matrix/$cfg" --target quadcheck -j "${QUADCHECK_MATRIX_JOBS:-$(nproc)}"
  done
}

# outputs QUADCHECK DIR [VECTORS_DIR]: every set as this build generates it
# (SET.gen.jsonl); then, on the vectors of VECTORS_DIR (default: its own), for
# every preset: core words, oracle words, judgement lines and summary. Relative
# paths, so the summaries' file names agree.
outputs() {
  local q vdir
  q=$(realpath "$1")
  mkdir -p "$2"
  vdir=$(realpath "${3:-$2}")
  cd "$2"
  for entry in "${sets[@]}"; do
    local set=${entry%%:*} args=${entry#*:}
    # shellcheck disable=SC2086
    "$q" gen -o "$set.gen.jsonl" $args >/dev/null
    cp "$vdir/$set.gen.jsonl" "$set.vectors.jsonl"
    for p in $(presets "$q"); do
      "$q" eval -i "$set.vectors.jsonl" -o "$set.$p.core.jsonl" -p "$p" >/dev/null
      "$q" eval -b oracle -i "$set.vectors.jsonl" -o "$set.$p.oracle.jsonl" -p "$p" >/dev/null
      "$q" judge -i "$set.vectors.jsonl" -r "$set.$p.core.jsonl" -o "$set.$p.judge.jsonl" -p "$p" >/dev/null
    done
  done
}

check() {
  local q=$1 name=$2 ref=$3 dir=$4
  if [ ! -x "$q" ]; then
    echo "matrix: no build $name ($q): run 'bash scripts/matrix.sh build $name' first" >&2
    exit 1
  fi
  rm -rf "$dir"
  (outputs "$q" "$dir" "$ref")
  python3 "$root/tests/matrix/compare.py" "$ref" reference "$dir" "$name"
}

cmd=${1:-}
shift || true
case "$cmd" in
  build) build "$@" ;;
  outputs) outputs "$@" ;;
  check) check "$@" ;;
  *) sed -n '2,14p' "$0" >&2; exit 2 ;;
esac
