#!/usr/bin/env python3
"""A flooding client against a probing client (issue 17): does one client's flood raise another
client's latency, and does it get the other refused?

    bench/service/load/flood_probe.py                      # ~3 minutes on 2 cores
    bench/service/load/flood_probe.py --rounds 5 --flood-fraction 3 --duration 20

One adccd on loopback (private domain and shm prefix, --server-threads workers, builtin:fig11c
preloaded, admission limit --max-queued-paths). Two load generators (adcc_load_generator, one
client each, so one lane each on the server):
  prober   single-segment requests (mix 1,0,0) at --probe-rate requests/s;
  flooder  --batch-segment batches (mix 0,0,1) offered open loop at --flood-fraction times the
           daemon's capacity: the segments/s it achieved in this run with the flooder alone offered
           10x the in-process estimate (calibration phase), so many are refused busy.
Each round runs the prober alone ("quiet") and then the prober with the flooder ("flooded"),
on the same daemon, --duration s each; the ratios flooded / quiet of the prober's p50 and p99
are per round and over all rounds (target of the issue: p99 ratio <= 2, 0 busy answers to the
prober). The daemon's resident memory (VmRSS, RssAnon from /proc) is sampled every 0.5 s
throughout, so growth over the sustained flood shows (`--soak S` adds a final flooded phase of
S seconds), and at the end the daemon is made to call malloc_trim(0) (gdb, when installed) to
tell free heap the allocator keeps from live memory. Every answer is checked against in-process
verdicts (lost / duplicated / wrong).
Writes bench/results/flood_probe.{md,csv,png} and flood_probe_rss.csv.
"""
import argparse
import csv
import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import run_load as rl  # noqa: E402
from memory_check import proc_status  # noqa: E402

ROOT = rl.ROOT


class RssSampler(threading.Thread):
    def __init__(self, pid, t0):
        super().__init__(daemon=True)
        self.pid, self.t0, self.rows, self.stop, self.phase = pid, t0, [], False, "start"

    def run(self):
        while not self.stop:
            s = proc_status(self.pid)
            if not s:
                return
            self.rows.append({"t_s": round(time.time() - self.t0, 2), "phase": self.phase,
                              "VmRSS_MiB": s.get("VmRSS", 0) / 1024, "RssAnon_MiB": s.get("RssAnon", 0) / 1024})
            time.sleep(0.5)


def generator(a, role, rate, start_at, duration, samples, pool_args):
    mix, threads = ("1,0,0", 1) if role == "prober" else ("0,0,1", 1)
    cmd = [a.gen, "--domain", str(a.domain), "--rate", f"{rate:.4f}", "--threads", str(threads), "--duration",
           str(duration), "--mix", mix, "--deadline", "60", "--drain", "60", "--start-at", f"{start_at:.3f}",
           "--samples", samples, *pool_args]
    return subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def finish(p, timeout):
    so, se = p.communicate(timeout=timeout)
    if p.returncode != 0:
        raise RuntimeError(f"generator failed (rc {p.returncode}): {se.strip()[-2000:]}")
    return json.loads(so.strip().splitlines()[-1])


