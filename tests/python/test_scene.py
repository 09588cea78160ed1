"""adcc.Scene: every way to load one, info, static check and distance, against the CLI."""

import numpy as np
import pytest

import adcc
from conftest import DATA, run_cli


def test_builtin_scenes_listed():
    names = [n for n, _ in adcc.builtin_scenes()]
    assert "demo" in names and "fig1a" in names


def test_info_matches_cli(cli, demo):
    (expected,) = run_cli(cli, "scene", "info", "--scene", "builtin:demo")
    assert demo.info() == expected
    assert demo.dof == expected["dof"] == len(demo.joint_names)
    assert demo.joint_names == [j["name"] for j in expected["joints"]]
    assert demo.object_names == [o["name"] for o in expected["objects"]]
    np.testing.assert_array_equal(demo.lower, [j["lower"] for j in expected["joints"]])
    assert demo.id == expected["id"] and len(demo.id) == 64


def test_urdf_with_srdf_and_scene_file(cli):
    urdf, srdf = str(DATA / "urdf" / "arm3r.urdf"), str(DATA / "urdf" / "arm3r.srdf")
    arm = adcc.Scene(urdf, srdf=srdf)
    (expected,) = run_cli(cli, "scene", "info", "--scene", urdf, "--srdf", srdf)
    assert arm.info() == expected
    assert arm.info()["pairs"]["disabled"] > adcc.Scene(urdf).info()["pairs"]["disabled"]
    two = adcc.Scene(str(DATA / "scenes" / "two_arms.yaml"))
    (expected,) = run_cli(cli, "scene", "info", "--scene", str(DATA / "scenes" / "two_arms.yaml"))
    assert two.info() == expected


def test_blob_round_trip(tmp_path, demo):
    again = adcc.Scene.from_blob(demo.blob)
    assert again.id == demo.id and again.info() == demo.info()
    path = str(tmp_path / "demo.adccs")
    demo.save(path)
    loaded = adcc.Scene(path)
    assert loaded.id == demo.id and loaded.argument == ""


def test_static_check_and_distance_match_cli(cli, demo):
    for seed in range(4):
        q = demo.sample_segments(1, seed=seed + 1)[0, 0]
        config = ",".join(repr(float(x)) for x in q)
        (expected,) = run_cli(cli, "scene", "check", "--scene", "builtin:demo", "--config", config)
        r = demo.static_check(q)
        assert r.collides == expected["collides"]
        assert [list(p) for p in r.pairs] == expected["pairs"]
        assert r.stats.bv_tests == expected["stats"]["bv_tests"]
        for method in ("greedy", "exact", "collide"):
            (expected,) = run_cli(cli, "distance", "--scene", "builtin:demo", "--config", config, "--method", method)
            got = demo.distance(q, method=method)
            assert [(p.a, p.b) for p in got] == [(p["a"], p["b"]) for p in expected["pairs"]]
            if method == "collide":
                assert [p.collides for p in got] == [p["collides"] for p in expected["pairs"]]
            else:
                np.testing.assert_allclose([p.distance for p in got], [p["distance"] for p in expected["pairs"]],
                                           rtol=1e-12, atol=1e-15)


def test_colliding_configuration_found(demo):
    seg = demo.sample_segments(1, seed=3, kind="colliding")[0]
    r = adcc.Checker(demo).check_segment(seg[0], seg[1], epsilon=0)
    assert r.verdict == adcc.Verdict.COLLIDING
    assert demo.static_check(r.witness.q).collides or min(p.distance for p in demo.distance(r.witness.q)) <= 1e-9


def test_load_errors_name_the_file(tmp_path):
    with pytest.raises(adcc.InputError) as e:
        adcc.Scene(str(tmp_path / "missing.yaml"))
    assert "missing.yaml" in str(e.value)
    with pytest.raises(adcc.SceneFileError) as e:
        adcc.Scene(str(DATA / "scenes" / "bad_unknown_key.yaml"))
    assert e.value.source.endswith("bad_unknown_key.yaml") and isinstance(e.value, ValueError)
    with pytest.raises(adcc.RobotModelError):
        adcc.Scene(str(DATA / "urdf" / "bad_planar.urdf"))
    with pytest.raises(adcc.InputError, match="nosuch"):
        adcc.Scene("builtin:nosuch")
    with pytest.raises(adcc.BlobError):
        adcc.Scene.from_blob(b"not a blob at all" * 10)
    bad = tmp_path / "bad.adccs"
    bad.write_bytes(adcc.Scene("builtin:demo").blob[:1000])
    with pytest.raises(adcc.BlobError) as e:
        adcc.Scene(str(bad))
    assert "bad.adccs" in str(e.value)


def test_static_check_out_of_limits_is_a_configuration_error(demo):
    q = demo.upper + 1.0
    with pytest.raises(adcc.ConfigurationError) as e:
        demo.static_check(q)
    assert "joint" in str(e.value) or "limit" in str(e.value)
