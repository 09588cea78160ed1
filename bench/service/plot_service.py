#!/usr/bin/env python3
"""Plots bench/results/service_probes.csv: the CDF of one-segment probe latencies through
adccd without and under another client's load, beside the in-process compute time."""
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
        rows[r["condition"]].append(float(r["latency_ms"]))
styles = {
    "in-process compute": dict(color="#999999", ls=":"),
    "adccd without load": dict(color="#4477aa"),
    "adccd under load": dict(color="#cc6677"),
}
fig, ax = plt.subplots(figsize=(5.5, 3.4))
for name, values in rows.items():
    values.sort()
    n = len(values)
    ax.step(values, [(i + 1) / n for i in range(n)], where="post", label=f"{name} (n={n})", **styles.get(name, {}))
ax.set_xscale("log")
ax.set_xlabel("latency per one-segment request (ms, log scale)")
ax.set_ylabel("fraction of probes")
ax.axhline(0.5, color="#dddddd", lw=0.8, zorder=0)
ax.axhline(0.99, color="#dddddd", lw=0.8, zorder=0)
ax.legend(fontsize=8, loc="lower right")
ax.set_title("adccd fairness: probe latency CDF with and without a streaming batch client", fontsize=9)
fig.tight_layout()
fig.savefig(out, dpi=110)
