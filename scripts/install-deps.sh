#!/usr/bin/env bash
# Installs every build and test dependency of quadcheck from Debian's packages.
# Debian bookworm, run as root (or with sudo). Safe to run again.
set -euo pipefail
packages=(
  build-essential cmake ninja-build pkg-config git
  clang-14 libclang-rt-14-dev llvm-14        # fuzz preset: libFuzzer, sanitizers
  libgtest-dev libgmock-dev                  # unit tests (GoogleTest)
  libbenchmark-dev                           # bench/ (Google Benchmark)
  libhwy-dev                                 # core/ batch model (Highway SIMD, runtime dispatch)
  librapidcheck-dev                          # proptests/ (RapidCheck)
  libboost-dev libgmp-dev libmpfr-dev        # oracle/ (Boost.Multiprecision)
  libglm-dev                                 # core/ vector types
  libcli11-dev                               # cli/ (CLI11)
  nlohmann-json3-dev                         # vectors/ (JSON Lines)
  libssl-dev                                 # vectors/ (SHA-256 digest of vector files)
  libtomlplusplus-dev                        # gate/ (gate policy files, TOML)
  libz3-dev                                  # solver/ (z3 C++ API, QF_FP)
  python3                                    # hw/ tests (hw/pynq, compare.py), tests/matrix/compare.py; configure fails without it
  tcl                                        # hw/ tests: tclsh runs csim.tcl in the vitis_hls stand-in
  jq zip unzip                               # scripts/nightly.sh (summaries), fuzz/ossfuzz_test.sh (seed zips)
  python3-matplotlib                         # reports/plot (the plots of report, campaign, sweep)
  chromium                                   # tests/reports: the report page in a headless browser
)
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ "${#missing[@]}" -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages already installed"
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "install-deps: done"
