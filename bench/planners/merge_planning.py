"""Merges runs of adcc_bench_planning (Tables IV and V) into one set of tables.

The six environments take hours on the shared 2-core machine, so they are run as several
processes or sessions, each writing bench/results/<out>.{md,csv}. This script reads their CSVs
(full precision), keeps the last value of each (table, env, N or epsilon) row so that it can be
re-run on its own output, and writes <dest>.{md,csv}, <dest>_plot.csv and <dest>.png with the
paper's figures beside ours, the commands of the merged runs and their machine-load tables.

    /usr/bin/python3 bench/planners/merge_planning.py --dest planning_tables planning_tables planning_12bcd

Names are results files without extension (bench/results/ unless a path is given).
"""
import argparse
import csv
import os
import re
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
RESULTS = os.path.join(os.path.dirname(HERE), "results")
ORDER = ["fig11a", "fig11b", "fig12a", "fig12b", "fig12c", "fig12d"]
# /work/shared/docs/PAPER_TABLES.md, as bench/planners/planning_tables.cc has them.
PAPER_IV = {  # N -> (delta, T)
    "fig11a": {50: (0.00402, 4.13), 100: (0.00232, 5.15)},
    "fig11b": {50: (0.00078, 12.26), 100: (0.00078, 13.87)},
    "fig12a": {50: (0.00833, 0.17), 100: (0.00833, 0.17)},
    "fig12b": {50: (0.00162, 7.52), 100: (0.00038, 16.45)},
    "fig12c": {50: (0.00694, 2.72), 100: (0.00279, 3.82)},
    "fig12d": {50: (0.01200, 0.67), 100: (0.00833, 0.92)},
}
PAPER_EPS = [0.01, 0.005, 0.001, 0.0005, 0.0001, 0.00005, 0.00001, 0.0]
PAPER_V = {
    "fig11a": [5.59, 5.04, 5.60, 7.95, 11.17, 13.38, 17.07, 24.85],
    "fig11b": [11.78, 12.37, 11.47, 13.17, 16.03, 16.99, 20.59, 27.54],
    "fig12a": [0.16, 0.22, 0.42, 0.49, 1.32, 1.87, 3.48, 21.48],
    "fig12b": [6.71, 7.33, 9.55, 12.63, 27.53, 31.91, 67.52, 251.56],
    "fig12c": [2.00, 1.59, 1.80, 1.76, 2.95, 2.89, 3.83, 5.54],
    "fig12d": [0.43, 0.65, 0.71, 0.86, 2.05, 2.42, 3.23, 10.90],
}


def g(v):
    return f"{v:.3g}"


