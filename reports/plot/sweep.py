"""The plot of `quadcheck sweep` (data: sweep-KIND.json, sweep/src/sweep.cpp)."""
import numpy as np

from qcplot import args, plt, save


def col(rows, key):
    return np.asarray([np.nan if r[key] is None else r[key] for r in rows], dtype=float)


def main():
    data, out = args()
    rows = data["results"]
    x = col(rows, "measure") if data["kind"] == "grazing" else col(rows, "parameter")
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(13, 5), constrained_layout=True)
    for key, label, style in (("t_error_median", "t: median relative error", "o-"),
                              ("t_bound_median", "t: median relative bound", "o--"),
                              ("t_error_max", "t: max relative error", "x:"),
                              ("normal_error_median", "normal: median |dn|", "s-"),
                              ("normal_bound_median", "normal: median bound", "s--")):
        y = col(rows, key)
        keep = np.isfinite(y) & (y > 0) & np.isfinite(x) & (x > 0)
        if keep.any():
            a1.plot(x[keep], y[keep], style, label=label, markersize=4)
    a1.set_xscale("log")
    a1.set_yscale("log")
    a1.set_xlabel(data["parameter"])
    a1.set_ylabel("error")
    title = "sweep %s, %d vectors per point" % (data["kind"], data["per_point"])
    slopes = ["%s slope %.2f (analysis %.1f)" % (f["field"], f["slope"], f["expected"])
              for f in data["fits"] if f["slope"] is not None]
    a1.set_title(title + ("\n" + ", ".join(slopes) if slopes else ""), fontsize=10)
    a1.grid(alpha=0.3)
    a1.legend(fontsize=8)
    a2.plot(x, 100 * col(rows, "flip_rate"), "o-", label="flip rate")
    a2.plot(x, 100 * col(rows, "at_risk_rate"), "s--", label="decisions at risk")
    a2.set_xscale("log")
    a2.set_xlabel(data["parameter"])
    a2.set_ylabel("% of vectors")
    a2.set_title("flips and decisions at risk")
    a2.grid(alpha=0.3)
    a2.legend(fontsize=8)
    save(fig, out, "sweep-%s.png" % data["kind"])


main()
