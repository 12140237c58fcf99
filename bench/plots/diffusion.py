#!/usr/bin/env python3
"""Convergence chart of pigment diffusion from bench/sweeps/diffusion_sweep's CSV.

Usage (Debian python3 with python3-matplotlib): /usr/bin/python3 bench/plots/diffusion.py [docs/images/diffusion_convergence.csv] [docs/images/diffusion_convergence.png]
Either argument may be a folder instead (then diffusion_convergence.csv is read from it / diffusion_convergence.png
written into it), as scripts/regenerate_charts.sh calls every plot: diffusion.py <csv folder> <png folder>.

Left: error against particle spacing (log-log) with the least-squares order of convergence of each series.
Right: error against cost (wall ms of the whole run to t = 4.5 s). Prints the fitted orders.
"""
import csv
import math
import os
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def fit_order(xs, ys):
    lx = [math.log(x) for x in xs]
    ly = [math.log(y) for y in ys]
    n = len(lx)
    mx, my = sum(lx) / n, sum(ly) / n
    sxx = sum((a - mx) ** 2 for a in lx)
    return sum((a - mx) * (b - my) for a, b in zip(lx, ly)) / sxx if sxx > 0 else float("nan")


def main():
    src = sys.argv[1] if len(sys.argv) > 1 else "docs/images/diffusion_convergence.csv"
    dst = sys.argv[2] if len(sys.argv) > 2 else "docs/images/diffusion_convergence.png"
    if os.path.isdir(src):
        src = os.path.join(src, "diffusion_convergence.csv")
    if os.path.isdir(dst):
        dst = os.path.join(dst, "diffusion_convergence.png")
    series = defaultdict(list)
    threads = set()
    with open(src, newline="") as f:
        for row in csv.DictReader(f):
            key = f"{row['method']} ({row['layout']})"
            series[key].append((float(row["parameter"]), float(row["error"]), float(row["total_ms"]), int(row["N"])))
            threads.add(row["threads"])
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.2))
    styles = {"fick (lattice)": "o-", "fick (jittered)": "s-", "curvature_fick (jittered)": "^-"}
    for key, pts in sorted(series.items()):
        pts.sort()
        sp = [p[0] * 1000 for p in pts]
        err = [p[1] for p in pts]
        ms = [p[2] for p in pts]
        order = fit_order([p[0] for p in pts], err)
        print(f"{key}: observed order {order:.2f} over spacing {min(sp):.1f}..{max(sp):.1f} mm, errors {err[-1]:.3g}..{err[0]:.3g}")
        a.loglog(sp, err, styles.get(key, "x-"), label=f"{key}, order {order:.2f}")
        b.loglog(ms, err, styles.get(key, "x-"), label=key)
    a.set_xlabel("particle spacing (mm)")
    a.set_ylabel("relative L2 error of c")
    a.set_title("Gaussian, variance doubled (D = 1e-4 m²/s)")
    a.grid(True, which="both", alpha=0.3)
    a.legend(fontsize=8)
    b.set_xlabel(f"cost: wall time of the run (ms, {'/'.join(sorted(threads))} threads)")
    b.set_ylabel("relative L2 error of c")
    b.set_title("error against cost")
    b.grid(True, which="both", alpha=0.3)
    b.legend(fontsize=8)
    fig.text(0.5, 0.005, "fick: against the exact Gaussian; curvature_fick (Eq. 8): against its own finest run (self-convergence)",
             ha="center", fontsize=8)
    fig.tight_layout(rect=(0, 0.03, 1, 1))
    fig.savefig(dst, dpi=110)
    print(f"wrote {dst}")


if __name__ == "__main__":
    main()
