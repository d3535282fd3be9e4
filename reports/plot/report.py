"""The plots of `quadcheck report` (data: plot-data.json, reports/src/report.cpp)."""
import numpy as np

from qcplot import args, class_colour, plt, save


def classes(data, out):
    profiles = data["profiles"]
    names = []
    for p in profiles:
        for c in p["classes"]:
            if c not in names:
                names.append(c)
    fig, ax = plt.subplots(figsize=(10, 4.5), constrained_layout=True)
    x = np.arange(len(profiles))
    bottom = np.zeros(len(profiles))
    for c in names:
        n = np.array([p["classes"].get(c, 0) for p in profiles], dtype=float)
        ax.bar(x, n, bottom=bottom, color=class_colour(c), edgecolor="white", linewidth=0.3, label=c)
        bottom += n
    ax.set_xticks(x, [p["profile"] for p in profiles])
    ax.set_ylabel("vectors")
    ax.set_title("divergence class per profile")
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8)
    save(fig, out, "classes.png")


def cdfs(data, out):
    fields, units = data["fields"], data["units"]
    fig, axes = plt.subplots(len(units), len(fields), figsize=(13, 10), constrained_layout=True, squeeze=False)
    for i, u in enumerate(units):
        for j, f in enumerate(fields):
            ax = axes[i][j]
            for fam, per in data["distribution"].items():
                v = np.sort(np.asarray(per[f][u], dtype=float))
                if v.size == 0:
                    continue
                if u != "bits":
                    v = np.maximum(v, 1e-12 if u == "relative" else 0.5)  # zero at the left edge
                ax.step(v, np.arange(1, v.size + 1) / v.size, where="post", label="%s (%d)" % (fam, v.size))
            if u != "bits":
                ax.set_xscale("log")
            ax.set_title("%s error, %s" % (f, u))
            ax.set_xlabel(u + (" (zero drawn at the left edge)" if u != "bits" else ""))
            ax.set_ylabel("fraction of vectors")
            ax.grid(alpha=0.3)
            if i == 0 and j == 0:
                ax.legend(fontsize=7)
    fig.suptitle("error CDFs against the exact-arithmetic kernel, per family")
    save(fig, out, "error-cdf.png")


def scatter(data, out):
    fig, ax = plt.subplots(figsize=(7, 6), constrained_layout=True)
    lo, hi = np.inf, 0.0
    for f, s in data["scatter"].items():
        e = np.asarray(s["error"], dtype=float)
        b = np.asarray(s["bound"], dtype=float)
        keep = (e > 0) & (b > 0)
        if keep.any():
            ax.scatter(b[keep], e[keep], s=4, alpha=0.5, label="%s (%d)" % (f, keep.sum()))
            lo, hi = min(lo, b[keep].min(), e[keep].min()), max(hi, b[keep].max(), e[keep].max())
    if hi > 0:
        ax.plot([lo, hi], [lo, hi], "k-", linewidth=1, label="y = x")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("bound (absolute)")
    ax.set_ylabel("observed error (absolute)")
    ax.set_title("error against its bound (below the line: within)")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    save(fig, out, "error-vs-bound.png")


def conditioning(data, out):
    cond = data["conditioning"]
    measures = list(cond["measures"].keys())
    fig, axes = plt.subplots(2, 2, figsize=(12, 9), constrained_layout=True)
    for ax, m in zip(axes.flat, measures):
        x = np.asarray(cond["measures"][m], dtype=float)
        for f in ("t", "normal"):
            y = np.asarray([np.nan if v is None else v for v in cond["relative_error"][f]], dtype=float)
            (mlo, mhi), (elo, ehi) = cond["fit_range"]["measure"], cond["fit_range"]["error"]
            keep = (x >= mlo) & (x <= mhi) & (y >= elo) & (y <= ehi)
            if not keep.any():
                continue
            pts = ax.scatter(x[keep], y[keep], s=4, alpha=0.4, label=f)
            fit = [r for r in cond["fits"] if r["measure"] == m and r["field"] == f][0]["error"]
            if fit["slope"] is not None:
                xs = np.geomspace(x[keep].min(), x[keep].max(), 20)
                ax.plot(xs, 10 ** fit["intercept"] * xs ** fit["slope"], color=pts.get_facecolor()[0],
                        label="%s fit: slope %.2f" % (f, fit["slope"]))
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel(m)
        ax.set_ylabel("relative error")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle("relative error against conditioning (points in the fit range), least-squares log-log lines")
    save(fig, out, "conditioning.png")


def invsqrt(data, out):
    d = data["invsqrt"]
    fig, ax = plt.subplots(figsize=(9, 4), constrained_layout=True)
    ax.plot(d["x"], d["relative"], linewidth=0.8)
    ax.axhline(0, color="k", linewidth=0.5)
    ax.set_xscale("log", base=2)
    ax.set_xlabel("input n (the binade pair [1, 4))")
    ax.set_ylabel("(y - 1/sqrt(n)) / (1/sqrt(n))")
    ax.set_title("kernel's fast inverse square root: relative error (worst %.3g)" % d["worst_relative"])
    ax.grid(alpha=0.3)
    save(fig, out, "invsqrt.png")


def profiles(data, out):
    diffs = data["profile_differences"]
    if not diffs:
        return
    fig, ax = plt.subplots(figsize=(9, 4), constrained_layout=True)
    names = [d["profile"] for d in diffs]
    ax.bar(names, [d["class_differs"] for d in diffs], color="#ef6c00")
    ax.set_ylabel("vectors of another class")
    ax.set_title("vectors whose class differs from %s" % diffs[0]["against"])
    save(fig, out, "profiles.png")


def main():
    data, out = args()
    classes(data, out)
    cdfs(data, out)
    scatter(data, out)
    conditioning(data, out)
    invsqrt(data, out)
    profiles(data, out)


main()
