#!/usr/bin/env python3
"""Charts the stability map written by bench/sweeps/stability_sweep.

    python3 bench/plots/stability.py [stability_sweep.csv | csv folder] [output folder]

defaults: docs/images/stability_sweep.csv and docs/images/. With a folder, it reads stability_sweep.csv
and diffusion_stability.csv from it; with a file, diffusion_stability.csv beside it (when present). Writes
  stability_viscosity.png   fixed dt = k * (0.05 h^2 / nu) against nu, explicit | implicit viscosity
  stability_elasticity.png  fixed dt = k * (0.25 h / sqrt(mu_e)) against mu_e, explicit | implicit viscosity
  stability_diffusion.png   fixed sub-cycle dt = k * dt_limit of the diffusion policies against D, fick |
                            curvature_fick (bench/sweeps/diffusion_stability_sweep; letters N non-finite,
                            - negative c, M max principle, C conservation)
Each cell is a run: green = stable, red = failed (letter = reason: N non-finite, E energy growth,
D density error, P wall penetration). The star marks where the adaptive step lands (median sub-step
over dt_limit), filled when that adaptive run was stable. The Pollock binder row is added to the
viscosity chart.
"""
import csv
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from _plot_args import paths  # noqa: E402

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


DREASON = {"non_finite": "N", "negative": "-", "max_principle": "M", "conservation": "C"}


def diffusion_chart(rows, out):
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2), sharey=True)
    for ax, policy in zip(axes, ("fick", "curvature_fick")):
        sel = [r for r in rows if r["policy"] == policy]
        labels = sorted({float(r["D"]) for r in sel})
        ypos = {d: i for i, d in enumerate(labels)}
        ratio = None
        for r in sel:
            y = ypos[float(r["D"])]
            k = float(r["k"])
            ok = r["stable"] == "1"
            ratio = float(r["limit_h2_over_D"])
            if r["mode"] == "adaptive":
                ax.scatter([k], [y + 0.28], marker="*", s=180, zorder=3,
                           facecolors="black" if ok else "none", edgecolors="black")
                ax.annotate(f"{int(r['subcycles']) / max(int(r['steps']), 1):.0f}x", (k, y + 0.28), xytext=(7, -3),
                            textcoords="offset points", fontsize=7)
                continue
            ax.scatter([k], [y], marker="s", s=150, color="#3a9a48" if ok else "#d03b2f", zorder=2)
            if not ok:
                ax.text(k, y, DREASON.get(r["reason"], "?"), ha="center", va="center", color="white", fontsize=8, zorder=4)
        ax.axvline(1.0, color="grey", lw=0.8, ls="--")
        if ratio:
            kf = 0.1 / ratio  # where dt_factor h^2 / D alone would put the sub-cycle
            ax.axvline(kf, color="#d08000", lw=1.0, ls=":")
            ax.text(kf, len(labels) - 0.45, " 0.1 h²/D", color="#d08000", fontsize=7, va="top")
        ax.set_xscale("log", base=2)
        ax.set_xlabel("k = sub-cycle dt / dt_limit")
        ax.set_yticks(range(len(labels)))
        ax.set_yticklabels([f"{d:g}" for d in labels])
        ax.set_ylim(-0.6, len(labels) - 0.3)
        ax.set_title(f"{policy}" + (" (D = D_max, omega_D = 10 D_max h)" if policy == "curvature_fick" else ""))
        ax.grid(True, which="major", axis="x", alpha=0.3)
    axes[0].set_ylabel("D, m²/s")
    lim = f"{ratio:.4f}" if ratio else "?"
    fig.suptitle(f"dt_limit = min(0.1 h²/D, 0.5 / max row sum) = {lim} h²/D here (monotonicity term binds); static jittered cloud, step in c\n"
                 "green stable, red failed (N non-finite, - negative c, M max principle, C conservation)\n"
                 "star = the policy's own sub-cycle at a flow step of 3.33 ms (label: sub-cycles per flow step)", fontsize=9)
    fig.tight_layout(rect=(0, 0, 1, 0.97))
    fig.savefig(out, dpi=110)
    plt.close(fig)
    print("wrote", out)


def main():
    path, outdir = paths("stability_sweep.csv")
    dpath = os.path.join(os.path.dirname(path) or ".", "diffusion_stability.csv")
    rows = load(path)
    chart(rows, ("viscosity", "pollock"), "nu", "nu, m^2/s", "dt_limit = 0.05 h^2 / nu (explicit viscous limit), cube dropped into a box",
          os.path.join(outdir, "stability_viscosity.png"))
    chart(rows, ("elasticity",), "mu_e", "mu_e, m^2/s^2", "dt_limit = 0.25 h / sqrt(mu_e) (elastic limit), von Mises binder, nu = 1e-3 m^2/s",
          os.path.join(outdir, "stability_elasticity.png"))
    if os.path.exists(dpath):
        diffusion_chart(load(dpath), os.path.join(outdir, "stability_diffusion.png"))
    else:
        print("no", dpath, "- skipped stability_diffusion.png")


if __name__ == "__main__":
    main()
