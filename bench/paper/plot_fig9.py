#!/usr/bin/env python3
"""Plots bench/results/fig9.csv (Fig. 9: histogram of lambda / sampled curve length)."""
import csv
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

src, out = sys.argv[1], sys.argv[2]
rows = defaultdict(list)
with open(src) as f:
    for r in csv.DictReader(f):
        rows[r["model"]].append((int(r["ratio_bin_low"]), float(r["fraction"])))
fig, axes = plt.subplots(1, len(rows), figsize=(3.2 * len(rows), 3), sharey=True)
if len(rows) == 1:
    axes = [axes]
for ax, (model, bins) in zip(axes, rows.items()):
    xs = [b for b, _ in bins]
    ax.bar(xs, [100 * v for _, v in bins], width=0.9, align="edge", color="#4477aa")
    ax.set_title(model, fontsize=9)
    ax.set_xlabel("lambda / sampled length")
    ax.axvline(5, color="#cc6677", lw=1, ls="--")
axes[0].set_ylabel("% of segment-link samples")
fig.suptitle("Fig. 9: tightness of the Lemma 2 motion bounds (last bin: >= 30)", fontsize=10)
fig.tight_layout()
fig.savefig(out, dpi=110)
