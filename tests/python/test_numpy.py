"""numpy in and out: shapes, dtypes and values are checked, with a clear exception naming the index."""

import numpy as np
import pytest

import adcc


@pytest.fixture(scope="module")
def checker(demo):
    return adcc.Checker(demo, cache=False)


@pytest.fixture(scope="module")
def seg(demo):
    return demo.sample_segments(1, seed=2)[0]


def test_accepted_inputs(demo, checker, seg):
    ref = checker.check_segment(seg[0], seg[1]).verdict
    assert checker.check_segment(list(seg[0]), tuple(seg[1])).verdict == ref
    assert checker.check_segment(seg[0].astype(np.float32).astype(np.float64), seg[1]).verdict is not None
    assert checker.check_segment(np.asfortranarray(seg)[0], seg[1]).verdict == ref
    # Non-contiguous views and integer arrays are converted.
    big = np.zeros((2, 3 * demo.dof))
    big[:, ::3] = seg
    assert checker.check_segment(big[0, ::3], big[1, ::3]).verdict == ref
    zeros = np.zeros(demo.dof, dtype=np.int64)
    assert checker.check_segment(zeros, zeros).verdict in (adcc.Verdict.FREE, adcc.Verdict.COLLIDING)
    batch = checker.check_batch(np.stack([seg] * 3))
    assert batch.verdicts.shape == (3,) and batch.free_prefix.dtype == np.float64
    assert batch.witness_t.shape == (3,)
    empty = checker.check_batch(np.zeros((0, 2, demo.dof)))
    assert len(empty) == 0 and empty.verdicts.shape == (0,)


def test_witness_q_is_an_array(demo, checker):
    seg = demo.sample_segments(1, seed=3, kind="colliding")[0]
    r = checker.check_segment(*seg)
    assert isinstance(r.witness.q, np.ndarray) and r.witness.q.shape == (demo.dof,)
    assert r.witness.q.dtype == np.float64


def test_wrong_dof(demo, checker, seg):
    with pytest.raises(adcc.ConfigurationError, match=r"dof = %d" % demo.dof) as e:
        checker.check_segment(seg[0][:-1], seg[1])
    assert e.value.source == "q_a" and isinstance(e.value, ValueError)
    with pytest.raises(adcc.ConfigurationError, match=r"\(n, k, dof\)"):
        checker.check_batch(np.zeros((4, 2, demo.dof + 1)))
    with pytest.raises(adcc.ConfigurationError, match=r"\(k, dof\)"):
        checker.check_path(np.zeros((3, demo.dof - 1)))


def test_wrong_shape(demo, checker, seg):
    with pytest.raises(adcc.ConfigurationError, match=r"shape \(dof,\)"):
        checker.check_segment(seg, seg[1])
    with pytest.raises(adcc.ConfigurationError, match=r"\(n, 2, dof\)"):
        checker.check_batch(np.zeros((5, demo.dof)))
    with pytest.raises(adcc.ConfigurationError, match="at least 2 waypoints"):
        checker.check_path(seg[:1])
    with pytest.raises(adcc.ConfigurationError, match="at least 2 waypoints"):
        checker.check_batch(np.zeros((3, 1, demo.dof)))
    with pytest.raises(adcc.ConfigurationError, match="not an array of numbers|waypoints"):
        checker.check_batch([[[0.0] * demo.dof, [0.0] * demo.dof], [[0.0] * demo.dof]])


def test_wrong_dtype(demo, checker, seg):
    with pytest.raises(adcc.ConfigurationError, match="dtype"):
        checker.check_segment(np.array(["a"] * demo.dof), seg[1])
    with pytest.raises(adcc.ConfigurationError, match="dtype"):
        checker.check_segment(seg[0].astype(complex), seg[1])
    with pytest.raises(adcc.ConfigurationError, match="dtype"):
        checker.check_segment(np.ones(demo.dof, dtype=bool), seg[1])
    with pytest.raises(adcc.ConfigurationError):
        checker.check_segment(None, seg[1])


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_non_finite_names_the_index(demo, checker, seg, bad):
    segs = np.stack([seg] * 5)
    segs[3, 1, 2] = bad
    with pytest.raises(adcc.ConfigurationError) as e:
        checker.check_batch(segs)
    assert e.value.source == "paths"
    assert e.value.element == "index 3, waypoint 1, joint 2", e.value.element
    q = seg[0].copy()
    q[4] = bad
    with pytest.raises(adcc.ConfigurationError, match="joint 4"):
        checker.check_segment(q, seg[1])
    with pytest.raises(adcc.ConfigurationError, match="joint 4"):
        demo.static_check(q)


def test_nothing_crashes_on_garbage(demo, checker):
    for junk in (object(), "abc", 3.5, {}, [[1, 2], [3]], np.zeros((2, 2, 2, demo.dof))):
        with pytest.raises((adcc.InputError, TypeError)):
            checker.check_batch(junk)
        with pytest.raises((adcc.InputError, TypeError)):
            checker.check_segment(junk, junk)


def test_bad_constructor_arguments(demo):
    with pytest.raises(TypeError):
        adcc.Checker(None)
    with pytest.raises(adcc.InputError, match="threads"):
        adcc.Checker(demo, threads=-1)
    with pytest.raises(adcc.InputError, match="threads"):
        adcc.Checker(demo).check_batch(np.zeros((1, 2, demo.dof)), threads=100000)
    with pytest.raises(adcc.InputError, match="domain"):
        adcc.Client(domain=1000, connect_timeout=0)
    with pytest.raises(adcc.InputError, match="kind"):
        demo.sample_segments(2, kind="weird")
