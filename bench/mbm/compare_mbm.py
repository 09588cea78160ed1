#!/usr/bin/env python3
"""Two runs of adcc_bench_mbm side by side, on the problems both ran (same scenario, problem and
method): solved, median planning time and the ratio after/before per scenario and method. The
runs were measured at different times on a shared machine: read the ratios of OMPL's rows (whose
code did not change) as the noise between them.

    compare_mbm.py BEFORE.csv AFTER.csv [OUT.md]     # e.g. git show REV:bench/results/mbm.csv > before.csv
"""
import csv
import statistics
import sys


def load(path):
    with open(path, newline="") as f:
        return {(r["scenario"], int(r["problem"]), r["method"]): r for r in csv.DictReader(f)}


def main(before_path, after_path, out=None):
    before, after = load(before_path), load(after_path)
    keys = sorted(set(before) & set(after))
    lines = [f"# MotionBenchMaker: `{after_path}` against `{before_path}`", "",
             f"{len({(s, p) for s, p, _ in keys})} problems both runs planned. Median planning time over the valid "
             "problems; solved of valid.", "",
             "| scenario | method | problems | solved before | solved after | median ms before | median ms after | after / before |",
             "|---|---|---|---|---|---|---|---|"]
    groups = {}
    for k in keys:
        groups.setdefault((k[0], k[2]), []).append(k)
    for (scenario, method), ks in sorted(groups.items()):
        valid = [k for k in ks if before[k]["valid"] == "1" and after[k]["valid"] == "1"]
        if not valid:
            continue
        tb = statistics.median(float(before[k]["plan_ms"]) for k in valid)
        ta = statistics.median(float(after[k]["plan_ms"]) for k in valid)
        sb = sum(before[k]["solved"] == "1" for k in valid)
        sa = sum(after[k]["solved"] == "1" for k in valid)
        lines.append(f"| {scenario} | {method} | {len(valid)} | {sb} | {sa} | {tb:.1f} | {ta:.1f} | {ta / tb:.2f}x |")
    text = "\n".join(lines) + "\n"
    if out:
        with open(out, "w") as f:
            f.write(text)
        print("wrote " + out)
    else:
        print(text)


if __name__ == "__main__":
    main(*sys.argv[1:4])
