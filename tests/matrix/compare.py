#!/usr/bin/env python3
"""Compares the matrix outputs of two builds byte for byte (scripts/matrix.sh).

    compare.py REF_DIR REF_NAME DIR NAME

Every file of REF_DIR must exist in DIR with the same bytes. For a file that
differs, names the first differing vectors (by id) and fields, with both
builds' values; exit status 1 on any difference, 2 on a missing directory.
"""
import json
import os
import sys

MAX_REPORTED = 5


def diff_paths(a, b, path=""):
    """Paths of the leaves where two JSON values differ (lists by index)."""
    if type(a) is not type(b):
        return [(path or ".", a, b)]
    if isinstance(a, dict):
        out = []
        for k in list(a) + [k for k in b if k not in a]:
            if k not in a or k not in b:
                out.append((f"{path}.{k}", a.get(k, "<absent>"), b.get(k, "<absent>")))
            else:
                out += diff_paths(a[k], b[k], f"{path}.{k}")
        return out
    if isinstance(a, list):
        out = [(f"{path}[{i}]", x, y) for i, (x, y) in enumerate(zip(a, b)) if x != y
               and not isinstance(x, (dict, list))]
        for i, (x, y) in enumerate(zip(a, b)):
            if isinstance(x, (dict, list)):
                out += diff_paths(x, y, f"{path}[{i}]")
        if len(a) != len(b):
            out.append((f"{path}.length", len(a), len(b)))
        return out
    return [] if a == b else [(path or ".", a, b)]


def describe(fname, ref_lines, lines, ref_name, name):
    reported = 0
    for n, (ra, rb) in enumerate(zip(ref_lines, lines), start=1):
        if ra == rb:
            continue
        try:
            ja, jb = json.loads(ra), json.loads(rb)
        except ValueError:
            print(f"  {fname}:{n}: line differs (not JSON)")
        else:
            vid = ja.get("id", f"line {n}") if isinstance(ja, dict) else f"line {n}"
            for p, x, y in diff_paths(ja, jb)[:8]:
                print(f"  {fname}:{n}: vector {vid}: field {p}: {ref_name}={json.dumps(x)} "
                      f"{name}={json.dumps(y)}")
        reported += 1
        if reported == MAX_REPORTED:
            print(f"  {fname}: (first {MAX_REPORTED} differing lines shown)")
            return
    if len(ref_lines) != len(lines):
        print(f"  {fname}: {ref_name} has {len(ref_lines)} lines, {name} {len(lines)}")


def main():
    if len(sys.argv) != 5:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    ref, ref_name, other, name = sys.argv[1:]
    for d in (ref, other):
        if not os.path.isdir(d):
            print(f"compare.py: no directory {d}", file=sys.stderr)
            return 2
    files = sorted(f for f in os.listdir(ref) if os.path.isfile(os.path.join(ref, f)))
    if not files:
        print(f"compare.py: {ref} holds no outputs", file=sys.stderr)
        return 2
    bad = 0
    for f in files:
        p = os.path.join(other, f)
        with open(os.path.join(ref, f), "rb") as fa:
            a = fa.read()
        if not os.path.exists(p):
            print(f"matrix: {name} wrote no {f}")
            bad += 1
            continue
        with open(p, "rb") as fb:
            b = fb.read()
        if a == b:
            continue
        bad += 1
        print(f"matrix: {f} differs between {ref_name} and {name}:")
        if f.endswith(".jsonl"):
            describe(f, a.decode().splitlines(), b.decode().splitlines(), ref_name, name)
        else:
            try:
                for q, x, y in diff_paths(json.loads(a), json.loads(b))[:8]:
                    print(f"  {f}: field {q}: {ref_name}={json.dumps(x)} {name}={json.dumps(y)}")
            except ValueError:
                print(f"  {f}: not JSON")
    print(f"matrix: {name} against {ref_name}: {len(files) - bad} of {len(files)} files identical")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
