#!/usr/bin/env python3
"""Planning time per MotionBenchMaker scenario and method (bench/mbm/mbm.cc's CSV): box plots on
a log scale, world load included, one panel per scenario. Writes <csv stem>.png beside the CSV."""
import csv
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

path = pathlib.Path(sys.argv[1])
rows = [r for r in csv.DictReader(path.open()) if r["valid"] == "1"]
scenarios = list(dict.fromkeys(r["scenario"] for r in rows))
methods = list(dict.fromkeys(r["method"] for r in rows))
fig, axes = plt.subplots(1, len(scenarios), figsize=(2.6 * len(scenarios), 4.2), sharey=True, squeeze=False)
for ax, s in zip(axes[0], scenarios):
    here = [m for m in methods if any(r["scenario"] == s and r["method"] == m for r in rows)]
    data = [[float(r["plan_ms"]) + float(r["load_ms"]) for r in rows if r["scenario"] == s and r["method"] == m]
            for m in here]
    ax.boxplot(data, labels=[m.replace(" RRTConnect", "\nRRTConnect") for m in here], showfliers=True,
               flierprops={"markersize": 2})
    ax.set_yscale("log")
    ax.set_title(s, fontsize=9)
    ax.tick_params(axis="x", labelrotation=70, labelsize=7)
axes[0][0].set_ylabel("planning + world load (ms)")
fig.suptitle("MotionBenchMaker Panda: certified (adcc) vs sampled (OMPL + FCL) planning, same problems and seeds",
             fontsize=10)
fig.tight_layout()
out = path.with_suffix(".png")
fig.savefig(out, dpi=110)
print(f"wrote {out}")
