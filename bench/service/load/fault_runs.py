#!/usr/bin/env python3
"""Faults between hosts (issue 17): partitions, a pause and restarts of adccd daemons in network
namespaces, with an open-loop client load running through each, and what the clients see.

    sudo bench/service/load/fault_runs.py                   # all scenarios, ~4 minutes on 2 cores
    sudo bench/service/load/fault_runs.py --only partition_server,restart_elsewhere

Hosts are network namespaces on a bridge (netns_lab.py): a client host `c` (one
adcc_load_generator, --clients clients), daemon hosts `a`, `b` and a spare `d`, one adccd each
(--server-threads workers, lease --lease s, builtin:fig11c preloaded, one shared shm prefix).
DDS runs on each namespace's veth address with unicast peers (the client lists every daemon host,
each daemon the client). Each scenario has a fresh lab and fresh daemons; the load runs for
--duration s, the fault starts at --fault-at and is healed --fault-for s later:

  partition_server   two daemons; a's link is cut, then restored;
  partition_sole     one daemon; its link is cut, then restored (nobody to fail over to);
  partition_client   two daemons; the client's link is cut (every server lost at once);
  pause_server       two daemons; a is stopped (SIGSTOP), then resumed (SIGCONT);
  restart_server     two daemons; a is killed (SIGKILL), then started again on the same host;
  restart_elsewhere  one daemon; a is killed, then a new daemon starts on host d (another
                     address) with the same shm prefix: it re-attaches the scene, compiles nothing;
  restart_fast       two daemons; a is killed and at once started again (same host, same
                     --server-id: what a supervisor does), well within the old one's lease;
  restart_clean      the same with SIGTERM (a clean exit) instead of SIGKILL.

Every answer is checked by the generator against in-process verdicts (lost / duplicated / wrong,
with streamed paths counted too: --stream 1). Writes bench/results/faults.{md,csv,png}; exits 1
when any request was lost, duplicated or wrong. Needs root (ip netns); deletes what it makes.
"""
import argparse
import csv
import json
import os
import signal
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import netns_lab  # noqa: E402
import run_load  # noqa: E402
from run_load import ensure_matplotlib, percentile, remove_segments, stop_on_signal  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
SCENARIOS = ["partition_server", "partition_sole", "partition_client", "pause_server", "restart_server",
             "restart_elsewhere", "restart_fast", "restart_clean"]
DESCRIPTIONS = {
    "partition_server": "two daemons, a's link cut, then restored",
    "partition_sole": "one daemon, its link cut, then restored",
    "partition_client": "two daemons, the client's link cut, then restored",
    "pause_server": "two daemons, a stopped (SIGSTOP), then resumed",
    "restart_server": "two daemons, a killed (SIGKILL), restarted on its host after the fault time",
    "restart_elsewhere": "one daemon, killed, a new one started on host d (another address, the same shm prefix)",
    "restart_fast": "two daemons, a killed and at once restarted under the same --server-id (a supervisor)",
    "restart_clean": "the same with SIGTERM (a clean exit)",
}
EVENTS = ["server_started", "scene_attached", "scene_compiled", "partition_opened", "partition_closed",
          "client_requests_cancelled", "request_resumed", "request_superseded", "request_duplicate"]


class Daemon(run_load.Daemon):
    """adccd on a lab host; stop() as run_load's (SIGTERM, then SIGKILL), also when paused."""

    def __init__(self, lab, host, a, tmp, tag):  # not super().__init__: this one runs on the lab host
        self.host, self.log_path = host, os.path.join(tmp, f"adccd_{tag}.log")
        self.log = open(self.log_path, "ab")
        self.started = time.time()
        self.proc = lab.popen(host, [a.adccd, "--domain", str(a.domain), "--interface", lab.address(host), "--peer",
                                     lab.address("c"), "--lease", str(a.lease), "--server-id", host, "--threads",
                                     str(a.server_threads), "--preload", a.scene, "--shm-prefix", a.prefix,
                                     "--max-queued-paths", "20000"],
                              stdout=subprocess.DEVNULL, stderr=self.log)

    def signal(self, sig):
        if self.proc.poll() is None:
            self.proc.send_signal(sig)

    def stop(self):
        self.signal(signal.SIGCONT)  # a paused daemon cannot exit
        return super().stop()

    def events(self, t0):
        """(seconds after t0, event, fields) of the interesting log lines."""
        out = []
        with open(self.log_path, errors="replace") as f:
            for line in f:
                try:
                    j = json.loads(line)
                except ValueError:
                    continue
                if j.get("event") in EVENTS:
                    ts = time.mktime(time.strptime(j["ts"][:19], "%Y-%m-%dT%H:%M:%S")) - time.timezone
                    ts += float(j["ts"][19:-1] or 0)
                    out.append((ts - t0, j["event"], j))
        return out


