"""Table V as a picture: A-SBL's mean time against epsilon per environment, with SBL's mean
time at its N-consecutive delta (Table IV) as a dashed line of the same colour."""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

rows = list(csv.DictReader(open(sys.argv[1])))
fig, ax = plt.subplots(figsize=(7.5, 4.2))
envs = sorted({r["env"] for r in rows}, key=[r["env"] for r in rows].index)
for i, env in enumerate(envs):
    pts = [r for r in rows if r["env"] == env]
    # epsilon 0 sits at the left edge of a log axis: plot it at 1e-6 and say so
    xs = [max(float(r["epsilon"]), 1e-6) for r in pts]
    ys = [float(r["asbl_s"]) for r in pts]
    line, = ax.plot(xs, ys, "o-", label=f"{env} A-SBL")
    sbl = float(pts[0]["sbl_s"])
    if sbl > 0:
        ax.axhline(sbl, color=line.get_color(), ls="--", lw=0.9)
ax.set_xscale("log")
ax.set_yscale("log")
ax.set_xlabel("epsilon (workspace units; 1e-6 stands for 0)")
ax.set_ylabel("mean planning time (s, CPU)")
ax.set_title("A-SBL by epsilon (solid) vs SBL at its reliable delta (dashed)")
ax.legend(fontsize=7, ncol=2)
fig.tight_layout()
fig.savefig(sys.argv[2], dpi=120)
