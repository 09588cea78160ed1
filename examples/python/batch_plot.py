# %% [markdown]
# # Checking a batch and plotting the verdicts along a path
#
# Notebook-style (the `# %%` cells run in VS Code / Jupyter as they are, or as a plain script):
# a path through a few random configurations of `builtin:demo` is cut into short segments,
# the segments are checked as one batch on the worker pool, and the verdict of each piece is
# drawn along the path with the free prefix of the colliding ones.
#
#     PYTHONPATH=build/python python3 examples/python/batch_plot.py [out.png]

# %%
import sys

import matplotlib

matplotlib.use("Agg")  # no display needed
import matplotlib.pyplot as plt
import numpy as np

import adcc

scene = adcc.Scene(sys.argv[2] if len(sys.argv) > 2 else "builtin:demo")
print(scene, "joints:", scene.joint_names)

# %% A path through 6 waypoints, cut into 50 pieces per leg
rng = np.random.default_rng(7)
lo, hi = scene.lower, scene.upper
waypoints = lo + rng.uniform(0.2, 0.8, (6, scene.dof)) * (hi - lo)
pieces = 50
s = np.linspace(0.0, 1.0, pieces + 1)
dense = np.concatenate([a + s[:-1, None] * (b - a) for a, b in zip(waypoints[:-1], waypoints[1:])] + [waypoints[-1:]])
segments = np.stack([dense[:-1], dense[1:]], axis=1)  # (n, 2, dof)
print("segments:", segments.shape)

# %% Check them all at once (GIL released, 2 worker threads), with the free prefixes
checker = adcc.Checker(scene, threads=2)
batch = checker.check_batch(segments, free_prefix=True, epsilon=1e-3)
print(batch, batch.counts())
print("checked in %.1f ms, %d BV tests" % ((batch.finished - batch.started) * 1e3, batch.stats.bv_tests))

# %% The whole path at once agrees with its pieces: free iff every piece is free
whole = checker.check_path(waypoints)
print("whole path:", whole)
assert whole.free == bool(batch.free.all())

# %% Plot: one bar per piece along the path parameter, the certified-free part of colliding ones
x = np.arange(len(segments)) / pieces  # in legs
colors = {int(adcc.Verdict.FREE): "tab:green", int(adcc.Verdict.COLLIDING): "tab:red",
          int(adcc.Verdict.UNDECIDED): "tab:orange", int(adcc.Verdict.INVALID): "tab:gray"}
fig, ax = plt.subplots(figsize=(9, 2.8))
ax.bar(x, 1.0, width=1.0 / pieces, align="edge", color=[colors[int(v)] for v in batch.verdicts])
colliding = batch.verdicts == int(adcc.Verdict.COLLIDING)
ax.bar(x[colliding], batch.free_prefix[colliding], width=1.0 / pieces, align="edge", color="tab:olive",
       label="certified-free prefix of a colliding piece")
ax.plot(x[colliding] + (batch.witness_t[colliding]) / pieces, np.full(colliding.sum(), 1.05), "kv", ms=4,
        label="witness")
for leg in range(1, len(waypoints) - 1):
    ax.axvline(leg, color="k", lw=0.5)
ax.set(xlabel="along the path (legs between waypoints)", yticks=[], ylim=(0, 1.15),
       title="%s: %d free, %d colliding pieces" % (scene.name, batch.counts()["free"], batch.counts()["colliding"]))
ax.legend(loc="upper right", fontsize=8)
fig.tight_layout()
out = sys.argv[1] if len(sys.argv) > 1 else "batch_verdicts.png"
fig.savefig(out, dpi=120)
print("wrote", out)