def wait_log(d, text, timeout):
    until = time.time() + timeout
    while time.time() < until:
        with open(d.log_path, errors="replace") as f:
            if text in f.read():
                return True
        time.sleep(0.05)
    return False


def run_scenario(name, a, tmp, pool_args, tag):
    """One scenario in a fresh lab; returns (summary row, samples, events)."""
    hosts = ["c", "a", "b", "d"]
    lab = netns_lab.Lab(tag, hosts)
    daemons, gen = {}, None
    try:
        two = name in ("partition_server", "partition_client", "pause_server", "restart_server", "restart_fast",
                       "restart_clean")
        for h in (["a", "b"] if two else ["a"]):
            daemons[h] = Daemon(lab, h, a, tmp, f"{name}_{h}")
        for d in daemons.values():
            if not wait_log(d, "server_started", 20):
                raise RuntimeError(f"{name}: daemon {d.host} did not start: see {d.log_path}")
        start_at = time.time() + 4.0
        samples = os.path.join(tmp, f"samples_{name}.csv")
        gen = lab.popen("c", [a.gen, "--domain", str(a.domain), "--interface", lab.address("c"), "--peers",
                              ",".join(lab.addresses(exclude=("c",))), "--lease", str(a.lease), "--rate",
                              str(a.rate), "--threads", str(a.clients), "--duration", str(a.duration), "--deadline",
                              str(a.deadline), "--drain", str(a.drain), "--stream", "1", "--start-at",
                              f"{start_at:.3f}", "--samples", samples, *pool_args],
                        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        t_fault, t_heal = start_at + a.fault_at, start_at + a.fault_at + a.fault_for
        time.sleep(max(0.0, t_fault - time.time()))
        t_fault = time.time()
        if name in ("partition_server", "partition_sole"):
            lab.cut("a")
        elif name == "partition_client":
            lab.cut("c")
        elif name == "pause_server":
            daemons["a"].signal(signal.SIGSTOP)
        elif name == "restart_clean":
            daemons["a"].stop()  # SIGTERM: answers what it has, then exits
            t_heal = time.time()
        else:
            daemons["a"].signal(signal.SIGKILL)
            if name == "restart_fast":
                daemons["a"].stop()
                t_heal = time.time()
        time.sleep(max(0.0, t_heal - time.time()))
        t_heal = time.time()
        if name in ("partition_server", "partition_sole"):
            lab.heal("a")
        elif name == "partition_client":
            lab.heal("c")
        elif name == "pause_server":
            daemons["a"].signal(signal.SIGCONT)
        elif name in ("restart_server", "restart_fast", "restart_clean"):
            daemons["a"].stop()
            daemons["a2"] = Daemon(lab, "a", a, tmp, f"{name}_a2")
        else:
            daemons["a"].stop()
            daemons["d"] = Daemon(lab, "d", a, tmp, f"{name}_d")
        so, se = gen.communicate(timeout=a.duration + a.drain + 120)
        if gen.returncode != 0:
            raise RuntimeError(f"{name}: generator failed (rc {gen.returncode}): {se.strip()[-2000:]}")
        out = json.loads(so.strip().splitlines()[-1])
        with open(os.path.join(tmp, f"generator_{name}.json"), "w") as f:
            f.write(so)
        with open(samples) as f:
            rows = list(csv.DictReader(f))
        events = []
        for key, d in daemons.items():
            events += [(t, key, e, j) for t, e, j in d.events(start_at)]
        events.sort(key=lambda x: x[0])
        return summarize(name, out, rows, t_fault - start_at, t_heal - start_at, events, a), rows, events
    finally:
        if gen is not None and gen.poll() is None:
            gen.kill()
            gen.wait()
        for d in daemons.values():
            d.stop()
        lab.close()


def summarize(name, out, rows, t_fault, t_heal, events, a):
    s = {"scenario": name, "fault_at_s": round(t_fault, 3), "heal_at_s": round(t_heal, 3)}
    for k in ("sent", "answered", "ok", "busy", "lost", "duplicated", "wrong", "prefix_mismatch", "paths_ok"):
        s[k] = out[k]
    s["errors"] = ";".join(f"{k}={v}" for k, v in sorted(out["errors"].items())) or "-"
    s["undecided_paths"] = ";".join(f"{k}={v}" for k, v in sorted(out["undecided_paths"].items())) or "-"
    for k, v in out["detail"].items():
        s[k] = v
    s["send_blocked_max_s"] = round(out["send_lag"]["max_ms"] / 1e3, 3)  # CheckAsync returned this late
    ok = [r for r in rows if r["status"] == "ok"]
    for r in ok:
        r["done_s"] = float(r["intended_s"]) + float(r["latency_ms"]) / 1e3
    # Normal latency: requests sent before the fault (past the first second), per kind.
    normal = {}
    for k in ("probe", "path", "batch"):
        pre = [float(r["latency_ms"]) for r in ok if r["kind"] == k and 1.0 <= float(r["intended_s"]) < t_fault]
        normal[k] = 2 * percentile(pre, 99) + 20 if pre else float("inf")
        s[f"{k}_pre_p99_ms"] = round(percentile(pre, 99), 1) if pre else float("nan")
    # Slowed: answered later than twice the pre-fault p99 of its kind (+ 20 ms), or not ok.
    slowed = [r for r in rows if float(r["intended_s"]) >= 1.0 and
              (r["status"] != "ok" or float(r["latency_ms"]) > normal[r["kind"]])]
    s["slowed"] = len(slowed)
    s["max_latency_s"] = round(max((float(r["latency_ms"]) for r in ok), default=0) / 1e3, 3)
    late = [r for r in slowed if float(r["intended_s"]) >= t_fault - 10]
    if late:
        last = max(float(r["intended_s"]) for r in late)
        after = [float(r["intended_s"]) for r in rows if float(r["intended_s"]) > last]
        s["normal_again_s"] = round((min(after) if after else last) - t_fault, 3)  # sends after it: all normal
        s["last_slow_answer_s"] = round(max(float(r["done_s"]) for r in late if "done_s" in r) - t_fault, 3) \
            if any("done_s" in r for r in late) else float("nan")
    else:
        s["normal_again_s"] = 0.0
        s["last_slow_answer_s"] = float("nan")
    # The longest stretch without any final answer, from the fault on.
    done = sorted(r["done_s"] for r in ok if r["done_s"] >= t_fault - 1)
    gaps = [(b - a_, a_) for a_, b in zip(done, done[1:])]
    g = max(gaps, default=(0.0, t_fault))
    s["longest_gap_s"], s["longest_gap_from_s"] = round(g[0], 3), round(g[1] - t_fault, 3)
    # Who answered after the fault, and when the faulted (or replacement) daemon answered again.
    back = "d" if name == "restart_elsewhere" else "a"
    again = [r["done_s"] for r in ok if r["done_s"] > t_heal and back in r["server"].split("+")]
    s["faulted_answers_again_s"] = round(min(again) - t_heal, 3) if again else float("nan")
    s["servers"] = ";".join(f"{k}={v}" for k, v in sorted(count(r["server"] for r in ok).items()))
    # Daemon events after the fault (log lines), relative to the fault.
    s["events"] = "; ".join(f"{t - t_fault:+.2f} s {who}:{e}" for t, who, e, _ in events if t >= t_fault - 0.5)
    return s


def count(xs):
    c = {}
    for x in xs:
        c[x] = c.get(x, 0) + 1
    return c


def plot(results, path, a):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    n = len(results)
    fig, axes = plt.subplots(n, 1, figsize=(9, 2.3 * n), sharex=True, squeeze=False)
    colors = {"probe": "tab:blue", "path": "tab:green", "batch": "tab:red"}
    for ax, (s, rows, _) in zip(axes[:, 0], results):
        for k, c in colors.items():
            xs = [float(r["intended_s"]) for r in rows if r["kind"] == k and r["status"] == "ok"]
            ys = [max(float(r["latency_ms"]), 0.1) for r in rows if r["kind"] == k and r["status"] == "ok"]
            ax.scatter(xs, ys, s=6, color=c, label=k)
            bad = [float(r["intended_s"]) for r in rows if r["kind"] == k and r["status"] != "ok"]
            if bad:
                ax.scatter(bad, [1e5] * len(bad), marker="x", color=c)
        ax.axvspan(s["fault_at_s"], s["heal_at_s"], color="0.85", zorder=0)
        ax.set_yscale("log")
        ax.set_ylabel("latency ms")
        ax.set_title(f"{s['scenario']}: fault {s['fault_at_s']:.1f}-{s['heal_at_s']:.1f} s (grey)", fontsize=9)
    axes[0, 0].legend(fontsize=7, loc="upper left")
    axes[-1, 0].set_xlabel("intended send time, s from the start of the load")
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def write_md(results, a, prep, seconds, path):
    cmd = " ".join(["bench/service/load/fault_runs.py"] + sys.argv[1:])
    bad = sum(s["lost"] + s["duplicated"] + s["wrong"] for s, _, _ in results)
    md = ["# Faults between hosts: partitions, a pause, restarts (issue 17)", "",
          f"Command: `sudo {cmd}` ({seconds:.0f} s). Load average at start {a.loadavg:.2f} on "
          f"{os.cpu_count()} cores. Hosts are network namespaces on one bridge (`bench/service/load/netns_lab.py`): "
          f"client host `c` (one adcc_load_generator, {a.clients} clients), daemon hosts `a`, `b`, spare `d`, one "
          f"adccd each ({a.server_threads} worker{'s' if a.server_threads > 1 else ''}, `--lease {a.lease}`, "
          f"{a.scene} preloaded, one shm prefix). DDS on each namespace's veth address, unicast peers, no "
          f"multicast. Load: open loop, {a.rate:g} requests/s, mix probe/path/batch {a.mix}, batch "
          f"{a.batch} segments, streamed results (`--stream 1`), deadline {a.deadline:g} s, {a.duration:g} s; the "
          f"fault starts at {a.fault_at:g} s and is healed {a.fault_for:g} s later (more than the lease). Pool "
          f"{prep['segments']} segments / {prep['paths']} paths with in-process verdicts.", "",
          f"**Lost / duplicated / wrong over all scenarios: "
          f"{'0 / 0 / 0' if bad == 0 else 'NONZERO (see the table)'}** (duplicated counts finals on the wire and "
          "streamed paths delivered twice to the caller; wrong counts decided verdicts different from in-process).",
          "", "Scenarios: " + "; ".join(f"*{k}*: {v}" for k, v in DESCRIPTIONS.items() if k in [r[0]["scenario"]
                                                                                               for r in results]) + ".",
          "", "| scenario | sent | ok | busy | errors | undecided paths | lost | dup | wrong | slowed | max latency s "
          "| longest gap s (from) | normal again s | faulted daemon answers again s after heal | CheckAsync blocked max s "
          "| answered by |",
          "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for s, _, _ in results:
        md.append(f"| {s['scenario']} | {s['sent']} | {s['ok']} | {s['busy']} | {s['errors']} | {s['undecided_paths']}"
                  f" | {s['lost']} | {s['duplicated']} | {s['wrong']} | {s['slowed']} | {s['max_latency_s']:.2f} | "
                  f"{s['longest_gap_s']:.2f} ({s['longest_gap_from_s']:+.2f}) | {s['normal_again_s']:.2f} | "
                  f"{s['faulted_answers_again_s']:.2f} | {s['send_blocked_max_s']:.2f} | {s['servers']} |")
    md += ["", "Columns: *slowed* = requests answered later than 2x the pre-fault p99 of their kind + 20 ms (or "
           "not ok); *longest gap* = the longest time without any final answer reaching the client, and when it "
           "began relative to the fault; *normal again* = from the fault to the first send after which every "
           "request was answered normally; *faulted daemon answers again* = from the heal (resume, restart) to "
           "the first answer that daemon (or its replacement on `d`) gave; *CheckAsync blocked* = the longest a "
           "send lagged its intended time (at these rates: how long `CheckAsync` itself blocked in the request "
           "write, while no server acknowledged it); *answered by* = requests per set of servers that answered "
           "their shares; times from the generator's samples (`intended send + latency`).", "", "## Daemon events (seconds relative to the fault)", ""]
    for s, _, _ in results:
        md.append(f"- **{s['scenario']}**: {s['events'] or '-'}")
    md += ["", "![latency over time](faults.png)", ""]
    with open(path, "w") as f:
        f.write("\n".join(md) + "\n")


def main():
    ensure_matplotlib()
    signal.signal(signal.SIGTERM, stop_on_signal)
    signal.signal(signal.SIGINT, stop_on_signal)
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--scene", default="builtin:fig11c")
    ap.add_argument("--only", default="", help="comma-separated scenarios (default: all)")
    ap.add_argument("--rate", type=float, default=6, help="requests/s offered by the client host")
    ap.add_argument("--mix", default="0.6,0.2,0.2", help="weights of probe, path (6 waypoints), batch")
    ap.add_argument("--clients", type=int, default=2, help="clients (threads) in the generator")
    ap.add_argument("--batch", type=int, default=500)
    ap.add_argument("--server-threads", type=int, default=1)
    ap.add_argument("--lease", type=float, default=2)
    ap.add_argument("--duration", type=float, default=20)
    ap.add_argument("--fault-at", type=float, default=6)
    ap.add_argument("--fault-for", type=float, default=5)
    ap.add_argument("--deadline", type=float, default=30)
    ap.add_argument("--drain", type=float, default=40)
    ap.add_argument("--domain", type=int, default=63)
    ap.add_argument("--results", default=os.path.join(ROOT, "bench", "results"))
    ap.add_argument("--name", default="faults")
    a = ap.parse_args()
    why = netns_lab.available()
    if why:
        sys.exit(f"fault_runs.py: network namespaces unavailable: {why}")
    a.gen = os.path.join(a.build, "cli", "adcc_load_generator")
    a.adccd = os.path.join(a.build, "server", "adccd")
    cli = os.path.join(a.build, "cli", "adcc")
    for exe in (a.gen, a.adccd, cli):
        if not os.access(exe, os.X_OK):
            sys.exit(f"fault_runs.py: {exe} missing; build first (scripts/build.sh)")
    a.prefix = f"adccfault{os.getpid()}"
    a.loadavg = os.getloadavg()[0]
    names = [x for x in a.only.split(",") if x] or SCENARIOS
    for n in names:
        if n not in SCENARIOS:
            sys.exit(f"fault_runs.py: --only: unknown scenario {n!r} (known: {', '.join(SCENARIOS)})")
    tmp = tempfile.mkdtemp(prefix="adccfault-")
    pool = os.path.join(tmp, "pool.bin")
    pool_args = ["--scene", a.scene, "--pool", pool, "--batch", str(a.batch), "--mix", a.mix, "--cache", "0"]
    t0 = time.time()
    results = []
    try:
        prep = json.loads(subprocess.run([a.gen, "--prepare-only", "1", *pool_args], check=True, capture_output=True,
                                         text=True).stdout.strip().splitlines()[-1])["pool"]
        for i, n in enumerate(names):
            print(f"{n} ...", file=sys.stderr)
            s, rows, events = run_scenario(n, a, tmp, pool_args, f"adf{os.getpid() % 10000}{i}")
            print(f"  sent {s['sent']} ok {s['ok']} lost {s['lost']} dup {s['duplicated']} wrong {s['wrong']} "
                  f"errors {s['errors']} gap {s['longest_gap_s']} s, normal again {s['normal_again_s']} s, "
                  f"faulted again {s['faulted_answers_again_s']} s", file=sys.stderr)
            results.append((s, rows, events))
    finally:
        remove_segments(cli, a.prefix)
    os.makedirs(a.results, exist_ok=True)
    base = os.path.join(a.results, a.name)
    with open(base + ".csv", "w", newline="") as f:
        wr = csv.DictWriter(f, fieldnames=list(results[0][0].keys()))
        wr.writeheader()
        for s, _, _ in results:
            wr.writerow(s)
    plot(results, base + ".png", a)
    write_md(results, a, prep, time.time() - t0, base + ".md")
    print(f"wrote {base}.md, .csv, .png (temp files in {tmp})", file=sys.stderr)
    return 1 if sum(s["lost"] + s["duplicated"] + s["wrong"] for s, _, _ in results) else 0


if __name__ == "__main__":
    sys.exit(main())
