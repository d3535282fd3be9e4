#!/usr/bin/env bash
# fuzz/options_test.sh - the test of fuzz/options.sh (ctest
# fuzz_options_script, label unit): every fuzz/*.options file parses into
# -key=value flags, oracle_judge's gives its entropic threshold, a target
# without a file gives nothing, and malformed files fail with status 2 and
# a message naming the file and line.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
fail() { echo "FAIL: $*" >&2; exit 1; }
source "$here/options.sh"

for f in "$here"/*.options; do
  name=$(basename "$f" .options)
  out=$(fuzz_options "$name") || fail "$f does not parse"
  [ -n "$out" ] || fail "$f gives no flag"
  while IFS= read -r flag; do
    [[ $flag =~ ^-[a-z_]+=[^[:space:]]+$ ]] || fail "$f: not a -key=value flag: '$flag'"
  done <<<"$out"
done
[ "$(fuzz_options oracle_judge)" = "-entropic_feature_frequency_threshold=8" ] || fail "oracle_judge: $(fuzz_options oracle_judge)"
[ -z "$(fuzz_options no_such_target)" ] || fail "a target without options gave flags"

T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
cp "$here/options.sh" "$T/"
source "$T/options.sh"
printf '# c\n[libfuzzer]\n\nmax_len = 4096\n; c\nfoo=a=b\n' >"$T/good.options"
[ "$(fuzz_options good | tr '\n' ' ')" = "-max_len=4096 -foo=a=b " ] || fail "good.options: $(fuzz_options good)"
expect_bad() {  # NAME LINE CONTENT
  printf '%b' "$3" >"$T/$1.options"
  set +e
  err=$(fuzz_options "$1" 2>&1 >/dev/null)
  rc=$?
  set -e
  [ "$rc" -eq 2 ] || fail "$1: status $rc, not 2"
  [[ $err == "$T/$1.options:$2: "* ]] || fail "$1: message does not name the file and line $2: $err"
}
expect_bad no_section 1 'max_len = 1\n'
expect_bad other_section 2 '[afl]\nmax_len = 1\n'
expect_bad no_value 2 '[libfuzzer]\nmax_len =\n'
expect_bad two_words 3 '[libfuzzer]\nmax_len = 1\nfoo bar\n'
echo "PASS: fuzz/options.sh"
