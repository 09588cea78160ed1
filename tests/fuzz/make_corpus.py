#!/usr/bin/env python3
"""Writes the seed corpora of the fuzz targets (tests/fuzz/corpus/<target>/) from tests/data
plus hand-made hostile inputs (Latin-1 names, 1e308 limits, bundle paths that leave the root).
Re-run after changing tests/data; crashers found later are added to the folders by hand
(named crash-*) and are kept by this script."""
import pathlib
import struct

HERE = pathlib.Path(__file__).resolve().parent
DATA = HERE.parent / "data"
OUT = HERE / "corpus"


def write(target, name, data):
    d = OUT / target
    d.mkdir(parents=True, exist_ok=True)
    (d / name).write_bytes(data if isinstance(data, bytes) else data.encode())


def scene_file():
    for f in sorted((DATA / "scenes").iterdir()):
        write("scene_file", f.name, f.read_bytes())
    # A Latin-1 scene: names and messages quoting them must come out valid UTF-8.
    write("scene_file", "latin1_names.yaml",
          b"name: caf\xe9\nrobots:\n  - name: r\xf6bot\n    urdf: ../urdf/arm3r.urdf\n"
          b"obstacles:\n  - name: t\xe4ble\n    box: [1, 1, 0.1]\n")
    write("scene_file", "huge_numbers.yaml",
          "robots:\n  - urdf: ../urdf/arm3r.urdf\n    base: {xyz: [1e308, 0, -1e308]}\n"
          "obstacles:\n  - name: big\n    sphere: {radius: 1e308}\n")
    write("scene_file", "mesh_and_package.yaml",
          "package_paths: [../pkgs]\nobstacles:\n  - name: m\n    mesh: {file: ../meshes/zup_mm.dae}\n"
          "  - name: s\n    mesh: {file: package://adcc_test_pkg/meshes/square.stl, scale: [2, 2, 2]}\n")


def urdf():
    for f in sorted((DATA / "urdf").glob("*.urdf")):
        write("urdf", f.name, f.read_bytes())
    arm = (DATA / "urdf" / "arm3r.urdf").read_bytes()
    write("urdf", "arm3r_with_srdf", arm + b"<!--SRDF-->" + (DATA / "urdf" / "arm3r.srdf").read_bytes())
    write("urdf", "arm3r_bad_srdf", arm + b"<!--SRDF-->" + (DATA / "urdf" / "bad_syntax.srdf").read_bytes())
    write("urdf", "multi_collision_pkg.urdf",
          (DATA / "pkgs" / "adcc_test_pkg" / "urdf" / "multi_collision.urdf").read_bytes())
    # An out-of-limits value once printed as a 300-digit %f number.
    write("urdf", "huge_limit.urdf",
          '<robot name="r"><link name="a"/><link name="b"/><joint name="j" type="revolute">'
          '<parent link="a"/><child link="b"/><axis xyz="0 0 1"/><limit lower="1e308" upper="-1e308"/>'
          '</joint></robot>')


def bundle_text(entry, files, extra=""):
    out = f"entry {entry}\n{extra}"
    for path, data in files:
        out += f"@@file {path}\n" + data.decode("latin-1") + "\n"
    return out.encode("latin-1")


def data_files(*names):
    return [("data/" + n, (DATA / n).read_bytes()) for n in names]


def bundle():
    arm = data_files("urdf/arm3r.urdf", "urdf/arm3r.srdf")
    write("bundle", "two_arms", bundle_text("data/scenes/two_arms.yaml", data_files(
        "scenes/two_arms.yaml", "urdf/arm3r.urdf", "urdf/arm3r.srdf", "urdf/prismatic_mimic.urdf",
        "urdf/package_ref.urdf", "pkgs/adcc_test_pkg/meshes/cube.obj", "meshes/cube.obj"), "source two_arms\n"))
    write("bundle", "one_arm_json", bundle_text("data/scenes/one_arm.json",
                                                data_files("scenes/one_arm.json", "urdf/arm3r.urdf")))
    write("bundle", "bare_urdf_srdf", bundle_text("data/urdf/arm3r.urdf", arm, "srdf data/urdf/arm3r.srdf\n"))
    write("bundle", "package_fallback", bundle_text("data/urdf/package_ref.urdf", data_files(
        "urdf/package_ref.urdf", "pkgs/adcc_test_pkg/meshes/cube.obj"), "fallback data/pkgs\npackage data/pkgs\n"))
    write("bundle", "latin1", bundle_text("data/urdf/latin1_names.urdf", data_files("urdf/latin1_names.urdf"),
                                          "source caf\xe9\n"))
    write("bundle", "dotdot", bundle_text("data/../x.urdf", arm))
    write("bundle", "absolute", bundle_text("/etc/passwd", [("/etc/passwd", b"root")]))
    write("bundle", "duplicate", bundle_text("data/urdf/arm3r.urdf", arm + arm))
    write("bundle", "builtin_demo", b"entry builtin:demo\n")


