#!/usr/bin/env python3
"""Charts the thread scaling written by bench/sweeps/thread_scaling.

    python3 bench/plots/threads.py [thread_scaling.csv | csv folder] [output folder]

defaults: docs/images/thread_scaling.csv and docs/images/. Writes thread_scaling.png: left, the wall time of
one dam-break sub-step against the fluid particle count at each thread count (best of R repetitions: on a
shared machine other processes only ever add time); right, the speed-up over 1 thread (best-of-R wall times,
lines; same-repetition ratios, median with min..max whiskers) and the ideal speed-up as dashed lines. Prints
the numbers, and whether every thread count gave the same state hash.
"""
import csv
import os
import statistics

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from _plot_args import paths  # noqa: E402


def style(ax, ylabel, title):
    """Log particle axis, labels, grid and legend of one panel."""
    ax.set_xscale("log")
    ax.set_xlabel("fluid particles")
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)


def main():
    path, outdir = paths("thread_scaling.csv")
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    sizes = sorted({int(r["N"]) for r in rows})
    threads = sorted({int(r["threads"]) for r in rows})
    reps = len({r["rep"] for r in rows})

    def pick(n, t, key):
        return [float(r[key]) for r in rows if int(r["N"]) == n and int(r["threads"]) == t]

    fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4.4))
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    best = {(n, t): min(pick(n, t, "wall_ms_per_substep")) for n in sizes for t in threads}
    for i, t in enumerate(threads):
        left.plot(sizes, [best[(n, t)] for n in sizes], "o-", color=colours[i % len(colours)], label=f"{t} thread{'s' if t > 1 else ''}")
        cpu = [min(pick(n, t, "cpu_ms_per_substep")) for n in sizes]
        left.plot(sizes, cpu, "x:", color=colours[i % len(colours)], lw=0.8, label=f"{t}: CPU time (all threads)")
    left.set_yscale("log")
    style(left, "ms per sub-step (wall, best of R)", "dam break, default policies")

    for i, t in enumerate(threads):
        if t == 1:
            continue
        c = colours[i % len(colours)]
        s_best = [best[(n, 1)] / best[(n, t)] for n in sizes]
        same = [pick(n, t, "speedup_same_rep") for n in sizes]
        med = [statistics.median(v) for v in same]
        right.plot(sizes, s_best, "o-", color=c, label=f"{t} threads, best-of-R wall")
        right.errorbar(sizes, med, yerr=[[m - min(v) for m, v in zip(med, same)], [max(v) - m for m, v in zip(med, same)]], fmt="s",
                       color=c, ms=3, capsize=3, lw=0.8, alpha=0.7, label=f"{t} threads, same-rep ratio (median, range)")
        right.axhline(t, color=c, ls="--", lw=0.8)
        for n, sb, m in zip(sizes, s_best, med):
            print(f"N = {n:7d}, {t} threads: best-of wall {best[(n, 1)]:.3f} -> {best[(n, t)]:.3f} ms per sub-step, "
                  f"speed-up {sb:.2f} (same-rep median {m:.2f}), efficiency {sb / t:.0%}")
    right.axhline(1, color="grey", lw=0.8)
    style(right, "speed-up over 1 thread", "speed-up (dashed: ideal)")

    hashes = {}
    for r in rows:
        hashes.setdefault((r["N"], r["rep"]), set()).add(r["hash"])
    same_bits = all(len(h) == 1 for h in hashes.values())
    print(f"state hash equal at every thread count: {'yes' if same_bits else 'NO'}")
    fig.suptitle(f"Thread scaling, {reps} interleaved repetitions; state hash equal at every thread count: "
                 f"{'yes' if same_bits else 'NO'}", fontsize=10)
    fig.tight_layout()
    out = os.path.join(outdir, "thread_scaling.png")
    fig.savefig(out, dpi=110)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
