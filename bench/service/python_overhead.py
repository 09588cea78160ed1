#!/usr/bin/env python3
"""The overhead of the Python bindings on a 1,000-segment batch (issue 16: <= 1.05x the C++ batch).

The same seeded segments go through CheckerPool::Check in C++ (adcc_bench_python_baseline, the
pool alone, timed around Check) and through adcc.Checker.check_batch in Python (timed around the
whole call: numpy in, GIL released, results and the verdict arrays out). No cache on either side,
so every repetition does the whole work. Rounds alternate C++ and Python so that the machine's
load drifts over both; the ratio is of the medians. Not a test.

    PYTHONPATH=build/python nice -n 10 python3 bench/service/python_overhead.py [--reps 15] [--rounds 3]

Writes bench/results/python_overhead.{md,json,png}.
"""

import argparse
import json
import os
import pathlib
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

import adcc

ROOT = pathlib.Path(__file__).resolve().parents[2]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--scenes", nargs="+", default=["builtin:demo", "builtin:fig12d"])
    ap.add_argument("--segments", type=int, default=1000)
    ap.add_argument("--threads", nargs="+", type=int, default=[1, 2])
    ap.add_argument("--reps", type=int, default=15)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--baseline", default=str(ROOT / "build" / "bench" / "adcc_bench_python_baseline"))
    ap.add_argument("--out", default=str(ROOT / "bench" / "results" / "python_overhead"))
    args = ap.parse_args()
    rows = []
    for name in args.scenes:
        scene = adcc.Scene(name)
        segs = scene.sample_segments(args.segments, seed=1)
        with tempfile.NamedTemporaryFile("w", suffix=".txt", delete=False) as f:
            for a, b in segs:
                f.write(" ".join(repr(float(x)) for x in np.concatenate([a, b])) + "\n")
        for threads in args.threads:
            checker = adcc.Checker(scene, threads=threads, cache=False)
            checker.check_batch(segs[:10], use_cache=False)  # the pool's threads start here, untimed
            cpp, py, outside = [], [], []
            for _ in range(args.rounds):
                out = subprocess.run([args.baseline, name, f.name, str(threads), str(args.reps + 1)], check=True,
                                     capture_output=True, text=True).stdout
                base = json.loads(out)
                cpp += base["seconds"][1:]  # the first one warms caches, as on the Python side
                for rep in range(args.reps + 1):
                    t0 = time.perf_counter()
                    batch = checker.check_batch(segs, use_cache=False)
                    verdicts = batch.verdicts
                    dt = time.perf_counter() - t0
                    if rep:
                        py.append(dt)
                        # The call's own time outside CheckerPool::Check (numpy in, results out):
                        # the overhead measured inside one call, immune to the load between runs.
                        outside.append(dt - (batch.finished - batch.started))
                if list(verdicts) != base["verdicts"]:
                    sys.exit("verdicts differ between C++ and Python on %s" % name)
            row = {"scene": name, "segments": len(segs), "threads": threads, "cpp_median_s": statistics.median(cpp),
                   "python_median_s": statistics.median(py), "cpp_min_s": min(cpp), "python_min_s": min(py),
                   "samples": len(py), "counts": batch.counts()}
            row["ratio"] = row["python_median_s"] / row["cpp_median_s"]
            row["outside_median_s"] = statistics.median(outside)
            row["in_call_ratio"] = 1.0 + row["outside_median_s"] / (row["python_median_s"] - row["outside_median_s"])
            row["ratio_min"] = row["python_min_s"] / row["cpp_min_s"]
            rows.append(row)
            print("%-16s threads %d: C++ %.2f ms, Python %.2f ms, ratio %.3f (of minima %.3f); outside the pool "
                  "%.3f ms (%.4fx)" % (name, threads, row["cpp_median_s"] * 1e3, row["python_median_s"] * 1e3,
                                       row["ratio"], row["ratio_min"], row["outside_median_s"] * 1e3,
                                       row["in_call_ratio"]), flush=True)
        os.unlink(f.name)
    out = pathlib.Path(args.out)
    out.with_suffix(".json").write_text(json.dumps(rows, indent=1) + "\n")
    lines = ["# Python overhead on a %d-segment batch" % args.segments, "",
             "`PYTHONPATH=build/python nice -n 10 python3 bench/service/python_overhead.py` (%d rounds x %d repetitions, "
             "no cache; the C++ side is CheckerPool::Check in adcc_bench_python_baseline, the Python side "
             "adcc.Checker.check_batch timed around the whole call, numpy in and verdict arrays out). "
             "Target: ratio <= 1.05. The last columns measure the overhead inside each Python call: its time "
             "outside CheckerPool::Check (BatchResult.started/finished), so they do not move with the machine's "
             "load between runs as the cross-process ratio does." % (args.rounds, args.reps), "",
             "| scene | threads | C++ median ms | Python median ms | ratio (medians) | ratio (minima) | "
             "outside the pool, ms | in-call ratio | verdicts |",
             "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        c = r["counts"]
        lines.append("| %s | %d | %.2f | %.2f | %.3f | %.3f | %.3f | %.4f | %d free, %d colliding |" % (
            r["scene"], r["threads"], r["cpp_median_s"] * 1e3, r["python_median_s"] * 1e3, r["ratio"], r["ratio_min"],
            r["outside_median_s"] * 1e3, r["in_call_ratio"], c["free"], c["colliding"]))
    out.with_suffix(".md").write_text("\n".join(lines) + "\n")
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(6, 3))
        labels = ["%s\n%d thr" % (r["scene"].replace("builtin:", ""), r["threads"]) for r in rows]
        xs = np.arange(len(rows))
        ax.bar(xs - 0.2, [r["ratio"] for r in rows], 0.4, color="tab:blue", label="C++ process vs Python (medians)")
        ax.bar(xs + 0.2, [r["in_call_ratio"] for r in rows], 0.4, color="tab:green", label="inside one call")
        ax.set_xticks(xs, labels)
        ax.axhline(1.0, color="k", lw=0.8)
        ax.axhline(1.05, color="tab:red", lw=0.8, ls="--", label="target 1.05")
        ax.set(ylabel="Python / C++ (median time)", ylim=(0.9, max(1.1, max(r["ratio"] for r in rows) + 0.02)),
               title="Python overhead, %d-segment batch" % args.segments)
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(out.with_suffix(".png"), dpi=110)
    except ImportError:
        pass
    print("wrote", out.with_suffix(".md"))


if __name__ == "__main__":
    main()