def path_of(name):
    return name if os.path.dirname(name) else os.path.join(RESULTS, name)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dest", default="planning_tables")
    ap.add_argument("--note", default="", help="a paragraph on runs whose .md has no load table")
    ap.add_argument("inputs", nargs="+")
    a = ap.parse_args()

    iv, v = {}, {}  # (env, n) -> row; (env, epsilon) -> row
    commands, load_rows = [], []  # every run's load row (an environment may have several runs)
    for name in a.inputs:
        base = path_of(name)
        for r in csv.DictReader(open(base + ".csv")):
            key = (r["env"], float(r["n_or_epsilon"]))
            (iv if r["table"] == "IV" else v)[key] = r
        md = open(base + ".md").read() if os.path.exists(base + ".md") else ""
        for cmd in re.findall(r"build/bench/adcc_bench_planning[^`\n]*", md):
            if "--envs" in cmd and cmd.strip() not in commands:
                commands.append(cmd.strip())
        for line in md.splitlines():
            m = re.match(r"\| (fig\w+) \| (\d\d:\d\d UTC.*)", line)
            if m and (m.group(1), line) not in load_rows:
                load_rows.append((m.group(1), line))
    envs = [e for e in ORDER if any(k[0] == e for k in v)] + sorted(
        {k[0] for k in v} - set(ORDER))
    epsilons = sorted({k[1] for k in v}, reverse=True)

    out = []
    out.append("# Tables IV and V: SBL (fixed resolution) vs A-SBL (certified)\n")
    out.append(
        "Machine: AMD EPYC, 2 cores shared with other engineers' builds and benchmarks (load "
        "averages below); times are the planner thread's CPU time, so the load slows the runs "
        "down but does not enter the figures. One query per environment "
        "(`examples/queries/<env>.yaml`, the first with a goal). Our scenes are procedural stand-ins "
        "with the paper's triangle counts; delta is in radians of c-space, epsilon in workspace "
        "units (metres for the IRB 2400 URDF). The paper ran a 1 GHz Pentium III.\n")
    out.append("Runs merged here (`/usr/bin/python3 bench/planners/merge_planning.py --dest " + a.dest + " " +
               " ".join(a.inputs) + "`):\n")
    for c in commands:
        out.append("    " + c)
    out.append("\n(one command runs all six in sequence: `build/bench/adcc_bench_planning --series 50,100 --runs 20`).\n")
    if a.note:
        out.append(a.note + "\n")
    out.append("## Table IV: SBL, delta cut by 1.2 until N consecutive runs return no colliding path\n")
    out.append(
        "Each returned path tested by ADAPTIVE-BISECTION at epsilon 0. `runs` counts every SBL run "
        "of the shrinking, `unsolved` the runs of the retained series that hit the time limit (20 s; "
        "they count at their CPU time in the mean).\n")
    out.append("| env | N | delta | SBL mean T (s) | runs | unsolved | untested (undecided) | paper delta | paper T (s) |")
    out.append("|---|---|---|---|---|---|---|---|---|")
    sbl_ref = {}
    for e in envs:
        for (env, n), r in sorted((k, r) for k, r in iv.items() if k[0] == e):
            p = PAPER_IV.get(e, {}).get(int(n))
            found = float(r["delta"]) > 0
            out.append(f"| {e} | {int(n)} | {g(float(r['delta'])) if found else 'not reached'} | "
                       f"{g(float(r['mean_s'])) if found else '-'} | {r['runs']} | {r['solved_or_unsolved']} | "
                       f"{r['undecided']} | {g(p[0]) if p else ''} | {g(p[1]) if p else ''} |")
            if int(n) == 100 and found:
                sbl_ref[e] = (int(n), float(r["mean_s"]))
    out.append("\n## Table V: A-SBL mean time (s) by epsilon (refined checker)\n")
    out.append(
        "Each cell: ours / the paper's (the paper: 100 runs). `colliding` counts A-SBL paths that "
        "ADAPTIVE-BISECTION at epsilon 0 finds colliding over all epsilons (must be 0; `undecided`: "
        "paths that test could not decide within its budget, neither free nor colliding). The last "
        "column is the target: A-SBL at epsilon 1e-3 over SBL at its 100-consecutive delta (< 1: "
        "A-SBL faster).\n")
    out.append("| env | runs per epsilon | " + " | ".join(g(x) for x in epsilons) +
               " | solved | colliding | A-SBL(1e-3) / SBL(N=100) |")
    out.append("|---|---|" + "---|" * len(epsilons) + "---|---|---|")
    plot = ["env,epsilon,asbl_s,sbl_s"]
    for e in envs:
        cells, solved, total, colliding, undecided, runs, a3 = [], 0, 0, 0, 0, set(), None
        for x in epsilons:
            r = v.get((e, x))
            if r is None:
                cells.append("-")
                continue
            t = float(r["mean_s"])
            runs.add(r["runs"])
            solved += int(r["solved_or_unsolved"])
            total += int(r["runs"])
            colliding += int(r["colliding"])
            undecided += int(r["undecided"])
            if x == 1e-3:
                a3 = t
            paper = PAPER_V.get(e)
            cells.append(g(t) + (f" / {g(paper[PAPER_EPS.index(x)])}" if paper and x in PAPER_EPS else ""))
            plot.append(f"{e},{x},{t},{sbl_ref[e][1] if e in sbl_ref else -1}")
        ratio = g(a3 / sbl_ref[e][1]) if a3 is not None and e in sbl_ref else "-"
        out.append(f"| {e} | {'/'.join(sorted(runs))} | " + " | ".join(cells) +
                   f" | {solved}/{total} | {colliding}" + (f" ({undecided} undecided)" if undecided else "") +
                   f" | {ratio} |")
    if load_rows:
        out.append("\n## Machine load (shared machine; the times above are CPU time)\n")
        out.append("| env | start | Table IV done | Table V done | wall (s) |\n|---|---|---|---|---|")
        out.extend(line for e in envs for env, line in load_rows if env == e)

    dest = path_of(a.dest)
    rows = ["table,env,n_or_epsilon,delta,mean_s,runs,solved_or_unsolved,colliding,undecided"]
    fields = rows[0].split(",")
    for e in envs:
        for k in sorted(k for k in iv if k[0] == e):
            rows.append(",".join(iv[k][f] for f in fields))
        for x in epsilons:
            if (e, x) in v:
                rows.append(",".join(v[(e, x)][f] for f in fields))
    open(dest + ".md", "w").write("\n".join(out) + "\n")
    open(dest + ".csv", "w").write("\n".join(rows) + "\n")
    open(dest + "_plot.csv", "w").write("\n".join(plot) + "\n")
    subprocess.run([sys.executable, os.path.join(HERE, "plot_planning.py"), dest + "_plot.csv", dest + ".png"],
                   check=True)
    print(open(dest + ".md").read())


if __name__ == "__main__":
    main()
