"""In-process checking: the verdicts, witnesses and free prefixes equal the C++ CLI's on the same
seeded segments and paths, for one segment, one path and a batch on the worker pool."""

import numpy as np
import pytest

import adcc
from conftest import run_cli


def write_segments(path, segments):
    with open(path, "w") as f:
        for a, b in segments:
            f.write(" ".join(repr(float(x)) for x in np.concatenate([a, b])) + "\n")


def write_paths(path, paths):
    with open(path, "w") as f:
        for p in paths:
            for q in p:
                f.write(" ".join(repr(float(x)) for x in q) + "\n")
            f.write("\n")


def assert_same(result, line, path=False):
    assert adcc.Verdict(result.verdict).name.lower() == line["verdict"], (result, line)
    if "witness" in line:
        w = line["witness"]
        assert result.witness is not None
        assert result.witness.t == w["t"]
        assert [result.witness.a_name, result.witness.b_name] == [w["a"], w["b"]]
        np.testing.assert_array_equal(result.witness.q, w["q"])
        if path:
            assert result.witness.segment == w["segment"]
    else:
        assert result.witness is None
    if "free_prefix" in line:
        assert result.free_prefix == line["free_prefix"]
    # The work done is the same too, unless one side resumed a queue from its cache (paths of a
    # batch sharing a segment).
    if result.stats.cache_hits == 0 and line["stats"]["cache_hits"] == 0:
        assert result.stats.bv_tests == line["stats"]["bv_tests"]
        assert result.stats.queue_pops == line["stats"]["queue_pops"]


@pytest.mark.parametrize("method", ["refined", "adaptive"])
def test_segments_equal_cli(cli, demo, tmp_path, method):
    segs = np.concatenate([demo.sample_segments(20, seed=11), demo.sample_segments(10, seed=12, kind="colliding")])
    write_segments(tmp_path / "s.txt", segs)
    lines = run_cli(cli, "check", "--scene", "builtin:demo", "--segments", str(tmp_path / "s.txt"), "--method", method,
                    "--free-prefix", "--epsilon", "0.001")
    assert len(lines) == len(segs)
    assert {l["verdict"] for l in lines} >= {"free", "colliding"}
    # A fresh checker per call: the CLI starts with an empty cache too (stats would differ).
    batch = adcc.Checker(demo, threads=2).check_batch(segs, method=method, free_prefix=True, epsilon=0.001)
    assert len(batch) == len(segs) and batch.threads == 2
    for r, line in zip(batch, lines):
        assert_same(r, line)
    np.testing.assert_array_equal(batch.verdicts, [int(getattr(adcc.Verdict, l["verdict"].upper())) for l in lines])
    assert batch.verdicts.dtype == np.int8 and batch.free.dtype == np.bool_
    np.testing.assert_array_equal(batch.free, batch.verdicts == int(adcc.Verdict.FREE))
    assert batch.counts()["colliding"] == sum(l["verdict"] == "colliding" for l in lines)
    for i in range(0, len(segs), 7):
        one = adcc.Checker(demo).check_segment(segs[i, 0], segs[i, 1], method=method, free_prefix=True)
        assert_same(one, lines[i])


def test_paths_equal_cli(cli, demo, tmp_path):
    # Three-segment paths through sampled configurations (all within the joint limits).
    segs = demo.sample_segments(13, seed=21)
    paths = [np.stack([segs[i, 0], segs[i, 1], segs[i + 1, 0], segs[i + 1, 1]]) for i in range(12)]
    write_paths(tmp_path / "p.txt", paths)
    lines = run_cli(cli, "check", "--scene", "builtin:demo", "--paths", str(tmp_path / "p.txt"), "--free-prefix")
    batch = adcc.Checker(demo).check_batch(np.stack(paths), free_prefix=True)
    for r, line in zip(batch, lines):
        assert_same(r, line, path=True)
    for i in (0, 5):
        assert_same(adcc.Checker(demo).check_path(paths[i], free_prefix=True), lines[i], path=True)
    ragged = adcc.Checker(demo).check_batch([paths[0], paths[1][:2], paths[2][:3]], free_prefix=True)
    assert [r.verdict for r in ragged][0] == batch[0].verdict and len(ragged) == 3


def test_threads_do_not_change_answers(demo):
    segs = demo.sample_segments(40, seed=31)
    one = adcc.Checker(demo, threads=1, cache=False).check_batch(segs)
    two = adcc.Checker(demo, cache=False).check_batch(segs, threads=2)
    np.testing.assert_array_equal(one.verdicts, two.verdicts)
    np.testing.assert_array_equal(one.witness_t, two.witness_t)


def test_options(demo):
    seg = demo.sample_segments(1, seed=3, kind="colliding")[0]
    checker = adcc.Checker(demo, cache=False)
    assert checker.check_segment(*seg, method=adcc.Method.ADAPTIVE).verdict == adcc.Verdict.COLLIDING
    assert checker.check_segment(*seg, method="fixed", delta=0.001).verdict == adcc.Verdict.COLLIDING
    no_prefix = checker.check_segment(*seg)
    with_prefix = checker.check_segment(*seg, free_prefix=True)
    assert no_prefix.free_prefix == 0 and 0 <= with_prefix.free_prefix <= with_prefix.witness.t
    budget = checker.check_segment(*seg, max_bv_tests=1)
    assert budget.verdict in (adcc.Verdict.UNDECIDED, adcc.Verdict.COLLIDING)
    if budget.verdict == adcc.Verdict.UNDECIDED:
        assert budget.error == adcc.ErrorCode.BUDGET_EXHAUSTED
    free = demo.sample_segments(1, seed=4, kind="free")[0]
    r = checker.check_segment(*free, clearance=0.0)
    assert r.verdict == adcc.Verdict.FREE and bool(r) and r.free_prefix == 1.0
    with pytest.raises(adcc.InputError, match="epsilon"):
        checker.check_segment(*seg, epsilon=-1)
    with pytest.raises(adcc.InputError, match="method"):
        checker.check_segment(*seg, method="quick")
    with pytest.raises(TypeError, match="epsilonn"):
        checker.check_segment(*seg, epsilonn=0.1)


def test_out_of_limits_is_an_invalid_result(demo):
    bounded = [i for i, c in enumerate(demo.continuous) if not c]
    q = demo.sample_segments(1, seed=1)[0]
    q[1, bounded[0]] = demo.upper[bounded[0]] + 0.5
    r = adcc.Checker(demo).check_segment(q[0], q[1])
    assert r.verdict == adcc.Verdict.INVALID and r.error == adcc.ErrorCode.INVALID_ARGUMENT
    assert r.message
