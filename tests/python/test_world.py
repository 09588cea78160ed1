"""adcc.EditableScene (one robot, many worlds) and adcc.load_moveit (MoveIt's files)."""

import numpy as np
import pytest

import adcc
from conftest import DATA


def translation(x, y, z):
    T = np.eye(4)
    T[:3, 3] = [x, y, z]
    return T


def test_editable_scene_edits_the_world_and_each_world_is_a_new_scene():
    cell = adcc.EditableScene("builtin:demo")
    first = cell.scene()
    assert cell.obstacle_names, "the demo's obstacles are the first world"
    whole = adcc.Scene("builtin:demo")
    assert first.dof == whole.dof and sorted(first.object_names) == sorted(whole.object_names)
    q = np.zeros(first.dof)
    # A box around the robot's base: every configuration collides; moved away, the base is free again.
    cell.add_box("crate", [0.3, 0.3, 0.3], translation(0, 0, 0.1))
    boxed = cell.scene()
    assert boxed.id != first.id
    assert boxed.static_check(q).collides
    cell.move("crate", translation(5, 5, 5))
    assert cell.scene().static_check(q).collides == first.static_check(q).collides
    cell.remove("crate")
    assert "crate" not in cell.obstacle_names
    with pytest.raises(adcc.InputError, match="obstacle 'crate'"):
        cell.remove("crate")
    with pytest.raises(adcc.InputError, match="not a rigid transform"):
        cell.add_box("bad", [1, 1, 1], np.diag([2.0, 1, 1, 1]))
    with pytest.raises(adcc.InputError, match="vertex index 7"):
        cell.add_mesh("m", np.zeros((3, 3)), np.array([[0, 1, 7]]))


def test_primitives_stay_exact_shapes():
    cell = adcc.EditableScene("builtin:demo")
    cell.add_cylinder("tin", 0.05, 0.2, translation(2, 0, 0))
    cell.add_capsule("rail", 0.03, 0.5, translation(2, 1, 0))
    cell.add_sphere("orb", 0.1, translation(2, -1, 0))
    objects = {o["name"]: o for o in cell.scene().info()["objects"]}
    for name in ("tin", "rail", "orb"):
        assert objects[name]["shapes"] == 1 and objects[name]["triangles"] == 0, objects[name]
    with pytest.raises(adcc.InputError, match=r"obstacle 'thin'.*shapes\[0\].*radius must be positive"):
        cell.add_capsule("thin", -0.1, 0.5)
    assert "thin" not in cell.obstacle_names


def test_a_cached_free_segment_is_not_free_once_an_obstacle_moves_into_it():
    cell = adcc.EditableScene("builtin:demo")
    scene = cell.scene()
    (q_a, q_b), = scene.sample_segments(1, seed=21, kind="free")
    assert adcc.Checker(scene, cache=True).check_segment(q_a, q_b).free
    mid = 0.5 * (q_a + q_b)
    # Grow a box at the origin until the middle configuration collides with it.
    for size in (0.5, 1.0, 2.0, 4.0):
        cell.clear()
        cell.add_box("wall", [size, size, size], translation(0, 0, 0))
        if cell.scene().static_check(mid).collides:
            break
    moved = cell.scene()
    assert moved.static_check(mid).collides
    assert not adcc.Checker(moved, cache=True).check_segment(q_a, q_b).free


def test_load_moveit_reads_the_group_the_start_and_the_goal():
    p = adcc.load_moveit(str(DATA / "urdf" / "arm3r.urdf"), str(DATA / "moveit" / "arm3r.srdf"),
                         str(DATA / "moveit" / "scene.yaml"), str(DATA / "moveit" / "request.yaml"))
    assert p["group"] == "upper"
    assert p["scene"].joint_names == ["shoulder", "elbow"]
    np.testing.assert_allclose(p["start"], [-1.2, 0.3])
    np.testing.assert_allclose(p["goal"], [1.2, -0.3])
    assert p["allowed_planning_time"] == 5
    assert "pillar" in p["scene"].object_names and "tool_box" in p["scene"].object_names


def test_load_moveit_errors_name_the_file_and_field(tmp_path):
    bad = tmp_path / "scene.yaml"
    bad.write_text("world:\n  octomap:\n    octomap: {data: [1]}\n")
    with pytest.raises(adcc.SceneFileError, match=r"scene.yaml: world.octomap: octomaps are not supported"):
        adcc.load_moveit(str(DATA / "urdf" / "arm3r.urdf"), str(DATA / "moveit" / "arm3r.srdf"), str(bad),
                         group="arm")
