#!/usr/bin/env python3
"""Load test of adccd: a sweep of offered request rates, N generator processes x M threads.

    bench/service/load/run_load.py                      # default profile, ~3 minutes on 2 cores
    bench/service/load/run_load.py --processes 4 --threads 4 --duration 60 --fractions 0.25,0.5,1,2,4

For each offered rate it starts a fresh adccd on loopback (private DDS domain and shm prefix,
so every step starts with an empty partial-queue cache), runs the generator processes
(build/cli/adcc_load_generator) against it with a common start time, stops the daemon, and
merges the per-request samples. The offered rates are fractions of the in-process capacity of
the same request mix (CheckerPool with as many threads as the daemon's workers, measured in
the same run on the same pool), unless --rates gives them in requests/s.

Writes bench/results/load_<scene>_<N>x<M>.{md,csv,png}. The daemon is always stopped and the
shm segments removed, also on errors. Exits 1 when any request was lost, duplicated or wrong.
"""
import argparse
import csv
import glob
import json
import os
import resource
import shutil
import signal
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
KINDS = ["probe", "path", "batch"]


def cpu_name():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return "unknown CPU"


def percentile(values, p):
    if not values:
        return float("nan")
    v = sorted(values)
    r = p / 100.0 * (len(v) - 1)
    lo, hi = int(r), min(int(r) + 1, len(v) - 1)
    return v[lo] + (v[hi] - v[lo]) * (r - lo)


class Daemon:
    """adccd on loopback; stop() is idempotent (SIGTERM, then SIGKILL)."""

    def __init__(self, args, log_path):
        self.log = open(log_path, "ab")
        self.proc = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=self.log)

    def stop(self):
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
            try:
                self.proc.wait(timeout=15)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        self.log.close()
        return self.proc.returncode


def remove_segments(cli, prefix):
    removed = 0
    try:
        out = subprocess.run([cli, "scenes", "list", "--prefix", prefix, "--json"], capture_output=True, text=True,
                             timeout=30)
        for s in json.loads(out.stdout or "{}").get("segments", []):
            subprocess.run([cli, "scenes", "remove", "--prefix", prefix, s["scene_id"]], capture_output=True,
                           timeout=30)
            removed += 1
    except (OSError, ValueError, subprocess.SubprocessError):
        pass
    for path in glob.glob(f"/dev/shm/{prefix}.*"):  # invalid segments too (the CLI lists only what it can read)
        try:
            os.remove(path)
            removed += 1
        except OSError:
            pass
    return removed


def ensure_matplotlib():
    """Re-runs this script under the system Python when this one lacks matplotlib (install-deps.sh
    installs python3-matplotlib for /usr/bin/python3; a pyenv or venv python3 may come first in PATH)."""
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        system = "/usr/bin/python3"
        if os.path.realpath(sys.executable) != os.path.realpath(system) and os.access(system, os.X_OK):
            os.execv(system, [system] + sys.argv)
        sys.exit("run_load.py: matplotlib is missing (apt-get install python3-matplotlib)")


def busy_cpu_seconds():
    """CPU seconds all cores have spent busy since boot (/proc/stat)."""
    with open("/proc/stat") as f:
        v = [int(x) for x in f.readline().split()[1:]]
    return (sum(v[:8]) - v[3] - v[4]) / os.sysconf("SC_CLK_TCK")  # minus idle and iowait


def children_cpu_seconds():
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def others_running(mine=()):
    """Other benchmarks or daemons on this host (they share the cores with this measurement);
    `mine`: pids of this script's own daemon and generators."""
    out = subprocess.run(["pgrep", "-fa", "adcc_bench|adccd|adcc_load_generator"], capture_output=True, text=True)
    return [line for line in out.stdout.splitlines() if int(line.split()[0]) not in mine]


DISTURBED = 0.3  # cores used by other processes past which a step counts as disturbed


def other_cores(cpu0, mine0, wall0):
    """Cores busy since (cpu0, mine0, wall0) with processes other than this script's children."""
    other = (busy_cpu_seconds() - cpu0) - (children_cpu_seconds() - mine0)
    return max(0.0, other) / max(time.time() - wall0, 1e-3)


def wait_idle(seconds):
    waited = time.time()
    while time.time() - waited < seconds and busy_now():
        time.sleep(3)


def busy_now():
    """Something else is using the machine: another adcc process, or > 0.3 cores busy over 2 s."""
    c0 = busy_cpu_seconds()
    time.sleep(2)
    return bool(others_running()) or (busy_cpu_seconds() - c0) / 2 > 0.3


