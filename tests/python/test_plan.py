"""adcc.plan: A-SBL in process (sbl_planner.h over LocalPathChecker): certified paths between the
free ends of a colliding segment, deterministic per seed, smoothing never lengthens, bad queries
are reported, not crashed on. (The remote planner is in test_remote.py.)"""

import numpy as np
import pytest

import adcc


@pytest.fixture(scope="module")
def query(demo):
    seg = demo.sample_segments(1, seed=8, kind="colliding")[0]  # both ends free, the segment not
    return seg[0], seg[1]


def test_a_sbl_path_is_certified(demo, query):
    start, goal = query
    r = adcc.plan(demo, start, goal, seed=3, time_limit=60, smooth=20)
    assert r.status == "solved" and r.solved and r.certified, r.message
    assert r.path.shape[1] == demo.dof and len(r.path) >= 3  # the straight segment collides
    np.testing.assert_array_equal(r.path[0], start)
    np.testing.assert_array_equal(r.path[-1], goal)
    assert adcc.Checker(demo).check_path(r.path).verdict == adcc.Verdict.FREE
    assert r.progress["candidates"] >= 2 and r.progress["segments_rejected"] >= 1
    assert r.smoothed.final_length <= r.smoothed.initial_length + 1e-12
    assert abs(r.smoothed.initial_length - r.length) < 1e-9
    assert adcc.Checker(demo).check_path(r.smoothed.path).verdict == adcc.Verdict.FREE
    again = adcc.plan(demo, start, goal, seed=3, time_limit=60)
    np.testing.assert_array_equal(again.path, r.path)  # the same seed, the same roadmap


def test_progress_callback(demo, query):
    seen = []
    r = adcc.plan(demo, *query, seed=4, time_limit=60, on_progress=seen.append, progress_period=0.0)
    assert seen and "milestones" in seen[-1] and r.solved


def test_sbl_is_not_certified(demo, query):
    r = adcc.plan(demo, *query, seed=3, method="fixed", delta=0.05, time_limit=60)
    assert r.status in ("solved", "time_limit") and not r.certified


def test_bad_queries(demo, query):
    start, goal = query
    with pytest.raises(adcc.ConfigurationError, match="goal"):
        adcc.plan(demo, start, np.full(demo.dof, np.nan))
    with pytest.raises(adcc.ConfigurationError, match="start"):
        adcc.plan(demo, start[:-1], goal)
    colliding = adcc.Checker(demo).check_segment(*demo.sample_segments(1, seed=3, kind="colliding")[0]).witness.q
    r = adcc.plan(demo, colliding, goal, time_limit=10)
    assert r.status == "invalid_query" and "start" in r.message and r.path is None
    with pytest.raises(adcc.InputError, match="rho"):
        adcc.plan(demo, start, goal, rho=2)
    with pytest.raises(TypeError):
        adcc.plan(demo, start, goal, on_progress=3)
    with pytest.raises(TypeError):
        adcc.plan(None, start, goal)
