#!/usr/bin/env python3
"""Fig. 13 from bench/results/table6.csv: fixed-res miss rate and time vs delta, per scene."""
import csv
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

rows = defaultdict(list)
with open(sys.argv[1]) as f:
    for r in csv.DictReader(f):
        if r["method"] == "fixed":
            rows[r["scene"]].append((float(r["delta"]), float(r["miss_rate"]), float(r["time_ratio_to_adaptive"])))
fig, axes = plt.subplots(1, len(rows), figsize=(4 * len(rows), 3.2))
if len(rows) == 1:
    axes = [axes]
for ax, (scene, pts) in zip(axes, rows.items()):
    pts.sort()
    d = [p[0] for p in pts]
    ax.semilogx(d, [100 * p[1] for p in pts], "o-", color="#cc6677", label="fixed-res miss rate (%)")
    ax.set_xlabel("delta (c-space)")
    ax.set_ylabel("missed colliding segments (%)", color="#cc6677")
    ax2 = ax.twinx()
    ax2.loglog(d, [p[2] for p in pts], "s--", color="#4477aa", label="time / adaptive")
    ax2.axhline(1.0, color="#4477aa", lw=0.8, ls=":")
    ax2.set_ylabel("fixed-res time / adaptive time", color="#4477aa")
    ax.set_title(f"{scene}: adaptive misses none", fontsize=9)
fig.suptitle("Fig. 13: fixed-resolution checking trades misses for time; adaptive (eps 0.005) never misses",
             fontsize=10)
fig.tight_layout()
fig.savefig(sys.argv[2], dpi=110)
