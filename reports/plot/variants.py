"""The Pareto plots of `quadcheck variants` (data: variants/src/table.cpp's JSON).

One panel per vector set; x = cost (ns per test from bench_variants, or float
operators per quadric and hit on the datapath), y = p99 error bits of t; the
Pareto front (no other variant both cheaper and more accurate) is joined.
"""
import math

from qcplot import args, plt, save


def front(points):
    """Indices of the points on the lower-left Pareto front, by cost."""
    order = sorted(range(len(points)), key=lambda i: (points[i][0], points[i][1]))
    best, keep = math.inf, []
    for i in order:
        if points[i][1] < best:
            best = points[i][1]
            keep.append(i)
    return keep


def panel(ax, rows, cost, xlabel, title):
    pts = [(cost(r), r["bits"]["t"]["p99"], r["variant"]) for r in rows]
    pts = [p for p in pts if p[0] is not None and math.isfinite(p[0])]
    for x, y, name in pts:
        ax.plot(x, y, "o", color="#1565c0")
        ax.annotate(name, (x, y), textcoords="offset points", xytext=(4, 4), fontsize=8)
    f = front(pts)
    if f:
        ax.plot([pts[i][0] for i in f], [pts[i][1] for i in f], "-", color="#ef6c00", alpha=0.7,
                label="Pareto front")
        ax.legend(fontsize=8)
    ax.set_xlabel(xlabel)
    ax.set_ylabel("t error, p99 bits vs exact geometry")
    ax.set_title(title, fontsize=10)
    ax.grid(alpha=0.3)


def draw(data, out, name, cost, xlabel):
    sets = []
    for r in data["rows"]:
        if r["set"] not in sets:
            sets.append(r["set"])
    fig, axes = plt.subplots(1, len(sets), figsize=(6.5 * len(sets), 5), constrained_layout=True, squeeze=False)
    for ax, s in zip(axes[0], sets):
        panel(ax, [r for r in data["rows"] if r["set"] == s], cost, xlabel,
              "%s (profile %s)" % (s, data["profile"]))
    save(fig, out, name)


def main():
    data, out = args()
    draw(data, out, "variants-ops-vs-error.png",
         lambda r: r["ops_per_quad"]["total"] + r["ops_per_hit"]["total"],
         "float operators on the datapath (one quadric + the hit)")
    if any(r["ns_per_test"] is not None for r in data["rows"]):
        draw(data, out, "variants-time-vs-error.png", lambda r: r["ns_per_test"],
             "ns per test (bench_variants, CPU time)")


main()
