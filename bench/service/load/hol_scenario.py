#!/usr/bin/env python3
"""Head-of-line blocking between clients (issue 17): the scenario a new user tried, as a bench.

    bench/service/load/hol_scenario.py [--baseline BUILD_DIR]   # ~1 minute per build on 2 cores

With --baseline (e.g. a build of main), the same rounds run against that build's adccd and
adcc too, in the same invocation, and both tables are written.

A 2-worker adccd with --max-queued-paths 3000 and builtin:fig11c preloaded (loopback, private
DDS domain and shm prefix). First the idle wall time of a 10-path `adcc submit` (median of 5).
Then three rounds:
  refused   six clients submit 1,000 paths at once (some are admitted, the others answered
            busy and exit at once), and a seventh submits 10 paths 0.3 s later;
  stalled   the same, with one admitted client stopped (SIGSTOP, lease 30 s) before its
            final arrives: its reader acknowledges nothing;
  killed    the same, with one admitted client killed (SIGKILL) mid-batch.
For each: the seventh client's wall time and its ratio to idle (target: <= 2x idle), and the
admitted clients' wall times. Writes bench/results/hol.md; exits 1 when the target is missed.
"""
import os
import signal
import statistics
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
ADCCD = ADCC = None
DOMAIN = str(150 + os.getpid() % 50)
PREFIX = "adcchol%d" % os.getpid()


def submit(n, seed, lease="5"):
    return subprocess.Popen([ADCC, "submit", "--scene", "builtin:fig11c", "--random", str(n), "--seed", str(seed),
                             "--domain", DOMAIN, "--lease", lease], stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)


def timed(n, seed):
    t0 = time.monotonic()
    rc = submit(n, seed).wait()
    return time.monotonic() - t0, rc


def round_(kind):
    starts = {}
    big = []
    for i in range(6):
        starts[i] = time.monotonic()
        big.append(submit(1000, 100 + i, lease="30" if kind == "stalled" else "5"))
    time.sleep(0.3)
    victim = None
    if kind in ("stalled", "killed"):
        time.sleep(0.2)
        running = [p for p in big if p.poll() is None]  # the admitted ones are still waiting
        if running:
            victim = running[0]
            victim.send_signal(signal.SIGSTOP if kind == "stalled" else signal.SIGKILL)
    small_s, small_rc = timed(10, 7)
    admitted = []
    for p in big:
        if p is victim:
            continue
        rc = p.wait()
        admitted.append((rc, time.monotonic() - starts[big.index(p)]))
    if victim is not None:
        victim.send_signal(signal.SIGKILL)
        victim.wait()
    return small_s, small_rc, admitted


def run(build):
    global ADCCD, ADCC
    ADCCD = os.path.join(build, "server", "adccd")
    ADCC = os.path.join(build, "cli", "adcc")
    daemon = subprocess.Popen([ADCCD, "--domain", DOMAIN, "--shm-prefix", PREFIX, "--threads", "2",
                               "--max-queued-paths", "3000", "--preload", "builtin:fig11c"],
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    rows = []
    try:
        time.sleep(1.5)
        idle = statistics.median(timed(10, 7)[0] for _ in range(5))
        for kind in ("refused", "stalled", "killed"):
            s, rc, admitted = round_(kind)
            rows.append((kind, s, rc, admitted))
            time.sleep(1)
    finally:
        daemon.send_signal(signal.SIGTERM)
        daemon.wait()
        for f in os.listdir("/dev/shm"):
            if f.startswith(PREFIX + "."):
                os.unlink(os.path.join("/dev/shm", f))
        time.sleep(3)  # the next daemon gets a domain free of this one's participants
    ok = all(s <= 2 * idle and rc == 0 for _, s, rc, _ in rows)
    lines = ["## `%s`" % os.path.relpath(build, ROOT) if build.startswith(ROOT) else "## `%s`" % build, "",
             "Idle wall time of the 10-path `adcc submit` (median of 5): **%.3f s**." % idle, "",
             "| round | 10-path client wall s | x idle | exit | other clients (exit: wall s) |", "|---|---|---|---|---|"]
    for kind, s, rc, admitted in rows:
        lines.append("| %s | %.3f | %.2f | %d | %s |" % (kind, s, s / idle, rc,
                                                         ", ".join("%d: %.2f" % a for a in admitted)))
    lines += ["", "Target (the 10-path client within 2x idle in every round): **%s**." % ("met" if ok else "missed"), ""]
    return ok, lines


def main():
    builds = [os.environ.get("ADCC_BUILD_DIR", os.path.join(ROOT, "build"))]
    if "--baseline" in sys.argv:
        builds.append(sys.argv[sys.argv.index("--baseline") + 1])
    load0 = os.getloadavg()[0]
    lines = ["# Head-of-line blocking between clients (issue 17)", "",
             "`bench/service/load/hol_scenario.py %s`: 2-worker adccd, `--max-queued-paths 3000`, builtin:fig11c; six" %
             " ".join(sys.argv[1:]),
             "clients submit 1,000 paths at once, a seventh 10 paths 0.3 s later (rounds: see the script).",
             "Load average at start: %.1f on %d cores." % (load0, os.cpu_count()), ""]
    ok_all = True
    for b in builds:
        ok, part = run(b)
        ok_all = ok_all and ok
        lines += part
    out = os.path.join(ROOT, "bench", "results", "hol.md")
    with open(out, "w") as f:
        f.write("\n".join(lines))
    print("\n".join(lines))
    return 0 if ok_all else 1


if __name__ == "__main__":
    sys.exit(main())
