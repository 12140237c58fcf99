#!/usr/bin/env python3
"""Dam break front against Martin & Moyce at several spacings, from bench/sweeps/dam_break_sweep's CSV.

    /usr/bin/python3 bench/plots/dam_break.py [csv file or folder] [png folder]

defaults: docs/images/dam_break_sweep.csv and docs/images/. Writes dam_break_convergence.png: left, the front
deviation (Z_sim - Z_MM) / Z_MM at each Martin & Moyce row, one line per spacing (max-x front); right, the mean and
max |deviation| over T <= 3 against the spacing.
"""
import csv
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from _plot_args import paths  # noqa: E402

src, dst = paths("dam_break_sweep.csv")
with open(src, newline="") as f:
    rows = [r for r in csv.DictReader(f) if r["front"] == "max"]
rows.sort(key=lambda r: -float(r["spacing"]))
keys = [k for k in rows[0] if k.startswith("dev_T")]
times = [float(k[len("dev_T"):]) for k in keys]

fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4.2))
for r in rows:
    s = float(r["spacing"])
    dev = [100 * float(r[k]) for k in keys]
    left.plot(times, dev, marker="o", label=f"{1000 * s:.2f} mm ({r['particles']} particles)")
left.axhline(0, color="black", lw=0.8)
left.axvline(3, color="grey", lw=0.8, ls=":")
left.set_xlabel("T = t sqrt(2g/a)")
left.set_ylabel("front deviation from Martin & Moyce, %")
left.set_title("dam break, PCISPH defaults")
left.legend()
sp = [1000 * float(r["spacing"]) for r in rows]
right.plot(sp, [100 * float(r["mean_T3"]) for r in rows], marker="o", label="mean |deviation|, T <= 3")
right.plot(sp, [100 * float(r["max_T3"]) for r in rows], marker="s", label="max |deviation|, T <= 3")
right.invert_xaxis()
right.set_ylim(bottom=0)
right.set_xlabel("spacing, mm (finer to the right)")
right.set_ylabel("%")
right.set_title("error under refinement")
right.legend()
fig.tight_layout()
out = os.path.join(dst, "dam_break_convergence.png")
fig.savefig(out, dpi=110)
print(f"wrote {out}")