def stop_on_signal(signum, frame):
    # SIGTERM (and SIGINT, which a background job may inherit as ignored) unwind through the
    # finally blocks, so the daemon is stopped and the segments removed.
    raise SystemExit(128 + signum)


def main():
    ensure_matplotlib()
    signal.signal(signal.SIGTERM, stop_on_signal)
    signal.signal(signal.SIGINT, stop_on_signal)
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default=os.path.join(ROOT, "build"), help="build directory")
    ap.add_argument("--scene", default="builtin:fig11c")
    ap.add_argument("--processes", type=int, default=2, help="generator processes (N)")
    ap.add_argument("--threads", type=int, default=2, help="threads (= clients) per process (M)")
    ap.add_argument("--server-threads", type=int, default=2, help="adccd --threads")
    ap.add_argument("--fractions", default="0.25,0.5,0.75,1,1.5,3",
                    help="offered rates as fractions of the in-process capacity of the mix")
    ap.add_argument("--rates", default="", help="offered rates in requests/s (overrides --fractions)")
    ap.add_argument("--duration", type=float, default=18, help="seconds of sending per rate")
    ap.add_argument("--requests", type=int, default=0, help="cap on requests per rate (all processes), 0 = none")
    ap.add_argument("--mix", default="0.6,0.35,0.05", help="weights of probe (1 segment), path (6 waypoints), "
                                                            "batch (--batch segments)")
    ap.add_argument("--batch", type=int, default=1000)
    ap.add_argument("--pool-segments", type=int, default=6000)
    ap.add_argument("--pool-paths", type=int, default=1500)
    ap.add_argument("--max-queued-paths", type=int, default=5000, help="adccd admission limit (busy past it)")
    ap.add_argument("--deadline", type=float, default=30, help="per-request deadline, seconds")
    ap.add_argument("--drain", type=float, default=40, help="seconds to wait for answers after the last send")
    ap.add_argument("--cache", type=int, default=0,
                    help="1: requests use the partial-queue cache (the service's default); 0 (default here): every "
                         "request is checked in full, so the work per request does not fall as the finite pool "
                         "repeats at high rates and the saturation point is the checker's")
    ap.add_argument("--domain", type=int, default=61, help="private DDS domain id")
    ap.add_argument("--shm-prefix", default="adccload")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--results", default=os.path.join(ROOT, "bench", "results"))
    ap.add_argument("--name", default="", help="output base name (default load_<scene>_<N>x<M>)")
    ap.add_argument("--keep-temp", action="store_true", help="keep the per-request samples and logs")
    ap.add_argument("--wait-idle", type=float, default=0,
                    help="wait up to this many seconds for the machine to be idle (no other adcc benchmark or "
                         "daemon, under 0.3 cores busy)")
    ap.add_argument("--retry-disturbed", type=int, default=0,
                    help=f"re-measure a step (or the baseline) up to this many times when other processes used "
                         f"more than {DISTURBED} cores during it, after waiting (--wait-idle) for an idle machine")
    ap.add_argument("--replot", default="", help="only redraw the PNG of this results CSV (same flags as the run)")
    a = ap.parse_args()
    if a.replot:
        replot(a.replot, a)
        return 0
    wait_idle(a.wait_idle)
    a.others = others_running()
    a.loadavg = os.getloadavg()[0]
    if a.others:
        print("run_load.py: figures measured now are disturbed; use --wait-idle S to wait", file=sys.stderr)
    for line in a.others:
        print(f"run_load.py: WARNING: another adcc process is running (shares the cores): {line}", file=sys.stderr)

    gen = os.path.join(a.build, "cli", "adcc_load_generator")
    adccd = os.path.join(a.build, "server", "adccd")
    cli = os.path.join(a.build, "cli", "adcc")
    for exe in (gen, adccd, cli):
        if not os.access(exe, os.X_OK):
            sys.exit(f"run_load.py: {exe} missing; build first (scripts/build.sh)")
    scene_name = a.scene.split(":", 1)[-1]
    name = a.name or f"load_{scene_name}_{a.processes}x{a.threads}" + ("_cache" if a.cache else "")
    tmp = tempfile.mkdtemp(prefix="adccload-")
    pool = os.path.join(tmp, "pool.bin")
    common = ["--scene", a.scene, "--pool", pool, "--pool-segments", str(a.pool_segments), "--pool-paths",
              str(a.pool_paths), "--seed", str(a.seed), "--cache", str(a.cache), "--mix", a.mix, "--batch",
              str(a.batch)]
    daemon = None
    procs = []
    steps, discarded = [], []
    t_run = time.time()
    try:
        # 1. The reference pool and the in-process capacity of the mix (same run, same pool).
        for attempt in range(a.retry_disturbed + 1):
            print("preparing the reference pool (in-process verdicts) ...", file=sys.stderr)
            if os.path.exists(pool):
                os.remove(pool)  # re-measure the baseline, not just re-read it
            cpu0, mine0, wall0 = busy_cpu_seconds(), children_cpu_seconds(), time.time()
            prep = json.loads(subprocess.run([gen, "--prepare-only", "1"] + common, check=True,
                                             capture_output=True, text=True).stdout.strip().splitlines()[-1])["pool"]
            prep["other_cpu_cores"] = other_cores(cpu0, mine0, wall0)
            if prep["other_cpu_cores"] <= DISTURBED or attempt == a.retry_disturbed:
                break
            print(f"  baseline disturbed ({prep['other_cpu_cores']:.2f} other cores): waiting, measuring again",
                  file=sys.stderr)
            wait_idle(a.wait_idle)
        w = [float(x) for x in a.mix.split(",")]
        w = [x / sum(w) for x in w]
        cost = w[0] / prep["ref_segments_per_s"] + w[1] / prep["ref_paths_per_s"] + \
            w[2] * a.batch / prep["ref_segments_per_s"]  # seconds of the reference pool per request
        capacity = (1.0 / cost) * a.server_threads / prep["ref_threads"]
        paths_per_request = w[0] + w[1] + w[2] * a.batch
        a.ref_segments_per_s = prep["ref_segments_per_s"]
        a.segments_per_request = w[0] + w[1] * (prep["waypoints"] - 1) + w[2] * a.batch
        rates = [float(r) for r in a.rates.split(",")] if a.rates else \
            [round(f * capacity, 2) for f in (float(x) for x in a.fractions.split(","))]
        print(f"in-process capacity of the mix: {capacity:.1f} requests/s; rates {rates}", file=sys.stderr)

        # 2. One fresh daemon per offered rate (re-run when other processes took the cores).
        def run_step(i, rate):
            nonlocal daemon, procs
            # The partial-queue cache lives in the daemon's memory: a fresh daemon starts empty
            # (the compiled scene itself is re-attached from shared memory).
            log = os.path.join(tmp, f"adccd_{i}.log")
            cpu0, mine0, wall0 = busy_cpu_seconds(), children_cpu_seconds(), time.time()
            daemon = Daemon([adccd, "--domain", str(a.domain), "--threads", str(a.server_threads), "--preload",
                             a.scene, "--shm-prefix", a.shm_prefix, "--max-queued-paths", str(a.max_queued_paths),
                             "--log-level", "warn"], log)
            start_at = time.time() + 4.0  # time to start, connect and find the scene
            procs = spawn_generators(gen, a, rate, start_at, os.path.join(tmp, f"samples_{i}"), common,
                                     ["--requests", str(a.requests)])
            # Mid-step: is another adcc process running?
            time.sleep(max(0.0, start_at + a.duration / 2 - time.time()))
            others = len(others_running({daemon.proc.pid} | {p.pid for p in procs}))
            outs = collect_generators(procs, a.duration + a.drain + 90)
            procs = []
            rc = daemon.stop()
            daemon = None
            s = merge(i, rate, capacity, outs, tmp, a, rc, log)
            s["other_adcc_processes"] = others
            s["other_cpu_cores"] = other_cores(cpu0, mine0, wall0)
            return s

        for i, rate in enumerate(rates):
            for attempt in range(a.retry_disturbed + 1):
                s = run_step(i, rate)
                s["attempt"] = attempt
                print(f"  offered {rate:7.2f} req/s: achieved {s['achieved_rps']:.2f} req/s, {s['paths_per_s']:.0f} "
                      f"paths/s, busy {s['busy']}, lost {s['lost']}, dup {s['duplicated']}, wrong {s['wrong']}, "
                      f"probe p99 {s['probe_p99_ms']:.0f} ms, other CPU {s['other_cpu_cores']:.2f} cores",
                      file=sys.stderr)
                if s["other_cpu_cores"] <= DISTURBED or attempt == a.retry_disturbed:
                    break
                discarded.append(s)  # its correctness counts still count
                wait_idle(a.wait_idle)
            steps.append(s)
    finally:
        for p in procs:
            if p.poll() is None:
                p.kill()
                p.wait()
        if daemon is not None:
            daemon.stop()
        removed = remove_segments(cli, a.shm_prefix)
        if not a.keep_temp:
            shutil.rmtree(tmp, ignore_errors=True)
        else:
            print(f"samples and logs kept in {tmp}", file=sys.stderr)
    write_results(steps, discarded, prep, capacity, paths_per_request, a, name, time.time() - t_run, removed)
    bad = sum(s["lost"] + s["duplicated"] + s["wrong"] for s in steps + discarded)
    return 1 if bad else 0


