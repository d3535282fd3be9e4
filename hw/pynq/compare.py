#!/usr/bin/env python3
"""Compare two quadcheck result files bit for bit.

    compare.py [--max-report N] [--same-text] A.jsonl B.jsonl

Two result files agree when they hold the same ids in the same order and, for
each id, the same status and the same 8 output words, compared as bit patterns
(so -0 differs from +0 and NaN payloads count). The backend and profile names
may differ (that is the point: csim against the model, the board against
csim). --same-text also requires the decoded fields for people (hit, t, point,
normal, index) to be textually equal, a check of the writers' formatting.

`quadcheck judge` judges one result file against the oracle; it does not
compare two backends with each other, hence this script.

Exit status: 0 when they agree; 1 when they differ (the first N differences,
default 10, on stdout); 2 on bad input (one line FILE:LINE: message on stderr).
"""

import argparse
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import qcfiles  # noqa: E402

WORD_NAMES = ("t", "point.x", "point.y", "point.z", "normal.x", "normal.y", "normal.z", "index")


def compare(a_path, b_path, max_report=10, same_text=False, out=None):
    """(differing records, records compared); a count mismatch is one more."""
    out = out or sys.stdout
    _, a = qcfiles.read_results(a_path)
    _, b = qcfiles.read_results(b_path)
    diffs = []
    if len(a) != len(b):
        diffs.append("record count: %s has %d, %s has %d" % (a_path, len(a), b_path, len(b)))
    a_text = b_text = None
    if same_text:
        a_text = _all_decoded(a_path)
        b_text = _all_decoded(b_path)
    bad_records = 0
    for ra, rb in zip(a, b):
        problems = []
        if ra.id != rb.id:
            problems.append("ids differ: %s line %d has %s, %s line %d has %s"
                            % (a_path, ra.line, json.dumps(ra.id), b_path, rb.line, json.dumps(rb.id)))
        else:
            if ra.status != rb.status:
                problems.append("%s: status %s vs %s" % (json.dumps(ra.id), ra.status, rb.status))
            for k in range(qcfiles.OUT_WORDS):
                if ra.words[k] != rb.words[k]:
                    problems.append("%s: word %d (%s): %s vs %s" % (
                        json.dumps(ra.id), k, WORD_NAMES[k],
                        qcfiles.format_bits(ra.words[k]), qcfiles.format_bits(rb.words[k])))
            if same_text and a_text[ra.line] != b_text[rb.line]:
                problems.append("%s: decoded fields differ: %s vs %s" % (
                    json.dumps(ra.id), json.dumps(a_text[ra.line]), json.dumps(b_text[rb.line])))
        if problems:
            bad_records += 1
            diffs.extend(problems)
    for d in diffs[:max_report]:
        print(d, file=out)
    if len(diffs) > max_report:
        print("... %d more differences" % (len(diffs) - max_report), file=out)
    if len(a) != len(b):
        bad_records += 1
    return bad_records, min(len(a), len(b))


def _all_decoded(path):
    table = {}
    with open(path, "rb") as f:
        for k, raw in enumerate(f, start=1):
            text = raw.decode("utf-8").strip()
            if not text:
                continue
            obj = json.loads(text, object_pairs_hook=list, parse_float=str, parse_int=str)
            table[k] = [(key, val) for key, val in obj if key in ("hit", "t", "point", "normal", "index")]
    return table


def main(argv=None):
    p = argparse.ArgumentParser(description="Compare two quadcheck result files bit for bit.")
    p.add_argument("a")
    p.add_argument("b")
    p.add_argument("--max-report", type=int, default=10, help="differences printed (default 10)")
    p.add_argument("--same-text", action="store_true",
                   help="also require the decoded fields for people to be textually equal")
    try:
        args = p.parse_args(argv)
    except SystemExit as e:
        return 2 if e.code else 0
    try:
        bad, n = compare(args.a, args.b, args.max_report, args.same_text)
    except qcfiles.InputError as e:
        print(str(e), file=sys.stderr)
        return 2
    if bad:
        print("compare: %d differing records (%s vs %s)" % (bad, args.a, args.b))
        return 1
    print("compare: %d results bit-identical (%s vs %s)" % (n, args.a, args.b))
    return 0


if __name__ == "__main__":
    sys.exit(main())
