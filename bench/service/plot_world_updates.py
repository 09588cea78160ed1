#!/usr/bin/env python3
"""The PNG of adcc_bench_world_updates: each world update's round trip through adccd beside the
in-process CompileWorld of the same worlds, and the daemon's memory over the run.

    plot_world_updates.py bench/results/world_updates   # reads .csv, _memory.csv, _local.csv
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def main(base):
    remote = rows(base + ".csv")
    memory = rows(base + "_memory.csv")
    local = rows(base + "_local.csv")
    fig, (a, b) = plt.subplots(1, 2, figsize=(12, 4.5))
    scenarios = sorted({r["scenario"] for r in remote})
    data = [[float(r["local_ms"]) for r in local if r["scenario"] == s] for s in scenarios]
    data_r = [[float(r["remote_ms"]) for r in remote if r["scenario"] == s] for s in scenarios]
    pos = range(len(scenarios))
    a.boxplot(data, positions=[p - 0.2 for p in pos], widths=0.35, showfliers=False,
              patch_artist=True, boxprops=dict(facecolor="#9ecae1"))
    a.boxplot(data_r, positions=[p + 0.2 for p in pos], widths=0.35, showfliers=False,
              patch_artist=True, boxprops=dict(facecolor="#fdae6b"))
    a.set_xticks(list(pos))
    a.set_xticklabels([s.replace("_", "\n") for s in scenarios], fontsize=8)
    a.axhline(10, color="grey", linestyle=":", linewidth=1)
    a.set_ylabel("ms per world")
    a.set_title("world into the robot: in process (blue), through adccd (orange)")
    u = [int(r["update"]) for r in memory]
    b.plot(u, [float(r["rss_kb"]) / 1024 for r in memory], label="adccd resident (VmRSS)")
    b.plot(u, [float(r["shm_bytes"]) / 1048576 for r in memory], label="its shared-memory segments")
    b.set_xlabel("world updates sent")
    b.set_ylabel("MiB")
    b.set_ylim(bottom=0)
    b.legend()
    b.set_title("daemon memory over the run")
    fig.tight_layout()
    fig.savefig(base + ".png", dpi=110)
    print("wrote " + base + ".png")


if __name__ == "__main__":
    main(sys.argv[1])
