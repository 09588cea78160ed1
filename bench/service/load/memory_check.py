#!/usr/bin/env python3
"""Memory limits of adccd under load (issue 8): cache and scene budgets are never exceeded.

    bench/service/load/memory_check.py                  # ~1.5 minutes on 2 cores

Starts one adccd with a small partial-queue cache budget (--cache-mb 4) and explicit scene
limits, drives it with the load generators (cache ON in the requests) at --fraction (1.5) times
the in-process capacity of the mix for --duration (40) seconds, and samples once per second
  (a) the daemon's own report, `adcc status --domain D --json`: cache_bytes, cache_budget,
      scene_bytes, queued_paths, requests_in_flight;
  (b) its resident memory from /proc/<pid>/status: VmRSS, VmHWM, RssAnon, RssFile, RssShmem.
Writes bench/results/load_memory.{md,csv,png}. Reuses the helpers of run_load.py (daemon,
segment removal, merging of the generators' samples). The daemon is always stopped and the shm
segments of its prefix removed, also on errors. Exits 1 when a budget was exceeded at any
sample, or any request was lost, duplicated or wrong.
"""
import argparse
import csv
import json
import os
import shutil
import subprocess
import sys
import tempfile
import threading
import time

sys.dont_write_bytecode = True  # no __pycache__ next to run_load.py
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import run_load as rl  # noqa: E402

PROC_FIELDS = ["VmRSS", "VmHWM", "RssAnon", "RssFile", "RssShmem"]
STATUS_FIELDS = ["cache_bytes", "cache_budget", "cache_hit_rate", "scene_bytes", "queued_paths", "running_paths",
                 "requests_in_flight", "requests_done", "paths_done"]


def proc_status(pid):
    """kB values of PROC_FIELDS from /proc/<pid>/status ({} once the process is gone)."""
    out = {}
    try:
        with open(f"/proc/{pid}/status") as f:
            for line in f:
                k, _, v = line.partition(":")
                if k in PROC_FIELDS:
                    out[k] = int(v.split()[0])
    except OSError:
        pass
    return out


def daemon_status(cli, domain, pid):
    """This daemon's entry in `adcc status --json` ({} when it did not answer)."""
    try:
        out = subprocess.run([cli, "status", "--domain", str(domain), "--json"], capture_output=True, text=True,
                             timeout=10)
        for s in json.loads(out.stdout or "{}").get("servers", []):
            if s.get("pid") == pid:
                return s
    except (OSError, ValueError, subprocess.SubprocessError):
        pass
    return {}


class Sampler(threading.Thread):
    """Once per second: /proc of the daemon, then its status report (the CLI call takes ~0.3-0.5 s)."""

    def __init__(self, cli, domain, pid, t0, phase):
        super().__init__(daemon=True)
        self.cli, self.domain, self.pid, self.t0, self.phase = cli, domain, pid, t0, phase
        self.rows, self.stop = [], threading.Event()

    def run(self):
        tick = time.time()
        while not self.stop.is_set():
            t = time.time()
            row = {"t_s": round(t - self.t0, 3), "phase": self.phase()}
            p = proc_status(self.pid)
            for k in PROC_FIELDS:
                row[k + "_kB"] = p.get(k, "")
            s = daemon_status(self.cli, self.domain, self.pid)
            row["status_ok"] = int(bool(s))
            for k in STATUS_FIELDS:
                row[k] = s.get(k, "")
            self.rows.append(row)
            tick += 1.0
            self.stop.wait(max(0.0, tick - time.time()))
            tick = max(tick, time.time() - 0.5)  # a slow status call delays, never bunches, samples