def spawn_generators(gen, a, rate, start_at, samples_prefix, common, extra=()):
    """Starts a.processes load generators (one JSON summary line each on stdout)."""
    procs = []
    for p in range(a.processes):
        cmd = [gen, "--domain", str(a.domain), "--rate", str(rate), "--processes", str(a.processes),
               "--process-index", str(p), "--threads", str(a.threads), "--duration", str(a.duration),
               "--deadline", str(a.deadline), "--drain", str(a.drain), "--start-at", f"{start_at:.3f}",
               "--samples", f"{samples_prefix}_{p}.csv", *extra]
        procs.append(subprocess.Popen(cmd + common, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True))
    return procs


def collect_generators(procs, timeout):
    """Waits for the generators; their summaries, or RuntimeError naming the one that failed."""
    outs = []
    for p in procs:
        so, se = p.communicate(timeout=timeout)
        if p.returncode != 0:
            raise RuntimeError(f"generator failed (rc {p.returncode}): {se.strip()[-2000:]}")
        outs.append(json.loads(so.strip().splitlines()[-1]))
    return outs


def merge(i, rate, capacity, outs, tmp, a, daemon_rc, log):
    """One offered rate: counts summed over the processes, latencies from every request."""
    s = {"step": i, "offered_rps": rate, "offered_fraction": rate / capacity, "daemon_rc": daemon_rc,
         "ref_segments_per_s": a.ref_segments_per_s, "segments_per_request": a.segments_per_request}
    for k in ("sent", "answered", "ok", "busy", "lost", "duplicated", "wrong", "prefix_mismatch", "paths_ok",
              "segments_ok", "client_cache_hits"):
        s[k] = sum(o[k] for o in outs)
    errors = {}
    for o in outs:
        for k, v in list(o["errors"].items()) + [("undecided:" + k, v) for k, v in o["undecided_paths"].items()]:
            errors[k] = errors.get(k, 0) + v
    s["errors"] = sum(v for k, v in errors.items() if not k.startswith("undecided:"))
    s["error_detail"] = ";".join(f"{k}={v}" for k, v in sorted(errors.items()))
    s["start_late_s"] = max(o["start_late_s"] for o in outs)
    s["send_lag_p99_ms"] = max(o["send_lag"]["p99_ms"] for o in outs)
    s["send_lag_max_ms"] = max(o["send_lag"]["max_ms"] for o in outs)
    # The server's view after the last process finished (status published every second).
    last = max(outs, key=lambda o: sum(x["paths_done"] for x in o["servers"]))
    s["cache_hit_rate"] = max((x["cache_hit_rate"] for x in last["servers"]), default=float("nan"))
    lat = {k: [] for k in KINDS}
    end = 0.0
    offered_segments = 0
    for p in range(len(outs)):
        with open(os.path.join(tmp, f"samples_{i}_{p}.csv")) as f:
            for r in csv.DictReader(f):
                per_path = outs[p]["pool"]["waypoints"] - 1 if r["kind"] == "path" else 1
                offered_segments += int(r["paths"]) * per_path
                if r["status"] == "ok":
                    lat[r["kind"]].append(float(r["latency_ms"]))
                    end = max(end, float(r["intended_s"]) + float(r["latency_ms"]) / 1e3)
    s["span_s"] = end
    # What was actually drawn (the mix is random: batches are few at low rates).
    s["offered_segments_per_s"] = offered_segments / a.duration
    s["achieved_rps"] = s["ok"] / end if end > 0 else 0.0
    s["paths_per_s"] = s["paths_ok"] / end if end > 0 else 0.0
    s["segments_per_s"] = s["segments_ok"] / end if end > 0 else 0.0
    # Segments not served from the partial-queue cache (resumed queues count as hits): the
    # work comparable with the in-process baseline, which runs without the cache.
    s["miss_segments_per_s"] = max(0, s["segments_ok"] - s["client_cache_hits"]) / end if end > 0 else 0.0
    for k in KINDS:
        s[f"{k}_n"] = len(lat[k])
        for p in (50, 90, 99):
            s[f"{k}_p{p}_ms"] = percentile(lat[k], p)
        s[f"{k}_max_ms"] = max(lat[k]) if lat[k] else float("nan")
    with open(log, errors="replace") as f:
        s["daemon_warnings"] = sum(1 for line in f if '"level":"warn"' in line or '"level":"error"' in line)
    return s