def latencies(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return [float(r["latency_ms"]) for r in rows if r["status"] == "ok"], rows


def phase(a, tmp, tag, flooded, duration, capacity_seg_s, pool_args, sampler):
    sampler.phase = tag
    start_at = time.time() + 3.0
    probe_csv, flood_csv = os.path.join(tmp, f"probe_{tag}.csv"), os.path.join(tmp, f"flood_{tag}.csv")
    procs = [generator(a, "prober", a.probe_rate, start_at, duration, probe_csv, pool_args)]
    flood_rate = a.flood_fraction * capacity_seg_s / a.batch
    if flooded:
        procs.append(generator(a, "flooder", flood_rate, start_at, duration, flood_csv, pool_args))
    outs = [finish(p, duration + 200) for p in procs]
    lat, rows = latencies(probe_csv)
    r = {"phase": tag, "flooded": int(flooded), "duration_s": duration, "probe_sent": outs[0]["sent"],
         "probe_ok": outs[0]["ok"], "probe_busy": outs[0]["busy"],
         "probe_p50_ms": rl.percentile(lat, 50), "probe_p90_ms": rl.percentile(lat, 90),
         "probe_p99_ms": rl.percentile(lat, 99), "probe_max_ms": max(lat) if lat else float("nan"),
         "probe_send_lag_p99_ms": outs[0]["send_lag"]["p99_ms"]}
    bad = sum(o["lost"] + o["duplicated"] + o["wrong"] for o in outs)
    r["lost_dup_wrong"] = bad
    if flooded:
        f = outs[1]
        r.update({"flood_offered_rps": flood_rate, "flood_sent": f["sent"], "flood_ok": f["ok"], "flood_busy": f["busy"],
                  "flood_paths_per_s": f["paths_per_s"]})
    else:
        r.update({"flood_offered_rps": 0, "flood_sent": 0, "flood_ok": 0, "flood_busy": 0, "flood_paths_per_s": 0})
    return r, lat


def main():
    rl.ensure_matplotlib()
    signal.signal(signal.SIGTERM, rl.stop_on_signal)
    signal.signal(signal.SIGINT, rl.stop_on_signal)
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--scene", default="builtin:fig11c")
    ap.add_argument("--server-threads", type=int, default=2)
    ap.add_argument("--max-queued-paths", type=int, default=5000)
    ap.add_argument("--probe-rate", type=float, default=20)
    ap.add_argument("--flood-fraction", type=float, default=3)
    ap.add_argument("--batch", type=int, default=1000)
    ap.add_argument("--duration", type=float, default=12)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--soak", type=float, default=0, help="a final flooded phase of this many seconds (RSS growth)")
    ap.add_argument("--domain", type=int, default=64)
    ap.add_argument("--results", default=os.path.join(ROOT, "bench", "results"))
    ap.add_argument("--name", default="flood_probe")
    a = ap.parse_args()
    a.gen = os.path.join(a.build, "cli", "adcc_load_generator")
    adccd, cli = os.path.join(a.build, "server", "adccd"), os.path.join(a.build, "cli", "adcc")
    for exe in (a.gen, adccd, cli):
        if not os.access(exe, os.X_OK):
            sys.exit(f"flood_probe.py: {exe} missing; build first (scripts/build.sh)")
    prefix = f"adccflood{os.getpid()}"
    tmp = tempfile.mkdtemp(prefix="adccflood-")
    pool_args = ["--scene", a.scene, "--pool", os.path.join(tmp, "pool.bin"), "--batch", str(a.batch), "--cache", "0"]
    loadavg, others = os.getloadavg()[0], rl.others_running()
    t0 = time.time()
    prep = json.loads(subprocess.run([a.gen, "--prepare-only", "1", *pool_args], check=True, capture_output=True,
                                     text=True).stdout.strip().splitlines()[-1])["pool"]
    capacity = prep["ref_segments_per_s"] * a.server_threads / prep["ref_threads"]
    daemon = rl.Daemon([adccd, "--domain", str(a.domain), "--threads", str(a.server_threads), "--preload", a.scene,
                        "--shm-prefix", prefix, "--max-queued-paths", str(a.max_queued_paths), "--log-level", "warn"],
                       os.path.join(tmp, "adccd.log"))
    sampler = RssSampler(daemon.proc.pid, t0)
    sampler.start()
    rows, lat = [], {}
    try:
        # The daemon's own saturation rate: the flooder alone, offered far more than it can take
        # (the in-process figure above is only a first guess; on a shared machine it runs low).
        print("calibrating ...", file=sys.stderr)
        sampler.phase = "calibrate"
        start_at = time.time() + 3.0
        cal = finish(generator(a, "flooder", 10 * capacity / a.batch, start_at, a.duration,
                               os.path.join(tmp, "calibrate.csv"), pool_args), a.duration + 200)
        a.in_process_capacity, capacity = capacity, max(cal["paths_per_s"], 1.0)
        for k in range(a.rounds):
            for flooded in (False, True):
                tag = f"{'flooded' if flooded else 'quiet'}_{k}"
                print(f"{tag} ...", file=sys.stderr)
                r, lat[tag] = phase(a, tmp, tag, flooded, a.duration, capacity, pool_args, sampler)
                r["round"] = k
                rows.append(r)
                print(f"  probe p50 {r['probe_p50_ms']:.2f} p99 {r['probe_p99_ms']:.2f} ms busy {r['probe_busy']}; "
                      f"flood busy {r['flood_busy']}/{r['flood_sent']}", file=sys.stderr)
        if a.soak > 0:
            print("soak ...", file=sys.stderr)
            r, lat["soak"] = phase(a, tmp, "soak", True, a.soak, capacity, pool_args, sampler)
            r["round"] = a.rounds
            rows.append(r)
        sampler.phase = "after"
        time.sleep(5)
        trim = malloc_trim(daemon.proc.pid, sampler)
    finally:
        sampler.stop = True
        rc = daemon.stop()
        rl.remove_segments(cli, prefix)
    write(a, rows, lat, sampler.rows, prep, capacity, loadavg, others, time.time() - t0, rc, trim)
    return 1 if any(r["lost_dup_wrong"] for r in rows) else 0


def malloc_trim(pid, sampler):
    """Leak or allocator retention? Makes the daemon call malloc_trim(0) (gdb attaches for a
    moment) and returns (VmRSS, RssAnon) in MiB before and after; None without gdb."""
    before = proc_status(pid)
    r = subprocess.run(["gdb", "-p", str(pid), "-batch", "-ex", "call (int) malloc_trim(0)"], capture_output=True,
                       text=True, timeout=60) if shutil.which("gdb") else None
    if r is None or r.returncode != 0:
        return None
    sampler.phase = "after_trim"
    time.sleep(2)
    after = proc_status(pid)
    return tuple(x.get(k, 0) / 1024 for x in (before, after) for k in ("VmRSS", "RssAnon"))


def write(a, rows, lat, rss, prep, capacity, loadavg, others, seconds, rc, trim):
    os.makedirs(a.results, exist_ok=True)
    base = os.path.join(a.results, a.name)
    cols = ["round", "phase", "flooded"] + [k for k in rows[0] if k not in ("round", "phase", "flooded")]
    with open(base + ".csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=cols)
        w.writeheader()
        w.writerows(rows)
    with open(base + "_rss.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=["t_s", "phase", "VmRSS_MiB", "RssAnon_MiB"])
        w.writeheader()
        w.writerows(rss)
    quiet = [x for k, v in lat.items() if k.startswith("quiet") for x in v]
    flood = [x for k, v in lat.items() if k.startswith("flooded") for x in v]
    q50, q99, f50, f99 = (rl.percentile(quiet, 50), rl.percentile(quiet, 99), rl.percentile(flood, 50),
                          rl.percentile(flood, 99))
    busy = sum(r["probe_busy"] for r in rows if r["flooded"])
    bad = sum(r["lost_dup_wrong"] for r in rows)
    cmd = " ".join(["bench/service/load/flood_probe.py"] + sys.argv[1:])
    fr = rows[1] if len(rows) > 1 else rows[0]
    md = [f"# A flooding client against a probing client: {a.scene} (issue 17)", "",
          f"Machine: {rl.cpu_name()} ({os.cpu_count()} hardware threads), shared by the daemon ({a.server_threads} "
          f"workers) and both generators. Command: `{cmd}` ({seconds:.0f} s). Load average at start {loadavg:.2f}; "
          + (f"**{len(others)} other adcc processes were running**." if others else
             "no other adcc benchmark or daemon running.") + "", "",
          f"One adccd on loopback, `--max-queued-paths {a.max_queued_paths}`. Prober: one client, single-segment "
          f"requests at {a.probe_rate:g}/s, open loop (latency from the intended send time). Flooder: one client, "
          f"{a.batch}-segment batches offered at {a.flood_fraction:g}x the daemon's capacity "
          f"({capacity:.0f} segments/s: what it achieved in this run with the flooder alone offered 10x the "
          f"in-process estimate of {a.in_process_capacity:.0f} segments/s, CheckerPool on {prep['ref_threads']} "
          f"threads scaled to {a.server_threads} workers) = {fr['flood_offered_rps']:.2f} batches/s. Each round: the prober "
          f"alone (quiet), then with the flooder (flooded), {a.duration:g} s each, the same daemon. Partial-queue "
          f"cache off in the requests (every probe checked in full).", "",
          f"**Prober over all rounds: quiet p50 {q50:.2f} ms / p99 {q99:.2f} ms; flooded p50 {f50:.2f} ms / p99 "
          f"{f99:.2f} ms: ratios p50 {f50 / q50:.2f}x, p99 {f99 / q99:.2f}x** (target p99 <= 2x: "
          f"{'met' if f99 <= 2 * q99 else 'missed'}); busy answers to the prober while flooded: **{busy}** "
          f"(target 0). Lost / duplicated / wrong: **{bad}** over both generators. Daemon exit status {rc}.", "",
          "| round | phase | probes sent | ok | busy | p50 ms | p90 ms | p99 ms | max ms | p99 x quiet | flood sent | "
          "flood ok | flood busy | flood paths/s |", "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        qr = next((x for x in rows if x["round"] == r["round"] and not x["flooded"]), None)
        ratio = r["probe_p99_ms"] / qr["probe_p99_ms"] if qr and r["flooded"] else float("nan")
        md.append(f"| {r['round']} | {r['phase']} | {r['probe_sent']} | {r['probe_ok']} | {r['probe_busy']} | "
                  f"{r['probe_p50_ms']:.2f} | {r['probe_p90_ms']:.2f} | {r['probe_p99_ms']:.2f} | {r['probe_max_ms']:.1f} | "
                  f"{rl.fmt(ratio, 2)} | {r['flood_sent']} | {r['flood_ok']} | {r['flood_busy']} | "
                  f"{r['flood_paths_per_s']:.0f} |")
    if rss:
        first = next((x for x in rss if x["phase"] != "start"), rss[0])
        peak = max(rss, key=lambda x: x["VmRSS_MiB"])
        md += ["", f"Daemon memory (VmRSS, /proc every 0.5 s): {first['VmRSS_MiB']:.1f} MiB at the first phase, peak "
               f"{peak['VmRSS_MiB']:.1f} MiB ({peak['phase']}), {rss[-1]['VmRSS_MiB']:.1f} MiB 5 s after the last "
               f"phase (RssAnon {first['RssAnon_MiB']:.1f} -> {rss[-1]['RssAnon_MiB']:.1f} MiB); per phase end:", "",
               "| phase | VmRSS MiB at its end | RssAnon MiB |", "|---|---|---|"]
        last = {}
        for x in rss:
            last[x["phase"]] = x
        for ph, x in last.items():
            md.append(f"| {ph} | {x['VmRSS_MiB']:.1f} | {x['RssAnon_MiB']:.1f} |")
    if trim:
        md += ["", f"Leak or retention: `malloc_trim(0)` called in the daemon after the load (gdb attached for a "
               f"moment): VmRSS {trim[0]:.1f} -> {trim[2]:.1f} MiB, RssAnon {trim[1]:.1f} -> {trim[3]:.1f} MiB. What "
               "it gives back was free heap the allocator kept; what stays is live (or fragmented) memory."]
    md += ["", f"![prober latency and daemon RSS]({a.name}.png)", ""]
    with open(base + ".md", "w") as f:
        f.write("\n".join(md) + "\n")
    plot(base + ".png", lat, rss)
    print(f"wrote {base}.md, .csv, _rss.csv, .png", file=sys.stderr)


def plot(path, lat, rss):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 4))
    for tag, v in lat.items():
        if not v:
            continue
        xs = sorted(v)
        ys = [(i + 1) / len(xs) for i in range(len(xs))]
        ax.plot(xs, ys, color="tab:red" if not tag.startswith("quiet") else "tab:blue", alpha=0.7,
                label=tag)
    ax.set_xscale("log")
    ax.set_xlabel("prober latency, ms (log)")
    ax.set_ylabel("fraction of probes")
    ax.set_title("prober latency CDF: quiet (blue) vs flooded (red)", fontsize=9)
    ax.legend(fontsize=7)
    if rss:
        bx.plot([x["t_s"] for x in rss], [x["VmRSS_MiB"] for x in rss], label="VmRSS")
        bx.plot([x["t_s"] for x in rss], [x["RssAnon_MiB"] for x in rss], label="RssAnon")
        for ph in dict.fromkeys(x["phase"] for x in rss):
            ts = [x["t_s"] for x in rss if x["phase"] == ph]
            if ph.startswith("flooded") or ph == "soak":
                bx.axvspan(min(ts), max(ts), color="0.9", zorder=0)
        bx.set_xlabel("s since start (grey: flooded phases)")
        bx.set_ylabel("MiB")
        bx.set_title("adccd resident memory", fontsize=9)
        bx.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


if __name__ == "__main__":
    sys.exit(main())
