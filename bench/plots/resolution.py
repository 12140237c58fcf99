#!/usr/bin/env python3
"""Convergence with particle spacing, and float against double, from bench/sweeps/resolution_sweep's CSV.

    /usr/bin/python3 bench/plots/resolution.py [csv folder] [png folder]

defaults: docs/images/ and docs/images/. Reads every resolution_sweep*.csv (float and double rows) and, when
present, pressure_sweep*.csv in the csv folder. Writes
  resolution_convergence.png  error against spacing (log-log), one panel per case, fitted order in the legend;
                              filled markers and solid lines float, hollow markers and dashed lines double
  precision.png               double against float for every run present in both: CPU cost ratio (left) and the
                              two errors (right, y = x dashed)
Prints the fitted orders.
"""
import csv
import glob
import math
import os
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from _plot_args import paths  # noqa: E402

PANELS = [
    ("hydrostatic", ["pressure_rms"], "hydrostatic column (PCISPH, eta 1%): RMS pressure error / rho0 g H"),
    ("dam_break", ["front_mean", "front_max"], "dam break (PCISPH, eta 1%): front error vs Martin & Moyce"),
    ("diffusion", ["variance"], "Gaussian diffusion (fick): |sigma^2 / (sigma0^2 + 2Dt) - 1|"),
    ("diffusion", ["l2"], "Gaussian diffusion (fick): relative L2 error of c"),
]
COLORS = ["#1f5fa8", "#c8442b", "#3a9a48", "#8a4fbf"]


def fit_order(xs, ys):
    pts = [(math.log(x), math.log(y)) for x, y in zip(xs, ys) if x > 0 and y > 0]
    if len(pts) < 2:
        return float("nan")
    mx = sum(p[0] for p in pts) / len(pts)
    my = sum(p[1] for p in pts) / len(pts)
    sxx = sum((p[0] - mx) ** 2 for p in pts)
    return sum((p[0] - mx) * (p[1] - my) for p in pts) / sxx if sxx > 0 else float("nan")


def load(folder, pattern):
    rows = []
    for path in sorted(glob.glob(os.path.join(folder, pattern))):
        with open(path, newline="") as f:
            rows += [r for r in csv.DictReader(f) if r["case"] != "order"]
    return rows


def convergence(rows, out):
    fig, axes = plt.subplots(2, 2, figsize=(11, 8.2))
    for ax, (case, kinds, title) in zip(axes.flat, PANELS):
        series = defaultdict(list)
        for r in rows:
            if r["case"] == case and r["error_kind"] in kinds:
                series[(r["method"], r["error_kind"], r["precision"])].append((float(r["spacing"]), float(r["error"]), r["N"]))
        keys = sorted({(m, k) for m, k, _ in series})
        for i, (m, k) in enumerate(keys):
            color = COLORS[i % len(COLORS)]
            for prec in ("float", "double"):
                pts = sorted(series.get((m, k, prec), []))
                if not pts:
                    continue
                xs, ys = [p[0] for p in pts], [max(p[1], 1e-9) for p in pts]
                order = fit_order(xs, ys)
                print(f"{case} {m} {k} {prec}: order {order:.2f} over spacing {xs[0]:g}..{xs[-1]:g} m (N {pts[0][2]}..{pts[-1][2]})")
                hollow = prec == "double"
                ax.plot(xs, ys, ls="--" if hollow else "-", color=color, lw=1)
                ax.scatter(xs, ys, s=36, zorder=3, marker="o" if k != "front_max" else "s", edgecolors=color,
                           facecolors="none" if hollow else color, label=f"{m} {k} {prec}: order {order:.2f}")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("particle spacing, m")
        ax.set_ylabel("error")
        ax.set_title(title, fontsize=9)
        ax.grid(True, which="both", alpha=0.25)
        ax.legend(fontsize=6.5, loc="best")
    threads = sorted({r["threads"] for r in rows})
    fig.suptitle("Convergence with resolution (order = least-squares slope of log error against log spacing; "
                 f"{'/'.join(threads)} threads)", fontsize=9)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print("wrote", out)


def precision(rows, out):
    key = lambda r: (r["case"], r["method"], r["parameter"], r["spacing"], r["error_kind"])  # noqa: E731
    by = defaultdict(dict)
    for r in rows:
        by[key(r)][r["precision"]] = r
    pairs = [(k, v["float"], v["double"]) for k, v in sorted(by.items()) if "float" in v and "double" in v]
    if not pairs:
        print("precision.png: no run present in both precisions, skipped")
        return
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.6))
    cases = sorted({k[0] for k, _, _ in pairs})
    for ci, case in enumerate(cases):
        sel = [(k, f, d) for k, f, d in pairs if k[0] == case]
        color = COLORS[ci % len(COLORS)]
        ratios = [float(d["cpu_ms_per_simulated_second"]) / max(float(f["cpu_ms_per_simulated_second"]), 1e-9) for _, f, d in sel]
        ns = [int(f["N"]) for _, f, _ in sel]
        a.scatter(ns, ratios, color=color, s=30, label=case)
        ef = [max(float(f["error"]), 1e-9) for _, f, _ in sel]
        ed = [max(float(d["error"]), 1e-9) for _, _, d in sel]
        b.scatter(ef, ed, color=color, s=30, label=case)
    a.axhline(1, color="grey", lw=0.8, ls="--")
    a.set_xscale("log")
    a.set_xlabel("N (fluid particles)")
    a.set_ylabel("CPU cost double / float")
    a.set_title("cost of double precision (same run, CPU time per simulated second)", fontsize=9)
    a.grid(True, alpha=0.25)
    a.legend(fontsize=7)
    lo = min(min(float(f["error"]), float(d["error"])) for _, f, d in pairs)
    hi = max(max(float(f["error"]), float(d["error"])) for _, f, d in pairs)
    lo = max(lo, 1e-6)
    b.plot([lo, hi], [lo, hi], color="grey", lw=0.8, ls="--")
    b.set_xscale("log")
    b.set_yscale("log")
    b.set_xlabel("error, float")
    b.set_ylabel("error, double")
    b.set_title("known-answer error, double against float (y = x dashed)", fontsize=9)
    b.grid(True, which="both", alpha=0.25)
    b.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print("wrote", out)


def main():
    src, dst = paths()
    rows = load(src, "resolution_sweep*.csv")
    if not rows:
        sys.exit(f"no resolution_sweep*.csv in {src}")
    convergence(rows, os.path.join(dst, "resolution_convergence.png"))
    precision(rows + load(src, "pressure_sweep*.csv"), os.path.join(dst, "precision.png"))


if __name__ == "__main__":
    main()