def request():
    dof = 6  # builtin:demo
    def msg(flags=0, method=0, dof_=dof, eps=1e-3, clearance=0.0, delta=0.05, max_s=0.5, deadline=0.0,
            bv=20000, paths=()):
        b = struct.pack("<BIiIdddddI", flags, 0, method, dof_, eps, clearance, delta, max_s, deadline, bv)
        for p in paths:
            b += struct.pack("<H", len(p)) + struct.pack(f"<{len(p)}d", *p)
        return b
    seg = [0.0] * dof + [0.5] * dof
    write("request", "one_segment", msg(paths=[seg]))
    write("request", "path_stream", msg(flags=1 | 2, paths=[[0.1 * i for i in range(dof * 4)]]))
    write("request", "three_methods", msg(method=1, paths=[seg, seg[::-1]]) )
    write("request", "fixed_step", msg(method=2, delta=0.01, paths=[seg]))
    write("request", "clearance", msg(clearance=0.05, eps=0.01, flags=4, paths=[seg]))
    write("request", "bad_lengths", msg(paths=[seg[:5], seg[:dof], seg + [1.0]]))
    write("request", "nan_inf", msg(paths=[seg[:dof] + [float("nan"), float("inf")] + [0.0] * (dof - 2)]))
    write("request", "huge_values", msg(eps=1e308, deadline=1e308, paths=[[1e308] * (2 * dof)]))
    write("request", "wrong_dof", msg(dof_=7, paths=[[0.0] * 14]))
    write("request", "bad_scene_id", msg(flags=8) + b"g" * 64)
    write("request", "too_many_paths", msg(paths=[seg] * 9))


def world():
    """World updates (world_fuzz.cc's layout): boxes, a rotated one, a shared name, bad indices."""
    box_v = [x for i in range(8) for x in (0.1 * (1 if i & 1 else -1), 0.1 * (1 if i & 2 else -1), 0.1 * (1 if i & 4 else -1))]
    box_t = [0, 1, 3, 0, 3, 2, 4, 6, 7, 4, 7, 5, 0, 4, 5, 0, 5, 1, 2, 3, 7, 2, 7, 6, 0, 2, 6, 0, 6, 4, 1, 5, 7, 1, 7, 3]
    ident = [1.0, 0, 0, 0, 1.0, 0, 0, 0, 1.0]
    turned = [0.0, -1.0, 0, 1.0, 0.0, 0, 0, 0, 1.0]

    def name(n):
        b = n.encode()
        return struct.pack("<B", len(b)) + b

    def obstacle(n, rot, pos, v, t):
        return (name(n) + struct.pack("<9d", *rot) + struct.pack("<3d", *pos) + struct.pack("<H", len(v) // 3)
                + struct.pack(f"<{len(v)}d", *v) + struct.pack("<H", len(t)) + struct.pack(f"<{len(t)}I", *t))

    def msg(obstacles, pairs=(), segment=(0.0,) * 12):
        b = struct.pack("<BB", len(obstacles), len(pairs))
        for o in obstacles:
            b += o
        for a, c in pairs:
            b += name(a) + name(c)
        return b + struct.pack(f"<{len(segment)}d", *segment)

    write("world", "one_box", msg([obstacle("box", ident, (0.6, 0.2, 0.3), box_v, box_t)]))
    write("world", "two_boxes_pair", msg([obstacle("a", ident, (0.5, 0, 0.2), box_v, box_t),
                                          obstacle("b", turned, (-0.5, 0.3, 0.2), box_v, box_t)], [("a", "b")],
                                         segment=(0.1,) * 6 + (1.0,) * 6))
    write("world", "same_name", msg([obstacle("x", ident, (0, 0, 0), box_v, box_t)] * 2))
    write("world", "bad_index", msg([obstacle("x", ident, (0, 0, 0), box_v, box_t[:-1] + [99])]))
    write("world", "not_a_rotation", msg([obstacle("x", [2.0] + ident[1:], (0, 0, 0), box_v, box_t)]))
    write("world", "far_away", msg([obstacle("x", ident, (1e7, 0, 0), box_v, box_t)]))
    write("world", "degenerate", msg([obstacle("flat", ident, (0.4, 0, 0), [0.0] * 24, box_t)]))


if __name__ == "__main__":
    scene_file()
    urdf()
    bundle()
    request()
    world()
    for t in sorted(OUT.iterdir()):
        print(t.name, len(list(t.iterdir())), "files")
