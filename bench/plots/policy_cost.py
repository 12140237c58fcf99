#!/usr/bin/env python3
"""Charts the policy cost written by bench/sweeps/policy_cost.

    python3 bench/plots/policy_cost.py [policy_cost.csv | csv folder] [output folder]

defaults: docs/images/policy_cost.csv and docs/images/. Writes policy_cost.png: for every variant, the
cost of a sub-step relative to the all-`none` baseline of the same scene. Bars: best-of-R CPU time over
the baseline's best-of-R CPU time (on a loaded machine other processes only ever add time, so the minimum
is the most repeatable estimate of a program's own cost); dots with whiskers: median and min..max of the
same-repetition CPU ratios; diamonds: the best-of-R wall-time ratio. Left the policies a scene needs,
right the policies switched on in plain water, which does not use them. Prints the numbers.
"""
import csv
import os
import statistics

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from _plot_args import paths  # noqa: E402


def load(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def main():
    path, outdir = paths("policy_cost.csv")
    rows = load(path)
    groups = {}
    for r in rows:
        if r["use"] == "baseline":
            continue
        key = (r["use"], r["scene"], r["slot"], r["policy"])
        groups.setdefault(key, []).append(r)
    base, base_wall = {}, {}
    for r in rows:
        if r["use"] == "baseline":
            base.setdefault(r["scene"], []).append(float(r["cpu_ms_per_substep"]))
            base_wall.setdefault(r["scene"], []).append(float(r["wall_ms_per_substep"]))
    reps = len({r["rep"] for r in rows})
    threads = sorted({r["threads"] for r in rows})
    n = rows[0]["N"] if rows else "?"
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.4), sharey=True, gridspec_kw={"width_ratios": [5, 4]})
    for ax, use in zip(axes, ("needed", "unused")):
        keys = [k for k in groups if k[0] == use]
        labels, best, med, lo, hi, wall = [], [], [], [], [], []
        for k in keys:
            sc = "water" if k[1] == "binder" else k[1]  # the binder baseline is the water baseline (see policy_cost.cpp)
            cpu = [float(r["ratio_cpu"]) for r in groups[k]]
            ms = min(float(r["cpu_ms_per_substep"]) for r in groups[k])
            wms = min(float(r["wall_ms_per_substep"]) for r in groups[k])
            labels.append(f"{k[3]}\n({k[1]})\n{ms:.2f} ms")
            best.append(ms / min(base[sc]))
            med.append(statistics.median(cpu))
            lo.append(min(cpu))
            hi.append(max(cpu))
            wall.append(wms / min(base_wall[sc]))
            print(f"{use:7s} {k[3]:20s} scene {k[1]:8s} best-of CPU ratio {best[-1]:.3f}; same-rep CPU ratios median {med[-1]:.3f} "
                  f"(min {lo[-1]:.3f}, max {hi[-1]:.3f}); best-of wall ratio {wall[-1]:.3f}; best CPU {ms:.3f} ms/sub-step")
        x = list(range(len(labels)))
        colour = "#4a78b5" if use == "needed" else "#8aa060"
        ax.bar(x, [b - 1 for b in best], bottom=1, color=colour, width=0.6, label="CPU time, best of R")
        ax.errorbar([xi + 0.18 for xi in x], med, yerr=[[m - a for m, a in zip(med, lo)], [b - m for m, b in zip(med, hi)]], fmt="o",
                    color="#333333", ms=3, capsize=3, lw=0.8, label="same-rep CPU ratios: median, min..max")
        ax.scatter(x, wall, marker="D", color="black", zorder=3, s=22, label="wall time, best of R")
        for xi, b in zip(x, best):
            ax.text(xi - 0.05, max(b, 1) + 0.03, f"{b:.2f}x", ha="center", fontsize=8)
        ax.axhline(1.0, color="grey", lw=0.8)
        ax.set_xticks(x)
        ax.set_xticklabels(labels, fontsize=7)
        ax.set_title("policy the scene needs" if use == "needed" else "policy on, plain water does not use it")
        ax.grid(True, axis="y", alpha=0.3)
    axes[0].set_ylabel("sub-step cost / same scene with none")
    axes[0].legend(fontsize=7, loc="upper right")
    bl = ", ".join(f"{s} {min(v):.2f}" for s, v in sorted(base.items()))
    fig.suptitle(f"Cost per sub-step of each policy against none: dam-break geometry, N = {n} fluid particles, PCISPH, dt = 0.5 ms, "
                 f"{'/'.join(threads)} thread(s), {reps} interleaved repetitions\nbaseline CPU ms per sub-step: {bl} "
                 "(ms under each label: the variant's best CPU ms per sub-step)", fontsize=8.5)
    fig.tight_layout(rect=(0, 0, 1, 0.94))
    out = os.path.join(outdir, "policy_cost.png")
    fig.savefig(out, dpi=110)
    plt.close(fig)
    print("wrote", out)


if __name__ == "__main__":
    main()
