#!/usr/bin/env bash
# The threaded jobs on small inputs with several threads (label tsan; run
# under ThreadSanitizer by the tsan preset, docs/builds.md). In other builds
# they are a cheap end-to-end check that the results do not depend on the
# thread count.
#   threaded_jobs.sh QUADCHECK WORKDIR JOB      JOB: judge | invsqrt | eval
# (judge runs the error bound on its workers, with both --bound-method values;
# eval runs the batch core on --threads, core::evaluate_batch.)
set -euo pipefail
export SOURCE_DATE_EPOCH=0  # the output headers' date, so files compare byte for byte
q=$1 work=$2 job=$3
rm -rf "$work" && mkdir -p "$work" && cd "$work"
case "$job" in
  judge)
    # A small one-quadric set and a 50-quadric
    # family, so the workers share batches of both kinds.
    "$q" gen -o small.jsonl --family sphere --rays specials --count 60 >/dev/null
    "$q" gen -o fifty.jsonl --family ellipsoid-rotated --count 40 --quads-per-vector 50 >/dev/null
    for set in small fifty; do
      "$q" eval -i $set.jsonl -o $set.core.jsonl >/dev/null
      for method in enclosure running; do
        "$q" judge -i $set.jsonl -r $set.core.jsonl -o $set.$method.t1.jsonl --bound-method $method \
          --threads 1 >/dev/null
        "$q" judge -i $set.jsonl -r $set.core.jsonl -o $set.$method.t4.jsonl --bound-method $method \
          --threads 4 --batch 7 >/dev/null
        cmp $set.$method.t1.jsonl $set.$method.t4.jsonl
      done
    done ;;
  invsqrt)
    # Two binades' worth of inputs around 1 and the NaN / negative end.
    for range in "0x3F000000 0x3F800000" "0xFF7F0000 0xFF810000"; do
      set -- $range
      "$q" invsqrt --begin "$1" --end "$2" --threads 4 --out t4.json >/dev/null
      "$q" invsqrt --begin "$1" --end "$2" --threads 1 --out t1.json >/dev/null
      cmp <(grep -v -e '"seconds"' -e '"threads"' -e '"command"' t1.json) \
          <(grep -v -e '"seconds"' -e '"threads"' -e '"command"' t4.json)
    done ;;
  eval)
    # The batch core splits each block into one share per thread, and runs
    # single-threaded below 32 vectors: 200 and 120 vectors, several
    # profiles, 1 against 2, 3 and 4 threads (uneven shares included).
    "$q" gen -o small.jsonl --family sphere --rays specials --count 200 >/dev/null
    "$q" gen -o fifty.jsonl --family ellipsoid-rotated --count 120 --quads-per-vector 50 >/dev/null
    for set in small fifty; do
      for profile in intended hw-ftz lp64-odd; do
        "$q" eval -i $set.jsonl -o $set.$profile.j1.jsonl --profile $profile --threads 1 >/dev/null
        for j in 2 3 4; do
          "$q" eval -i $set.jsonl -o $set.$profile.j$j.jsonl --profile $profile --threads $j >/dev/null
          cmp $set.$profile.j1.jsonl $set.$profile.j$j.jsonl
        done
      done
      # The scalar engine writes the same words.
      "$q" eval -i $set.jsonl -o $set.scalar.jsonl --engine scalar >/dev/null
      cmp $set.intended.j1.jsonl $set.scalar.jsonl
    done ;;
  *) echo "threaded_jobs.sh: unknown job $job" >&2; exit 2 ;;
esac
