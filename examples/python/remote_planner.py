"""A lazy roadmap planner in Python that submits whole candidate paths to adccd.

Milestones are sampled in the joint-limit box and certified by the daemon (zero-length
segments, one request); a k-nearest-neighbour roadmap is built without checking its edges; the
shortest roadmap path is sent as ONE multi-segment path (the daemon interleaves its segments'
queues, II-D, and stops at the first collision); a colliding path names its first colliding
segment (witness.segment): that edge is removed and the next shortest path is tried. Every path
returned is certified free by the refined checker.

    build/server/adccd --domain 42 &
    PYTHONPATH=build/python python3 examples/python/remote_planner.py --domain 42 --scene builtin:demo
"""

import argparse
import heapq
import sys

import numpy as np

import adcc


def shortest_path(n, edges, start, goal):
    """Dijkstra over {(i, j): length}; the list of milestone indices, or None."""
    adj = [[] for _ in range(n)]
    for (i, j), w in edges.items():
        adj[i].append((j, w))
        adj[j].append((i, w))
    dist, prev, heap = {start: 0.0}, {}, [(0.0, start)]
    while heap:
        d, u = heapq.heappop(heap)
        if u == goal:
            path = [u]
            while u in prev:
                u = prev[u]
                path.append(u)
            return path[::-1]
        if d > dist.get(u, np.inf):
            continue
        for v, w in adj[u]:
            if d + w < dist.get(v, np.inf):
                dist[v], prev[v] = d + w, u
                heapq.heappush(heap, (d + w, v))
    return None


def plan(client, remote, start, goal, milestones=150, k=8, seed=1, max_paths=200, **options):
    rng = np.random.default_rng(seed)
    lo, hi = remote.lower.copy(), remote.upper.copy()
    lo[~np.isfinite(lo)], hi[~np.isfinite(hi)] = -np.pi, np.pi
    samples = lo + rng.uniform(size=(milestones, remote.dof)) * (hi - lo)
    # Milestones: one request of zero-length segments (a milestone is valid iff certified).
    ok = client.check(remote, np.stack([samples, samples], axis=1), **options).free
    nodes = np.concatenate([[start, goal], samples[ok]])
    print("milestones: %d of %d certified" % (ok.sum(), milestones))
    d = np.linalg.norm(nodes[:, None] - nodes[None], axis=2)
    edges = {}
    for i in range(len(nodes)):
        for j in np.argsort(d[i])[1:k + 1]:
            edges[(min(i, j), max(i, j))] = d[i, j]
    for attempt in range(max_paths):
        route = shortest_path(len(nodes), edges, 0, 1)
        if route is None:
            return None, attempt
        r = client.check(remote, [nodes[route]], **options)[0]  # the whole candidate path, one request
        if r.verdict == adcc.Verdict.FREE:
            return nodes[route], attempt + 1
        if r.verdict != adcc.Verdict.COLLIDING:
            raise RuntimeError("path undecided: %s" % r.message)
        # The daemon stopped at the first colliding segment: drop that edge and try again.
        s = r.witness.segment
        del edges[(min(route[s], route[s + 1]), max(route[s], route[s + 1]))]
    return None, max_paths


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--domain", type=int, default=42)
    ap.add_argument("--scene", default="builtin:demo")
    ap.add_argument("--milestones", type=int, default=150)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--connect-timeout", type=float, default=10.0)
    args = ap.parse_args(argv)
    with adcc.Client(domain=args.domain, connect_timeout=args.connect_timeout) as client:
        remote = client.upload_scene(args.scene)
        print("scene", remote)
        # Start and goal: the two ends of a seeded free segment of the local copy's sampler,
        # pushed apart along the way.
        local = adcc.Scene(args.scene)
        start = local.sample_segments(1, seed=args.seed, kind="free")[0, 0]
        goal = local.sample_segments(1, seed=args.seed + 1, kind="free")[0, 1]
        path, tries = plan(client, remote, start, goal, milestones=args.milestones, seed=args.seed)
        if path is None:
            print("no path found after %d candidate paths" % tries)
            return 1
        print("certified path of %d waypoints after %d candidate path(s)" % (len(path), tries))
        # Check: the same answer in process.
        assert adcc.Checker(local).check_path(path).verdict == adcc.Verdict.FREE
        return 0


if __name__ == "__main__":
    sys.exit(main())