def fmt(x, digits=1):
    return "-" if x != x else f"{x:.{digits}f}"


def write_results(steps, discarded, prep, capacity, paths_per_request, a, name, seconds, removed):
    os.makedirs(a.results, exist_ok=True)
    base = os.path.join(a.results, name)
    cols = list(steps[0].keys()) if steps else []
    with open(base + ".csv", "w", newline="") as f:
        wr = csv.DictWriter(f, fieldnames=cols)
        wr.writeheader()
        for s in steps:
            wr.writerow(s)
    cmd = " ".join(["bench/service/load/run_load.py"] + sys.argv[1:])
    bad = sum(s["lost"] + s["duplicated"] + s["wrong"] for s in steps + discarded)
    md = [f"# Load test of adccd: {a.scene}, {a.processes} processes x {a.threads} threads", "",
          f"Machine: {cpu_name()} ({os.cpu_count()} hardware threads), shared by the daemon "
          f"({a.server_threads} workers) and the generators. Command: `{cmd}` ({seconds:.0f} s). "
          f"Load average at start {a.loadavg:.2f}; " +
          (f"**{len(a.others)} other adcc processes were running** (figures disturbed)." if a.others
           else "no other adcc benchmark or daemon running.") +
          " Column `other CPU`: cores busy with processes other than this run's daemon and generators "
          "during the step (other engineers' builds and benchmarks; 0 = an undisturbed step).", "",
          f"Open loop: each of the {a.processes * a.threads} clients sends at fixed intended times; latency is "
          f"from the intended send time to the final answer. Mix (probe 1 segment / path {prep['waypoints']} "
          f"waypoints / batch {a.batch} segments): {a.mix}, {paths_per_request:.1f} paths per request on average. "
          f"Pool: {prep['segments']} segments ({prep['segments_colliding']} colliding), {prep['paths']} paths "
          f"({prep['paths_colliding']} colliding), reference verdicts in-process; partial-queue cache "
          f"{'on' if a.cache else 'off'}; admission limit {a.max_queued_paths} queued paths; deadline "
          f"{a.deadline:g} s; a fresh daemon per rate.", "",
          f"Baseline, same run: in-process CheckerPool with {prep['ref_threads']} threads on the pool: "
          f"{prep['ref_segments_per_s']:.0f} segments/s, {prep['ref_paths_per_s']:.0f} paths/s "
          f"(other processes: {prep['other_cpu_cores']:.2f} cores) -> "
          f"**{capacity:.1f} requests/s** of this mix (= offered fraction 1.0).", "",
          f"**Lost / duplicated / wrong: {'0 / 0 / 0' if bad == 0 else 'NONZERO, see the table'}** "
          f"over {sum(s['sent'] for s in steps + discarded)} requests "
          f"({sum(s['paths_ok'] for s in steps + discarded)} paths checked against the reference"
          + (f", {len(discarded)} disturbed steps re-measured included" if discarded else "") + ").", "",
          "## Throughput, answers and errors", "",
          "| offered req/s | fraction | sent | ok | busy | errors | lost | dup | wrong | achieved req/s "
          "| paths/s | segments/s | of which cache misses | miss segments / in-process | cache hit rate "
          "| max send lag ms | other CPU |",
          "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for s in steps:
        md.append(f"| {s['offered_rps']:.1f} | {s['offered_fraction']:.2f} | {s['sent']} | {s['ok']} | {s['busy']} "
                  f"| {s['errors']} | {s['lost']} | {s['duplicated']} | {s['wrong']} | {s['achieved_rps']:.1f} "
                  f"| {s['paths_per_s']:.0f} | {s['segments_per_s']:.0f} | {s['miss_segments_per_s']:.0f} "
                  f"| {s['miss_segments_per_s'] / prep['ref_segments_per_s']:.2f} | {s['cache_hit_rate']:.2f} "
                  f"| {s['send_lag_max_ms']:.0f} | {s['other_cpu_cores']:.2f} |")
    md += ["", "## Latency per request kind (ms, from the intended send time; answered requests)", "",
           "| offered req/s | kind | n | p50 | p90 | p99 | max |", "|---|---|---|---|---|---|---|"]
    for s in steps:
        for k in KINDS:
            md.append(f"| {s['offered_rps']:.1f} | {k} | {s[k + '_n']} | {fmt(s[k + '_p50_ms'])} "
                      f"| {fmt(s[k + '_p90_ms'])} | {fmt(s[k + '_p99_ms'])} | {fmt(s[k + '_max_ms'])} |")
    details = [f"- offered {s['offered_rps']:.1f}: {s['error_detail']}" for s in steps if s["error_detail"]]
    md += ["", "Path-level undecided results and request-level errors (by code):", ""] + (details or ["- none"])
    md += ["", f"![latency vs offered rate]({name}.png)", "",
           "How to read it: bench/service/load/README.md. Segments removed at the end: " + str(removed) + "."]
    with open(base + ".md", "w") as f:
        f.write("\n".join(md) + "\n")
    plot(steps, capacity, base + ".png", plot_title(a))
    print(f"wrote {base}.md, {base}.csv, {base}.png", file=sys.stderr)


def plot(steps, capacity, out, title):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    if not steps:
        return
    x = [s["offered_rps"] for s in steps]
    fig, axes = plt.subplots(1, 5, figsize=(20, 3.8))
    for ax, k in zip(axes[:3], KINDS):
        for p, style in (("p50", "-o"), ("p90", "-s"), ("p99", "-^"), ("max", ":x")):
            ax.plot(x, [s[f"{k}_{p}_ms"] for s in steps], style, label=p, ms=4)
        ax.set_yscale("log")
        ax.set_title(f"{k} latency (ms)", fontsize=10)
    axes[0].legend(fontsize=8)
    # Saturation: segments checked per second against what was offered and the in-process rate.
    ax = axes[3]
    ax.plot(x, [s["segments_per_s"] for s in steps], "-o", label="answered")
    ax.plot(x, [s["miss_segments_per_s"] for s in steps], "-.", label="answered, cache misses")
    ax.plot(x, [s["offered_segments_per_s"] for s in steps], ":", color="#999999", label="offered (drawn)")
    ax.axhline(steps[0]["ref_segments_per_s"], color="#cc6677", lw=1, ls="--", label="in-process")
    ax.set_ylim(0, 1.6 * max(max(s["segments_per_s"] for s in steps), steps[0]["ref_segments_per_s"]))
    ax.set_title("segments/s", fontsize=10)
    ax.legend(fontsize=8)
    ax = axes[4]
    ax.plot(x, [s["achieved_rps"] for s in steps], "-o", label="answered ok")
    ax.plot(x, [s["busy"] / max(s["span_s"], 1e-9) for s in steps], "-s", label="busy")
    ax.plot(x, x, ":", color="#999999", label="offered")
    ax.set_title("requests/s; cache hit rate (right)", fontsize=10)
    hit = ax.twinx()
    hit.plot(x, [s["cache_hit_rate"] for s in steps], "--", color="#aa3377", label="cache hit rate")
    hit.set_ylim(0, 1)
    lines = ax.get_legend_handles_labels(), hit.get_legend_handles_labels()
    ax.legend(lines[0][0] + lines[1][0], lines[0][1] + lines[1][1], fontsize=8)
    for ax in axes:
        ax.set_xscale("log", base=2)
        ax.set_xlabel("offered requests/s")
        ax.axvline(capacity, color="#999999", lw=1, ls="--")
        ax.grid(alpha=0.3)
    fig.suptitle(title + " (vertical dashes: in-process capacity of the mix)", fontsize=11)
    fig.tight_layout()
    fig.savefig(out, dpi=100)


def plot_title(a):
    return f"adccd under open-loop load: {a.scene}, {a.processes} x {a.threads} clients, mix {a.mix}, " \
        f"cache {'on' if a.cache else 'off'}"


def replot(csv_path, a):
    """Redraws the PNG from a results CSV (no measurement)."""
    def number(v):
        try:
            return float(v)
        except ValueError:
            return v

    with open(csv_path) as f:
        steps = [{k: number(v) for k, v in r.items()} for r in csv.DictReader(f)]
    capacity = steps[0]["offered_rps"] / steps[0]["offered_fraction"]
    plot(steps, capacity, csv_path[:-4] + ".png", plot_title(a))
    print(f"wrote {csv_path[:-4]}.png", file=sys.stderr)


if __name__ == "__main__":
    sys.exit(main())
