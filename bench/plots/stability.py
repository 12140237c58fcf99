#!/usr/bin/env python3
"""Charts the stability map written by bench/sweeps/stability_sweep.

    python3 bench/plots/stability.py [stability_sweep.csv] [output folder]

defaults: docs/images/stability_sweep.csv and docs/images/. Writes
  stability_viscosity.png   fixed dt = k * (0.05 h^2 / nu) against nu, explicit | implicit viscosity
  stability_elasticity.png  fixed dt = k * (0.25 h / sqrt(mu_e)) against mu_e, explicit | implicit viscosity
Each cell is a run: green = stable, red = failed (letter = reason: N non-finite, E energy growth,
D density error, P wall penetration). The star marks where the adaptive step lands (median sub-step
over dt_limit), filled when that adaptive run was stable. The Pollock binder row is added to the
viscosity chart.
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

REASON = {"non_finite": "N", "energy": "E", "density": "D", "penetration": "P"}


def load(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def chart(rows, sweeps, ykey, ylabel, title, out):
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2), sharey=True)
    for ax, policy in zip(axes, ("explicit", "implicit")):
        sel = [r for r in rows if r["sweep"] in sweeps and r["policy"] == policy]
        labels = []
        for r in sel:
            lab = "Pollock" if r["sweep"] == "pollock" else f"{float(r[ykey]):g}"
            if lab not in labels:
                labels.append(lab)
        ypos = {lab: i for i, lab in enumerate(labels)}
        for r in sel:
            lab = "Pollock" if r["sweep"] == "pollock" else f"{float(r[ykey]):g}"
            y = ypos[lab]
            k = float(r["k"])
            ok = r["stable"] == "1"
            if r["mode"] == "adaptive":
                ax.scatter([k], [y + 0.28], marker="*", s=180, zorder=3,
                           facecolors="black" if ok else "none", edgecolors="black")
                continue
            ax.scatter([k], [y], marker="s", s=150, color="#3a9a48" if ok else "#d03b2f", zorder=2)
            if not ok:
                ax.text(k, y, REASON.get(r["reason"], "?"), ha="center", va="center", color="white", fontsize=7, zorder=4)
        ax.axvline(1.0, color="grey", lw=0.8, ls="--")
        ax.set_xscale("log", base=2)
        ax.set_xlabel("k = dt / dt_limit")
        ax.set_yticks(range(len(labels)))
        ax.set_yticklabels(labels)
        ax.set_ylim(-0.6, len(labels) - 0.3)
        ax.set_title(f"{policy} viscosity")
        ax.grid(True, which="major", axis="x", alpha=0.3)
    axes[0].set_ylabel(ylabel)
    fig.suptitle(title + "\ngreen stable, red failed (N non-finite, E energy growth, D density error > 0.1, P penetration); "
                 "star = adaptive step (filled: stable)", fontsize=9)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)
    print("wrote", out)


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    root = os.path.normpath(os.path.join(here, "..", ".."))
    path = sys.argv[1] if len(sys.argv) > 1 else os.path.join(root, "docs", "images", "stability_sweep.csv")
    outdir = sys.argv[2] if len(sys.argv) > 2 else os.path.join(root, "docs", "images")
    rows = load(path)
    chart(rows, ("viscosity", "pollock"), "nu", "nu, m^2/s", "dt_limit = 0.05 h^2 / nu (explicit viscous limit), cube dropped into a box",
          os.path.join(outdir, "stability_viscosity.png"))
    chart(rows, ("elasticity",), "mu_e", "mu_e, m^2/s^2", "dt_limit = 0.25 h / sqrt(mu_e) (elastic limit), von Mises binder, nu = 1e-3 m^2/s",
          os.path.join(outdir, "stability_elasticity.png"))


if __name__ == "__main__":
    main()
