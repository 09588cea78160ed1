"""Plots bench/results/ompl_planners.csv: median planning time (bar) and p90 (tick) per variant,
one panel per cell and planner; colliding returned paths (dense static check) annotated."""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

rows = list(csv.DictReader(open(sys.argv[1])))
cells = list(dict.fromkeys(r["cell"] for r in rows))
planners = list(dict.fromkeys(r["planner"] for r in rows))
variants = list(dict.fromkeys(r["variant"] for r in rows))
colors = {v: c for v, c in zip(variants, ["#6baed6", "#3182bd", "#08519c", "#fd8d3c", "#31a354", "#e6550d",
                                          "#006d2c"])}
fig, axes = plt.subplots(len(cells), len(planners), figsize=(3.6 * len(planners), 3.4 * len(cells)), squeeze=False)
for i, cell in enumerate(cells):
    for j, planner in enumerate(planners):
        ax = axes[i][j]
        rs = [r for r in rows if r["cell"] == cell and r["planner"] == planner]
        xs = range(len(rs))
        ax.bar(xs, [float(r["median_ms"]) for r in rs], color=[colors[r["variant"]] for r in rs])
        ax.scatter(xs, [float(r["p90_ms"]) for r in rs], marker="_", color="black", s=120, zorder=3)
        for x, r in zip(xs, rs):
            label = f'{r["solved"]}/{r["queries"]}'
            if int(r["dense_colliding"]) or int(r["colliding"]):
                label += f'\n{max(int(r["dense_colliding"]), int(r["colliding"]))} coll.'
            ax.annotate(label, (x, float(r["median_ms"])), textcoords="offset points", xytext=(0, 3), ha="center",
                        fontsize=6, color="red" if "coll" in label else "black")
        ax.set_yscale("log")
        ax.set_xticks(list(xs))
        ax.set_xticklabels([r["variant"].replace("adcc ", "").replace("OMPL ", "") for r in rs], rotation=60,
                           fontsize=6, ha="right")
        ax.set_title(f"{cell}: {planner}", fontsize=9)
        ax.set_ylabel("planning ms (median, p90 tick)", fontsize=7)
        ax.tick_params(axis="y", labelsize=7)
fig.tight_layout()
out = sys.argv[1].rsplit(".", 1)[0] + ".png"
fig.savefig(out, dpi=110)
print("wrote", out)