def main():
    rl.ensure_matplotlib()
    rl.signal.signal(rl.signal.SIGTERM, rl.stop_on_signal)
    rl.signal.signal(rl.signal.SIGINT, rl.stop_on_signal)
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default=os.path.join(rl.ROOT, "build"))
    ap.add_argument("--scene", default="builtin:fig11c")
    ap.add_argument("--processes", type=int, default=2)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--server-threads", type=int, default=2)
    ap.add_argument("--fraction", type=float, default=1.5, help="offered rate / in-process capacity of the mix")
    ap.add_argument("--rate", type=float, default=0, help="offered requests/s (overrides --fraction)")
    ap.add_argument("--duration", type=float, default=40)
    ap.add_argument("--mix", default="0.6,0.35,0.05")
    ap.add_argument("--batch", type=int, default=1000)
    ap.add_argument("--pool-segments", type=int, default=6000)
    ap.add_argument("--pool-paths", type=int, default=1500)
    ap.add_argument("--cache-mb", type=float, default=4, help="adccd --cache-mb (partial-queue cache budget)")
    ap.add_argument("--max-scene-mb", type=float, default=64, help="adccd --max-scene-mb")
    ap.add_argument("--max-scenes-mb", type=float, default=256, help="adccd --max-scenes-mb")
    ap.add_argument("--max-queued-paths", type=int, default=5000)
    ap.add_argument("--deadline", type=float, default=30)
    ap.add_argument("--drain", type=float, default=40)
    ap.add_argument("--idle", type=float, default=5, help="seconds sampled before the load and after it")
    ap.add_argument("--domain", type=int, default=62)
    ap.add_argument("--shm-prefix", default="adccmem")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--results", default=os.path.join(rl.ROOT, "bench", "results"))
    ap.add_argument("--name", default="load_memory")
    ap.add_argument("--keep-temp", action="store_true")
    a = ap.parse_args()
    a.cache = 1
    gen = os.path.join(a.build, "cli", "adcc_load_generator")
    adccd = os.path.join(a.build, "server", "adccd")
    cli = os.path.join(a.build, "cli", "adcc")
    for exe in (gen, adccd, cli):
        if not os.access(exe, os.X_OK):
            sys.exit(f"memory_check.py: {exe} missing; build first (scripts/build.sh)")
    a.others = rl.others_running()
    a.loadavg = os.getloadavg()[0]
    for line in a.others:
        print(f"memory_check.py: WARNING: another adcc process is running (shares the cores): {line}", file=sys.stderr)
    tmp = tempfile.mkdtemp(prefix="adccmem-")
    pool = os.path.join(tmp, "pool.bin")
    common = ["--scene", a.scene, "--pool", pool, "--pool-segments", str(a.pool_segments), "--pool-paths",
              str(a.pool_paths), "--seed", str(a.seed), "--cache", "1", "--mix", a.mix, "--batch", str(a.batch)]
    daemon, procs, sampler = None, [], None
    t_run = time.time()
    try:
        print("preparing the reference pool (in-process verdicts) ...", file=sys.stderr)
        prep = json.loads(subprocess.run([gen, "--prepare-only", "1"] + common, check=True, capture_output=True,
                                         text=True).stdout.strip().splitlines()[-1])["pool"]
        w = [float(x) for x in a.mix.split(",")]
        w = [x / sum(w) for x in w]
        cost = w[0] / prep["ref_segments_per_s"] + w[1] / prep["ref_paths_per_s"] + \
            w[2] * a.batch / prep["ref_segments_per_s"]
        capacity = (1.0 / cost) * a.server_threads / prep["ref_threads"]
        rate = a.rate or round(a.fraction * capacity, 2)
        a.ref_segments_per_s = prep["ref_segments_per_s"]
        a.segments_per_request = w[0] + w[1] * (prep["waypoints"] - 1) + w[2] * a.batch
        print(f"in-process capacity {capacity:.1f} requests/s; offering {rate} requests/s for {a.duration:g} s",
              file=sys.stderr)
        rl.remove_segments(cli, a.shm_prefix)  # a scene left by an earlier run would not be compiled afresh
        log = os.path.join(tmp, "adccd.log")
        daemon = rl.Daemon([adccd, "--domain", str(a.domain), "--threads", str(a.server_threads), "--preload", a.scene,
                            "--shm-prefix", a.shm_prefix, "--max-queued-paths", str(a.max_queued_paths),
                            "--cache-mb", str(a.cache_mb), "--max-scene-mb", str(a.max_scene_mb), "--max-scenes-mb",
                            str(a.max_scenes_mb), "--log-level", "warn"], log)
        t0 = time.time()
        start_at = t0 + 4.0 + a.idle  # daemon start and scene, then idle samples
        end_send = start_at + a.duration
        state = {"done": None}

        def phase():
            now = time.time()
            if now < start_at:
                return "before"
            if now < end_send:
                return "load"
            return "drain" if state["done"] is None else "after"

        sampler = Sampler(cli, a.domain, daemon.proc.pid, t0, phase)
        sampler.start()
        procs.extend(rl.spawn_generators(gen, a, rate, start_at, os.path.join(tmp, "samples_0"), common))
        outs = rl.collect_generators(procs, a.duration + a.drain + 120)
        procs = []
        state["done"] = time.time()
        time.sleep(a.idle)
        sampler.stop.set()
        sampler.join(timeout=15)
        segments = json.loads(subprocess.run([cli, "scenes", "list", "--prefix", a.shm_prefix, "--json"],
                                             capture_output=True, text=True, timeout=30).stdout or "{}")
        rc = daemon.stop()
        daemon = None
        step = rl.merge(0, rate, capacity, outs, tmp, a, rc, log)
    finally:
        if sampler is not None:
            sampler.stop.set()
        for p in procs:
            if p.poll() is None:
                p.kill()
                p.wait()
        if daemon is not None:
            daemon.stop()
        removed = rl.remove_segments(cli, a.shm_prefix)
        if not a.keep_temp:
            shutil.rmtree(tmp, ignore_errors=True)
        else:
            print(f"samples and logs kept in {tmp}", file=sys.stderr)
    ok = write_results(sampler.rows, step, segments, prep, capacity, rate, a, time.time() - t_run, removed,
                       start_at - t0, end_send - t0, state["done"] - t0)
    return 0 if ok else 1


