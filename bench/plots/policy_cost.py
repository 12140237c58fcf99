#!/usr/bin/env python3
"""Charts the policy cost written by bench/sweeps/policy_cost.

    python3 bench/plots/policy_cost.py [policy_cost.csv | csv folder] [output folder]

defaults: docs/images/policy_cost.csv and docs/images/. Writes policy_cost.png: for every variant, the
cost of a sub-step relative to the all-`none` baseline of the same scene and the same repetition (bars:
median over repetitions of the CPU-time ratio, whiskers: min..max; diamonds: median wall-time ratio),
left the policies a scene needs, right the policies switched on in plain water, which does not use them.
Prints the medians.
"""
import csv
import os
import statistics
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def load(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    root = os.path.normpath(os.path.join(here, "..", ".."))
    path = sys.argv[1] if len(sys.argv) > 1 else os.path.join(root, "docs", "images", "policy_cost.csv")
    outdir = sys.argv[2] if len(sys.argv) > 2 else os.path.join(root, "docs", "images")
    if os.path.isdir(path):
        path = os.path.join(path, "policy_cost.csv")
    rows = load(path)
    groups = {}
    for r in rows:
        if r["use"] == "baseline":
            continue
        key = (r["use"], r["scene"], r["slot"], r["policy"])
        groups.setdefault(key, []).append(r)
    base = {}
    for r in rows:
        if r["use"] == "baseline":
            base.setdefault(r["scene"], []).append(float(r["cpu_ms_per_substep"]))
    reps = len({r["rep"] for r in rows})
    threads = sorted({r["threads"] for r in rows})
    n = rows[0]["N"] if rows else "?"
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.4), sharey=True, gridspec_kw={"width_ratios": [5, 4]})
    for ax, use in zip(axes, ("needed", "unused")):
        keys = [k for k in groups if k[0] == use]
        labels, med, lo, hi, wall = [], [], [], [], []
        for k in keys:
            cpu = [float(r["ratio_cpu"]) for r in groups[k]]
            w = [float(r["ratio_wall"]) for r in groups[k]]
            ms = statistics.median(float(r["cpu_ms_per_substep"]) for r in groups[k])
            labels.append(f"{k[3]}\n({k[1]})\n{ms:.2f} ms")
            med.append(statistics.median(cpu))
            lo.append(min(cpu))
            hi.append(max(cpu))
            wall.append(statistics.median(w))
            print(f"{use:7s} {k[3]:20s} scene {k[1]:8s} CPU ratio median {med[-1]:.3f} (min {lo[-1]:.3f}, max {hi[-1]:.3f}), "
                  f"wall ratio median {wall[-1]:.3f}, CPU {ms:.3f} ms/sub-step")
        x = list(range(len(labels)))
        colour = "#4a78b5" if use == "needed" else "#8aa060"
        ax.bar(x, [m - 1 for m in med], bottom=1, color=colour, width=0.6,
               yerr=[[m - a for m, a in zip(med, lo)], [b - m for m, b in zip(med, hi)]], capsize=4, label="CPU time, median (min..max)")
        ax.scatter(x, wall, marker="D", color="black", zorder=3, s=22, label="wall time, median")
        for xi, m in zip(x, med):
            ax.text(xi, max(m, 1) + 0.04, f"{m:.2f}x", ha="center", fontsize=8)
        ax.axhline(1.0, color="grey", lw=0.8)
        ax.set_xticks(x)
        ax.set_xticklabels(labels, fontsize=7)
        ax.set_title("policy the scene needs" if use == "needed" else "policy on, plain water does not use it")
        ax.grid(True, axis="y", alpha=0.3)
    axes[0].set_ylabel("sub-step cost / same scene with none")
    axes[0].legend(fontsize=7, loc="upper left")
    bl = ", ".join(f"{s} {statistics.median(v):.2f}" for s, v in sorted(base.items()))
    fig.suptitle(f"Cost per sub-step of each policy against none: dam-break geometry, N = {n} fluid particles, PCISPH, dt = 0.5 ms, "
                 f"{'/'.join(threads)} thread(s), {reps} interleaved repetitions\nbaseline CPU ms per sub-step: {bl} "
                 "(ms under each label: the variant's median CPU ms per sub-step)", fontsize=8.5)
    fig.tight_layout(rect=(0, 0, 1, 0.94))
    out = os.path.join(outdir, "policy_cost.png")
    fig.savefig(out, dpi=110)
    plt.close(fig)
    print("wrote", out)


if __name__ == "__main__":
    main()
