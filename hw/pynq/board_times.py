#!/usr/bin/env python3
"""Board times of a run_board.py result file, by number of quadrics, in the
shape of the paper's Table 1 (FPGA hardware: per quadric, per scene, i.e. one
call of the kernel for one ray):

    board_times.py VECTORS.jsonl RESULTS.jsonl

Per num_quads: the calls that ran (status ok, a board_ns), the median of
board_ns (the whole call as the host sees it: fill, syncs, registers, run,
read-back) in seconds, that median divided by num_quads, and the median
ip_ns (ap_start to ap_done). The paper's figures include its Python host's
per-ray work, which these do not. Standard library only.

Exit status: 0 printed; 1 no result carries a board time; 2 bad input (one
line FILE:LINE: message).
"""

import json
import os
import statistics
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import qcfiles  # noqa: E402


def table(vectors_path, results_path):
    """{num_quads: (calls, median board_ns, median ip_ns)} of the results that ran."""
    _, vectors = qcfiles.read_vectors(vectors_path)
    _, results = qcfiles.read_results(results_path)  # checks the format and the statuses
    nq = {v.id: v.num_quads for v in vectors}
    times = {}
    with open(results_path, encoding="utf-8") as f:
        for ln, text in enumerate(f, 1):
            if not text.strip() or ln == 1 and text.lstrip().startswith('{"quadcheck"'):
                continue
            rec = json.loads(text)
            if rec["id"] not in nq:
                raise qcfiles.InputError(results_path, ln, "id %s is not in %s" % (json.dumps(rec["id"]), vectors_path))
            if rec["status"] != "ok" or "board_ns" not in rec:
                continue
            b, i = rec["board_ns"], rec.get("ip_ns")
            if not isinstance(b, int) or not isinstance(i, int):
                raise qcfiles.InputError(results_path, ln, '"board_ns" and "ip_ns" must be integers')
            times.setdefault(nq[rec["id"]], []).append((b, i))
    return {n: (len(t), statistics.median(b for b, _ in t), statistics.median(i for _, i in t))
            for n, t in sorted(times.items())}


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    if len(argv) != 2:
        print("usage: board_times.py VECTORS.jsonl RESULTS.jsonl", file=sys.stderr)
        return 2
    try:
        rows = table(*argv)
    except qcfiles.InputError as e:
        print(str(e), file=sys.stderr)
        return 2
    if not rows:
        print("board_times: no result in %s carries a board time (board_ns)" % argv[1], file=sys.stderr)
        return 1
    print("num_quads  calls  per-quad (s)  per-call (s)  ip (s)")
    for n, (calls, b, i) in rows.items():
        per_quad = "%.9f" % (b / n / 1e9) if n > 0 else "-"
        print("%9d  %5d  %12s  %12.9f  %.9f" % (n, calls, per_quad, b / 1e9, i / 1e9))
    return 0


if __name__ == "__main__":
    sys.exit(main())
