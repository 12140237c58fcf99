#!/usr/bin/env python3
"""Error against cost of the pressure solvers, from bench/sweeps/pressure_sweep's CSV.

    /usr/bin/python3 bench/plots/pressure.py [csv folder] [png folder]

defaults: docs/images/ and docs/images/. Reads every pressure_sweep*.csv in the csv folder (the float and the
double runs; rows carry their precision) and writes pressure_error_vs_cost.png: one log-log panel per error,
x = CPU ms per simulated second (process CPU time over all threads: the machine is shared), one line per solver
(PCISPH over eta, PCISPH with min 1 iteration over eta, DFSPH over eta, WCSPH over the speed of sound c); filled markers float,
hollow markers double. Points whose run set a flag (other than pressure_not_converged) are crossed.
"""
import csv
import glob
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from _plot_args import paths  # noqa: E402

PANELS = [
    ("hydrostatic", "pressure_rms", "error", "hydrostatic column: RMS (p - rho0 g (H - y)) / rho0 g H"),
    ("hydrostatic", "pressure_rms", "max_density_error", "hydrostatic column: max compression (settled)"),
    ("dam_break", "front_mean", "error", "dam break: mean |Z - Z_MM| / Z_MM (Martin & Moyce)"),
    ("dam_break", "front_max", "error", "dam break: max |Z - Z_MM| / Z_MM"),
]
STYLE = {"pcisph": ("#1f5fa8", "o", "PCISPH, eta (min 3 it.)"),
         "pcisph_min1": ("#4fa3d9", "s", "PCISPH, eta (min 1 it.)"),
         "dfsph": ("#2e8b3a", "D", "DFSPH, eta (max 10 eta)"),
         "wcsph": ("#c8442b", "^", "WCSPH, c m/s")}


def load(folder):
    rows = []
    for path in sorted(glob.glob(os.path.join(folder, "pressure_sweep*.csv"))):
        with open(path, newline="") as f:
            rows += list(csv.DictReader(f))
    return rows


def label(method, p):
    p = float(p)
    return f"{100 * p:g}%" if method.startswith(("pcisph", "dfsph")) else f"{p:g}"


def main():
    src, dst = paths()
    rows = load(src)
    if not rows:
        sys.exit(f"no pressure_sweep*.csv in {src}")
    fig, axes = plt.subplots(2, 2, figsize=(11, 8.2))
    for ax, (case, kind, col, title) in zip(axes.flat, PANELS):
        for method, (color, marker, name) in STYLE.items():
            for prec in ("float", "double"):
                sel = [r for r in rows if r["case"] == case and r["error_kind"] == kind and r["method"] == method and r["precision"] == prec]
                if not sel:
                    continue
                # along the solver's parameter: eta decreasing (PCISPH, DFSPH), c increasing (WCSPH)
                sel.sort(key=lambda r: float(r["parameter"]) * (1 if method == "wcsph" else -1))
                xs = [float(r["cpu_ms_per_simulated_second"]) for r in sel]
                ys = [max(float(r[col]), 1e-6) for r in sel]
                hollow = prec == "double"
                ax.plot(xs, ys, ls="--" if hollow else "-", color=color, lw=1, alpha=0.8)
                ax.scatter(xs, ys, marker=marker, s=36, zorder=3, edgecolors=color,
                           facecolors="none" if hollow else color,
                           label=f"{name} ({prec})")
                for r, x, y in zip(sel, xs, ys):
                    bad = [f for f in r["flags"].split("+") if f and f != "pressure_not_converged"]
                    if bad:
                        ax.scatter([x], [y], marker="x", s=70, color="black", zorder=4)
                    if not hollow:
                        ax.annotate(label(method, r["parameter"]), (x, y), textcoords="offset points", xytext=(4, 3),
                                    fontsize=6.5, color=color)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_title(title, fontsize=9)
        ax.set_xlabel("CPU ms per simulated second (all threads)")
        ax.set_ylabel("error" if col == "error" else "max compression")
        ax.grid(True, which="both", alpha=0.25)
    n = sorted({(r["case"], r["N"]) for r in rows})
    threads = sorted({r["threads"] for r in rows})
    axes.flat[0].legend(fontsize=7, loc="best")
    fig.suptitle("Pressure solvers, error against cost (" + ", ".join(f"{c} N = {k}" for c, k in n) +
                 f"; {'/'.join(threads)} threads; x = failed run: particles left the domain or other flag)", fontsize=9)
    fig.tight_layout()
    out = os.path.join(dst, "pressure_error_vs_cost.png")
    fig.savefig(out, dpi=110)
    print("wrote", out)


if __name__ == "__main__":
    main()