def write_results(rows, s, segments, prep, capacity, rate, a, seconds, removed, t_start, t_end, t_done):
    os.makedirs(a.results, exist_ok=True)
    base = os.path.join(a.results, a.name)
    with open(base + ".csv", "w", newline="") as f:
        wr = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        wr.writeheader()
        wr.writerows(rows)
    st = [r for r in rows if r["status_ok"]]
    rss = [r for r in rows if r["VmRSS_kB"] != ""]
    budget = int(a.cache_mb * (1 << 20))
    scene_limit = int(a.max_scenes_mb * (1 << 20))
    scene_one = int(a.max_scene_mb * (1 << 20))
    over_cache = [r for r in st if r["cache_bytes"] > r["cache_budget"]]
    wrong_budget = [r for r in st if r["cache_budget"] != budget]
    over_scene = [r for r in st if r["scene_bytes"] > scene_limit]
    seg_sizes = [x.get("bytes", 0) for x in segments.get("segments", [])]
    over_one = [b for b in seg_sizes if b > scene_one]
    max_cache = max((r["cache_bytes"] for r in st), default=float("nan"))
    max_scene = max((r["scene_bytes"] for r in st), default=float("nan"))
    before = [r for r in rss if r["phase"] == "before"]
    rss_start = (before or rss)[-1]["VmRSS_kB"]
    rss_max = max(r["VmRSS_kB"] for r in rss)
    rss_end = rss[-1]["VmRSS_kB"]
    hwm_end = rss[-1]["VmHWM_kB"]
    bad = s["lost"] + s["duplicated"] + s["wrong"]
    budgets_ok = bool(st) and not (over_cache or wrong_budget or over_scene or over_one)
    mib = 1 << 20
    load = [r for r in st if r["phase"] == "load"]
    cmd = " ".join(["bench/service/load/memory_check.py"] + sys.argv[1:])
    md = [f"# Memory limits of adccd under load: {a.scene}, {a.processes} processes x {a.threads} threads", "",
          f"Machine: {rl.cpu_name()} ({os.cpu_count()} hardware threads), shared by the daemon ({a.server_threads} "
          f"workers), the generators and the sampler. Command: `{cmd}` ({seconds:.0f} s). Load average at start "
          f"{a.loadavg:.2f}; " + (f"**{len(a.others)} other adcc processes were running**." if a.others else
                                   "no other adcc benchmark or daemon running.") + "", "",
          f"One adccd: `--cache-mb {a.cache_mb:g} --max-scene-mb {a.max_scene_mb:g} --max-scenes-mb "
          f"{a.max_scenes_mb:g} --max-queued-paths {a.max_queued_paths}`, `--preload {a.scene}`. Requests use the "
          f"partial-queue cache (generator `--cache 1`). In-process capacity of the mix {a.mix} (batch {a.batch}): "
          f"{capacity:.1f} requests/s; offered **{rate:.1f} requests/s ({rate / capacity:.2f}x)** for "
          f"{a.duration:g} s, open loop, pool of {prep['segments']} segments / {prep['paths']} paths. Samples once "
          f"per second: `adcc status --domain {a.domain} --json` (the daemon publishes its status every second, so a "
          f"value is up to ~1 s old) and /proc/<pid>/status. Load from t = {t_start:.1f} s to {t_end:.1f} s, last "
          f"answer at {t_done:.1f} s.", "",
          "## Verdict", "",
          f"- **cache_bytes <= cache_budget at every sample: {'yes' if st and not over_cache else 'NO'}** — max "
          f"cache_bytes {max_cache:,} B ({max_cache / mib:.2f} MiB) vs cache_budget {budget:,} B "
          f"({a.cache_mb:g} MiB) over {len(st)} status samples ({len(rows) - len(st)} samples without a status "
          f"answer); the reported budget equals --cache-mb at {len(st) - len(wrong_budget)}/{len(st)} samples.",
          f"- **scene_bytes <= scene limit: {'yes' if st and not over_scene else 'NO'}** — max scene_bytes "
          f"{max_scene:,} B ({max_scene / mib:.2f} MiB) vs --max-scenes-mb {a.max_scenes_mb:g} MiB; segments of "
          f"prefix `{a.shm_prefix}`: {len(seg_sizes)} ({', '.join(f'{b / mib:.2f} MiB' for b in seg_sizes)}), each "
          f"<= --max-scene-mb {a.max_scene_mb:g}: {'yes' if not over_one else 'NO'}.",
          f"- **RSS (VmRSS) at start / max / end: {rss_start / 1024:.1f} / {rss_max / 1024:.1f} / "
          f"{rss_end / 1024:.1f} MiB**; VmHWM at the end {hwm_end / 1024:.1f} MiB. Start = last sample before the "
          f"load (scene preloaded), end = {a.idle:g} s after the last answer.",
          f"- **Lost / duplicated / wrong: {s['lost']} / {s['duplicated']} / {s['wrong']}** over {s['sent']} "
          f"requests ({s['ok']} ok, {s['busy']} busy, {s['errors']} errors; {s['paths_ok']} paths checked against "
          f"the reference; prefix mismatches {s['prefix_mismatch']}). Achieved {s['achieved_rps']:.1f} requests/s, "
          f"{s['segments_per_s']:.0f} segments/s, server cache hit rate {s['cache_hit_rate']:.2f}.", "",
          "During the load: queued_paths max " + str(max((r["queued_paths"] for r in load), default="-")) +
          ", requests_in_flight max " + str(max((r["requests_in_flight"] for r in load), default="-")) +
          f". Daemon exit status {s['daemon_rc']}, warnings in its log {s['daemon_warnings']}; "
          f"segments removed at the end: {removed}.", "",
          "## Samples", "",
          "| t s | phase | VmRSS MiB | VmHWM MiB | RssAnon MiB | RssShmem MiB | cache_bytes MiB | cache_budget MiB "
          "| hit rate | scene_bytes MiB | queued_paths | requests_in_flight |",
          "|---|---|---|---|---|---|---|---|---|---|---|---|"]

    def m(v, kb=False):
        return "-" if v == "" else f"{v / (1024 if kb else mib):.2f}"
    for r in rows:
        md.append(
                  f"| {r['t_s']:.1f} | {r['phase']} | {m(r['VmRSS_kB'], 1)} | {m(r['VmHWM_kB'], 1)} "
                  f"| {m(r['RssAnon_kB'], 1)} | {m(r['RssShmem_kB'], 1)} | {m(r['cache_bytes'])} "
                  f"| {m(r['cache_budget'])} | {hit(r)} | {m(r['scene_bytes'])} | {r['queued_paths']} "
                  f"| {r['requests_in_flight']} |")
    md += ["", f"![RSS and cache_bytes over time]({a.name}.png)", "",
           "RssShmem counts the pages of the preloaded scene's shared-memory segment the daemon has touched; "
           "RssAnon is the heap (cache, queues, DDS)."]
    with open(base + ".md", "w") as f:
        f.write("\n".join(md) + "\n")
    try:
        plot(rows, budget, t_start, t_end, base + ".png", a)
    except Exception as e:  # the figures are in the .md either way
        print(f"memory_check.py: no PNG: {e}", file=sys.stderr)
    print(f"wrote {base}.md, {base}.csv, {base}.png", file=sys.stderr)
    print(f"cache max {max_cache} / budget {budget}; scene max {max_scene} / {scene_limit}; RSS start/max/end "
          f"{rss_start}/{rss_max}/{rss_end} kB; lost/dup/wrong {s['lost']}/{s['duplicated']}/{s['wrong']}",
          file=sys.stderr)
    return budgets_ok and bad == 0


