#!/usr/bin/env python3
"""Writes a development cell in the layout of bench/cells (the OMPL peer's export): DIR/ur10_plate/
scene.yaml (the shared UR10, a 4 mm plate in reach), obstacles/plate.stl, pairs.csv (the candidate
pairs adcc compiles: every link pair not joined by a joint, and every moving link with the plate)
and segments.csv (seeded random segments, endpoints not checked). Only for developing
peer_hpp.cc before the exported cells exist; the benchmark itself runs on the exported cells.

    bench/peers/hpp/make_dev_cell.py OUT_DIR [--segments 60] [--seed 1]
"""
import argparse, math, os, random, struct, xml.etree.ElementTree as ET

p = argparse.ArgumentParser()
p.add_argument("out")
p.add_argument("--segments", type=int, default=60)
p.add_argument("--seed", type=int, default=1)
p.add_argument("--models", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "../../../../shared/models"))
a = p.parse_args()

urdf = os.path.abspath(os.path.join(a.models, "ur10/robot.urdf"))
cell = os.path.join(a.out, "ur10_plate")
os.makedirs(os.path.join(cell, "obstacles"), exist_ok=True)

# A 0.8 x 0.8 x 0.004 m plate at z = 0.6, 0.5 m in front of the base (world frame, 12 triangles).
cx, cy, cz, hx, hy, hz = 0.7, 0.0, 0.6, 0.4, 0.4, 0.002
v = [(cx + sx * hx, cy + sy * hy, cz + sz * hz) for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]
faces = [(0, 1, 3), (0, 3, 2), (4, 6, 7), (4, 7, 5), (0, 4, 5), (0, 5, 1), (2, 3, 7), (2, 7, 6), (0, 2, 6), (0, 6, 4),
         (1, 5, 7), (1, 7, 3)]
with open(os.path.join(cell, "obstacles/plate.stl"), "wb") as f:
    f.write(b"\0" * 80 + struct.pack("<I", len(faces)))
    for t in faces:
        f.write(struct.pack("<3f", 0, 0, 0))
        for i in t:
            f.write(struct.pack("<3f", *v[i]))
        f.write(b"\0\0")

with open(os.path.join(cell, "scene.yaml"), "w") as f:
    f.write("# development cell for bench/hpp (make_dev_cell.py)\nname: ur10_plate\nexclude_adjacent: true\n")
    f.write(f"robots:\n  - urdf: {os.path.relpath(urdf, cell)}\n    base: {{xyz: [0, 0, 0], rpy: [0, 0, 0]}}\n")
    f.write("obstacles:\n  - name: plate\n    mesh: {file: obstacles/plate.stl}\n")

root = ET.parse(urdf).getroot()
links = [l.get("name") for l in root.findall("link") if l.find("collision") is not None]
parent = {j.find("child").get("link"): (j.find("parent").get("link"), j.get("type")) for j in root.findall("joint")}
joints = [j for j in root.findall("joint") if j.get("type") in ("revolute", "continuous", "prismatic")]

def body(l):  # the moving body a link belongs to (links behind fixed joints merge)
    while l in parent and parent[l][1] == "fixed":
        l = parent[l][0]
    return l

def adjacent(x, y):
    return any(parent.get(c, (None,))[0] == o for c, o in ((x, y), (y, x)))

with open(os.path.join(cell, "pairs.csv"), "w") as f:
    f.write("a,b\n")
    for i, x in enumerate(links):
        for y in links[i + 1:]:
            if body(x) != body(y) and not adjacent(x, y):
                f.write(f"{x},{y}\n")
    for x in links:
        if body(x) != "base_link" and x in parent and body(x) != body("base_link"):
            f.write(f"{x},plate\n")

rng = random.Random(a.seed)
lim = [(float(j.find("limit").get("lower")), float(j.find("limit").get("upper"))) for j in joints]
lim = [(max(lo, -math.pi), min(hi, math.pi)) for lo, hi in lim]
with open(os.path.join(cell, "segments.csv"), "w") as f:
    f.write("segment," + ",".join(f"{e}:{j.get('name')}" for e in "ab" for j in joints) + "\n")
    for k in range(a.segments):
        qa = [rng.uniform(lo, hi) for lo, hi in lim]
        qc = [rng.uniform(lo, hi) for lo, hi in lim]
        s = rng.uniform(0.05, 0.3)
        qb = [x + s * (c - x) for x, c in zip(qa, qc)]
        f.write(f"{k}," + ",".join(f"{x:.17g}" for x in qa + qb) + "\n")
print(os.path.join(cell, "scene.yaml"))
