#!/usr/bin/env python3
"""bench/results/grazing.csv -> grazing.png: ms per short (grazing, free) segment vs d, per method, one
panel per cell; median with a bar up to p90, log scales, the issue's 10 ms target dotted."""
import csv
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

cells = defaultdict(lambda: defaultdict(list))
with open(sys.argv[1]) as f:
    for r in csv.DictReader(f):
        if r["side"] == "short" and int(r["segments"]) > 0:
            cells[r["cell"]][r["method"]].append((float(r["d"]), float(r["ms_median"]), float(r["ms_p90"])))
names = list(cells)
cols = min(4, len(names))
rows = (len(names) + cols - 1) // cols
fig, axes = plt.subplots(rows, cols, figsize=(3.4 * cols, 2.8 * rows), squeeze=False)
colors = {"adaptive": "#cc6677", "refined": "#4477aa", "default": "#228833"}
for ax, name in zip(axes.flat, names):
    for method, pts in cells[name].items():
        pts.sort()
        d = [p[0] for p in pts]
        med = [max(p[1], 1e-4) for p in pts]
        up = [max(p[2] - p[1], 0) for p in pts]
        ax.errorbar(d, med, yerr=[[0] * len(d), up], fmt="o-", capsize=3, color=colors.get(method), label=method)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.invert_xaxis()
    ax.axhline(10, color="gray", lw=0.8, ls=":")
    ax.set_title(name, fontsize=9)
    ax.set_xlabel("d (t* - d)", fontsize=8)
    ax.set_ylabel("ms / segment", fontsize=8)
    ax.tick_params(labelsize=7)
for ax in list(axes.flat)[len(names):]:
    ax.axis("off")
axes.flat[0].legend(fontsize=7)
fig.suptitle("Grazing segments ending at t* - d, epsilon 0: median CPU ms (bar to p90); refined is the default; dotted: 10 ms",
             fontsize=10)
fig.tight_layout()
fig.savefig(sys.argv[2], dpi=110)