def hit(r):
    return "-" if r["cache_hit_rate"] == "" else f"{r['cache_hit_rate']:.2f}"


def plot(rows, budget, t_start, t_end, out, a):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    mib = 1 << 20
    fig, ax = plt.subplots(1, 2, figsize=(12, 3.8))
    t = [r["t_s"] for r in rows if r["VmRSS_kB"] != ""]
    for k, style in (("VmRSS", "-"), ("VmHWM", ":"), ("RssAnon", "--"), ("RssShmem", "-.")):
        ax[0].plot(t, [r[k + "_kB"] / 1024 for r in rows if r["VmRSS_kB"] != ""], style, label=k)
    ax[0].set_title("adccd resident memory (MiB)", fontsize=10)
    st = [r for r in rows if r["status_ok"]]
    ax[1].plot([r["t_s"] for r in st], [r["cache_bytes"] / mib for r in st], "-o", ms=3, label="cache_bytes")
    ax[1].axhline(budget / mib, color="#cc6677", ls="--", label=f"cache_budget ({a.cache_mb:g} MiB)")
    ax[1].set_ylim(0, 1.3 * budget / mib)
    ax[1].set_title("partial-queue cache (MiB, daemon's status)", fontsize=10)
    for x in ax:
        x.axvspan(t_start, t_end, color="#dddddd", alpha=0.5, label="load")
        x.set_xlabel("s since the daemon started")
        x.grid(alpha=0.3)
        x.legend(fontsize=8)
    ax[0].set_ylim(bottom=0)
    fig.suptitle(f"adccd --cache-mb {a.cache_mb:g} under {a.fraction if not a.rate else a.rate:g}"
                 f"{'x capacity' if not a.rate else ' req/s'}: {a.scene}, cache on", fontsize=11)
    fig.tight_layout()
    fig.savefig(out, dpi=100)


if __name__ == "__main__":
    sys.exit(main())
