"""Shared set-up of quadcheck's plot scripts (reports/plot/*.py).

Every script is run as `python3 SCRIPT DATA.json OUT_DIR` by the C++ library
(reports/plot.hpp), reads the numbers the library wrote, draws with
matplotlib, and prints the name of each file it wrote, one per line.
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")  # no display: files only
import matplotlib.pyplot as plt  # noqa: E402

# Colours of the divergence classes, by class family.
def class_colour(cls):
    if cls == "agrees_exactly":
        return "#2e7d32"
    if cls == "rounding_only":
        return "#64b5f6"
    if cls.startswith("flip_"):
        return "#ef6c00"
    if cls == "geom_linear_skipped":
        return "#6a1b9a"
    if cls.startswith("geom_"):
        return "#ab47bc"
    if cls == "unexplained":
        return "#d50000"
    return "#9e9e9e"


def args():
    if len(sys.argv) != 3:
        sys.exit("usage: %s DATA.json OUT_DIR" % os.path.basename(sys.argv[0]))
    with open(sys.argv[1], encoding="utf-8") as f:
        data = json.load(f)
    return data, sys.argv[2]


def save(fig, out_dir, name):
    """Writes the figure (format from the name's extension) and reports it."""
    # Fixed metadata: the same data give the same file.
    meta = {"Date": None} if name.endswith(".svg") else {"Software": None}
    fig.savefig(os.path.join(out_dir, name), dpi=100, metadata=meta)
    plt.close(fig)
    print(name)
