# fuzz/options.sh - sourced by scripts/fuzz.sh and scripts/nightly.sh.
#
#   fuzz_options NAME
#
# prints the libFuzzer flags of fuzz/NAME.options, one per line
# (-key=value), or nothing when the target has no options file. The file is
# in OSS-Fuzz's format, which OSS-Fuzz and ClusterFuzzLite read themselves
# from $OUT/fuzz_NAME.options (.clusterfuzzlite/build.sh copies it there):
# "[libfuzzer]", then "key = value" lines; blank lines and lines starting
# with # or ; are comments. Any other line, or a key outside [libfuzzer],
# is an error naming the file and line (status 2).
fuzz_options() {
  local file
  file="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/$1.options"
  [ -f "$file" ] || return 0
  awk -v file="$file" '
    { sub(/\r$/, "") }
    /^[ \t]*([#;].*)?$/ { next }
    /^[ \t]*\[[A-Za-z_]+\][ \t]*$/ { gsub(/[ \t\[\]]/, ""); section = $0; next }
    /^[ \t]*[A-Za-z_]+[ \t]*=[ \t]*[^ \t]+[ \t]*$/ {
      if (section != "libfuzzer") { printf "%s:%d: \"%s\" is not in a [libfuzzer] section\n", file, NR, $0 > "/dev/stderr"; bad = 1; exit 2 }
      line = $0; gsub(/[ \t]/, "", line); i = index(line, "=")
      print "-" substr(line, 1, i - 1) "=" substr(line, i + 1); next
    }
    { printf "%s:%d: not \"key = value\": \"%s\"\n", file, NR, $0 > "/dev/stderr"; bad = 1; exit 2 }
  ' "$file"
}
