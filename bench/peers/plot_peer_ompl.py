"""Plots bench/results/peer_ompl.csv: time per segment vs OMPL's fraction, one panel per cell,
misses annotated; adcc's checkers as horizontal lines."""
import csv
import math
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

rows = list(csv.DictReader(open(sys.argv[1])))
cells = list(dict.fromkeys(r["cell"] for r in rows))
cols = 4
fig, axes = plt.subplots(math.ceil(len(cells) / cols), cols, figsize=(4 * cols, 3.2 * math.ceil(len(cells) / cols)),
                         squeeze=False)
styles = {"adcc adaptive e=0": ("tab:orange", "--"), "adcc refined e=0": ("tab:green", "-"),
          "adcc default": ("tab:red", ":"),
          "adcc default without cells": ("tab:gray", ":")}
for ax, cell in zip(axes.flat, cells):
    rs = [r for r in rows if r["cell"] == cell]
    peer = sorted((float(r["fraction"]), float(r["ms_per_segment"]), int(r["missed"])) for r in rs
                  if r["checker"] == "OMPL+FCL")
    ax.plot([p[0] for p in peer], [p[1] for p in peer], "o-", color="tab:blue", label="OMPL+FCL")
    for f, ms, miss in peer:
        ax.annotate(f"{miss} missed", (f, ms), textcoords="offset points", xytext=(3, 5), fontsize=7)
    for r in rs:
        if r["checker"] in styles:
            c, ls = styles[r["checker"]]
            ax.axhline(float(r["ms_per_segment"]), color=c, ls=ls,
                       label=f'{r["checker"]} ({r["missed"]} missed)')
    gt = rs[0]
    ax.set_title(f'{cell} ({gt["gt_colliding"]}/{gt["segments"]} colliding)', fontsize=9)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.invert_xaxis()
    ax.set_xlabel("longest valid segment fraction", fontsize=8)
    ax.set_ylabel("ms / segment", fontsize=8)
    ax.tick_params(labelsize=7)
    ax.legend(fontsize=6)
for ax in list(axes.flat)[len(cells):]:
    ax.axis("off")
fig.tight_layout()
fig.savefig(sys.argv[2], dpi=110)
print("wrote", sys.argv[2])
