#!/usr/bin/env python3
"""Charts the density pass against the particle count, from Google Benchmark's JSON output.

    build/<dir>/bench/paintsph_bench_micro --benchmark_filter='BM_density_csr(_generic)?<' \\
        --benchmark_out=docs/images/density_scaling.json --benchmark_out_format=json
    python3 bench/plots/density_scaling.py [density_scaling.json | folder] [output folder]

defaults: docs/images/density_scaling.json and docs/images/. Writes density_scaling.png: left, the wall time of
one density pass against N (log-log, with the line through the 10^4 point at slope 1: linear in N); right, the
CPU time per neighbour pair per core. `BM_density_csr` is the library's compiled loop (neighbor::density_sum),
`BM_density_csr_generic` the generic header loop it replaced. Prints the numbers.
"""
import json
import re

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from _plot_args import paths  # noqa: E402

NAME = re.compile(r"^BM_density_csr(_generic)?<(\d+)>/(\d+)/real_time$")


def main():
    src, dst = paths("density_scaling.json")
    with open(src) as f:
        data = json.load(f)
    series = {}  # (loop, threads) -> [(N, ms, ns per pair per core)]
    for b in data["benchmarks"]:
        m = NAME.match(b["name"])
        if not m:
            continue
        loop = "generic header loop" if m.group(1) else "compiled (density_sum)"
        key = (loop, int(m.group(2)))
        series.setdefault(key, []).append((int(m.group(3)), b["real_time"], b["core_ns_pair"]))
    fig, (left, right) = plt.subplots(1, 2, figsize=(10, 4))
    for (loop, threads), rows in sorted(series.items()):
        rows.sort()
        n = [r[0] for r in rows]
        label = f"{loop}, {threads} thread{'s' if threads > 1 else ''}"
        style = "-" if loop.startswith("compiled") else "--"
        left.plot(n, [r[1] for r in rows], style, marker="o", label=label)
        right.plot(n, [r[2] for r in rows], style, marker="o", label=label)
        left.plot(n, [rows[0][1] * x / n[0] for x in n], ":", color="grey", linewidth=0.8)
        for r in rows:
            print(f"{loop:24s} {threads} threads  N = {r[0]:>8d}: {r[1]:8.3f} ms, {r[2]:.2f} ns per pair per core")
    for ax, ylabel, title in ((left, "ms per density pass (wall)", "time against N (dotted: slope 1)"),
                              (right, "ns per neighbour pair per core (CPU)", "cost per pair")):
        ax.set_xscale("log")
        ax.set_xlabel("particles")
        ax.set_ylabel(ylabel)
        ax.set_title(title)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
    left.set_yscale("log")
    right.set_ylim(bottom=0)
    fig.suptitle(f"SPH density over CSR lists, cubic spline, ~30 neighbours ({data['context'].get('host_name', '')}, "
                 f"{data['context'].get('num_cpus', '?')} CPUs)", fontsize=9)
    fig.tight_layout()
    out = f"{dst}/density_scaling.png"
    fig.savefig(out, dpi=110)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
