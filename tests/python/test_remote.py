"""adcc.Client against an adccd the test starts on loopback (private DDS domain): remote answers
equal local ones; streamed per-path callbacks from the client's C++ thread; cancel; the error
types of a lost server, busy and bad input."""

import threading
import time

import numpy as np
import pytest

import adcc
from conftest import DATA, Daemon, _executable, private_domain


def translation(x, y, z):
    T = np.eye(4)
    T[:3, 3] = [x, y, z]
    return T


@pytest.fixture(scope="module")
def client(daemon):
    with adcc.Client(domain=daemon.domain, lease=2, connect_timeout=30) as c:
        yield c


@pytest.fixture(scope="module")
def remote(client, demo):
    return client.upload_scene(demo)


def test_upload_is_the_same_blob(client, remote, demo):
    assert remote.id == demo.id  # SHA-256 of the compiled blob: byte for byte the local scene
    assert remote.joint_names == demo.joint_names and remote.object_names == demo.object_names
    assert remote.dof == demo.dof
    deadline = time.monotonic() + 20  # the server's status names the scene at its next publication
    while demo.id not in sum((s.scenes for s in client.servers()), []) and time.monotonic() < deadline:
        time.sleep(0.1)
    servers = client.servers()
    assert len(servers) == 1 and servers[0].alive and demo.id in servers[0].scenes
    assert client.upload_scene("builtin:demo").id == demo.id


def test_remote_equals_local(client, remote, demo):
    segs = np.concatenate([demo.sample_segments(30, seed=51), demo.sample_segments(10, seed=52, kind="colliding")])
    local = adcc.Checker(demo, cache=False).check_batch(segs, free_prefix=True)
    far = client.check(remote, segs, free_prefix=True)
    assert far.server_id and far.request_id > 0 and len(far) == len(segs)
    np.testing.assert_array_equal(far.verdicts, local.verdicts)
    np.testing.assert_array_equal(far.witness_t, local.witness_t)
    np.testing.assert_array_equal(far.free_prefix, local.free_prefix)
    for a, b in zip(far, local):
        assert type(a) is type(b)
        if b.witness:
            assert (a.witness.a_name, a.witness.b_name) == (b.witness.a_name, b.witness.b_name)
            np.testing.assert_array_equal(a.witness.q, b.witness.q)
    paths = np.stack([np.stack([s[0], s[1], s[0]]) for s in segs[:8]])
    np.testing.assert_array_equal(client.check(remote, paths).verdicts,
                                  adcc.Checker(demo).check_batch(paths).verdicts)


def test_async_streams_each_path_from_a_cpp_thread(client, remote, demo):
    segs = demo.sample_segments(25, seed=53)
    seen, threads = {}, set()
    lock = threading.Lock()

    def on_path(i, result):
        with lock:
            seen[i] = result.verdict
            threads.add(threading.get_ident())

    pending = client.check_async(remote, segs, on_path=on_path)
    assert pending.request_id > 0
    batch = pending.result(timeout=120)
    assert pending.done()
    deadline = time.monotonic() + 10  # the last callbacks may still be on their way
    while len(seen) < len(segs) and time.monotonic() < deadline:
        time.sleep(0.01)
    assert sorted(seen) == list(range(len(segs)))
    assert [seen[i] for i in range(len(segs))] == [r.verdict for r in batch]
    assert threading.get_ident() not in threads  # called on the client's thread, holding the GIL


def test_callback_exceptions_do_not_crash(client, remote, demo):
    def bad(i, result):
        raise RuntimeError("from a callback")

    batch = client.check_async(remote, demo.sample_segments(3, seed=54), on_path=bad).result(timeout=120)
    assert len(batch) == 3


def test_cancel(client, remote, demo):
    segs = demo.sample_segments(300, seed=55, reach=1.0)
    pending = client.check_async(remote, segs, epsilon=0)
    pending.cancel()
    batch = pending.result(timeout=120)
    assert len(batch) == len(segs)
    for r in batch:  # every path is answered: decided before the cancel, or CANCELLED
        assert r.verdict != adcc.Verdict.UNDECIDED or r.error == adcc.ErrorCode.CANCELLED
    client.cancel(pending.request_id)  # a finished request: nothing happens


def test_bad_input_before_sending(client, remote, demo):
    with pytest.raises(adcc.ConfigurationError, match="dof"):
        client.check(remote, np.zeros((3, 2, demo.dof + 1)))
    segs = demo.sample_segments(2, seed=56)
    segs[1, 0, 0] = np.nan
    with pytest.raises(adcc.ConfigurationError, match="index 1, waypoint 0, joint 0"):
        client.check(remote, segs)
    with pytest.raises(TypeError):
        client.check(remote, segs[:1], on_path=1)
    with pytest.raises(adcc.InputError, match="deadline"):
        client.check(remote, segs[:1], deadline=-1)


def test_deadline_leaves_paths_undecided(client, remote, demo):
    segs = demo.sample_segments(200, seed=57, reach=1.0)
    batch = client.check(remote, segs, deadline=0.001, epsilon=0, use_cache=False)
    for r in batch:
        assert r.verdict != adcc.Verdict.UNDECIDED or r.error in (adcc.ErrorCode.DEADLINE_EXCEEDED,
                                                                   adcc.ErrorCode.CANCELLED)


def test_no_server_is_unavailable():
    with pytest.raises(adcc.UnavailableError) as e:
        adcc.Client(domain=private_domain(5), connect_timeout=0.3)
    assert isinstance(e.value, adcc.ServiceError) and e.value.code == adcc.ErrorCode.UNAVAILABLE


def start_daemon(salt, *args):
    path = _executable("ADCCD", "adccd")
    if not path:
        pytest.skip("adccd is not built")
    return Daemon(path, private_domain(salt), "--threads", "1", *args)


def test_busy(demo):
    d = start_daemon(7, "--max-queued-paths", "4")
    try:
        with adcc.Client(domain=d.domain, lease=2, connect_timeout=30) as c:
            remote = c.upload_scene(demo)
            with pytest.raises(adcc.BusyError) as e:
                c.check(remote, demo.sample_segments(10, seed=58))
            assert e.value.retry_after > 0 and e.value.code == adcc.ErrorCode.BUSY
            assert isinstance(e.value, adcc.ServiceError) and not isinstance(e.value, ValueError)
            assert e.value.result is not None and len(e.value.result) == 10
            assert c.check(remote, demo.sample_segments(2, seed=58)).counts()["invalid"] == 0
    finally:
        d.stop()


def test_lost_server(demo):
    d = start_daemon(9)
    try:
        with adcc.Client(domain=d.domain, lease=2, connect_timeout=30, grace=1) as c:
            remote = c.upload_scene(demo)
            # The server goes away mid-request: with no other server the call ends at its deadline.
            pending = c.check_async(remote, demo.sample_segments(200, seed=59, reach=1.0), epsilon=0, deadline=3)
            with pytest.raises(TimeoutError):
                pending.result(timeout=0.01)  # Python's own TimeoutError: the wait ended, not the request
            d.proc.kill()
            d.proc.wait()
            with pytest.raises((adcc.UnavailableError, adcc.DeadlineExceededError)) as lost:
                pending.result(timeout=120)
            assert lost.value.result is not None and len(lost.value.result) == 200
            with pytest.raises((adcc.UnavailableError, adcc.DeadlineExceededError)):
                c.check(remote, demo.sample_segments(1, seed=60), deadline=1)
    finally:
        d.stop()


def test_remote_plan_equals_local(client, remote, demo):
    seg = demo.sample_segments(1, seed=8, kind="colliding")[0]
    far = client.plan(remote, seg[0], seg[1], seed=3, time_limit=120)
    near = adcc.plan(demo, seg[0], seg[1], seed=3, time_limit=120)
    assert far.solved and far.certified, far.message
    assert adcc.Checker(demo).check_path(far.path).verdict == adcc.Verdict.FREE
    if near.solved:  # the same answers to the same candidates: the same roadmap and path
        np.testing.assert_array_equal(far.path, near.path)


def test_upload_world_puts_an_edited_world_into_an_uploaded_robot(client):
    # The robot without a world, here and on the server: the same blob.
    urdf, srdf = str(DATA / "urdf" / "arm3r.urdf"), str(DATA / "urdf" / "arm3r.srdf")
    robot = client.upload_scene(urdf, srdf=srdf)
    cell = adcc.EditableScene(urdf, srdf=srdf)
    cell.add_box("pillar", [0.2, 0.2, 1.0], translation(1.2, 0.9, 0))
    remote = client.upload_world(robot, cell)
    local = cell.scene()
    assert remote.id == local.id and remote.object_names == local.object_names
    segs = local.sample_segments(12, seed=61)
    np.testing.assert_array_equal(client.check(remote, segs).verdicts,
                                  adcc.Checker(local, cache=False).check_batch(segs).verdicts)
    # A world for a scene that has one already is refused, naming why.
    with pytest.raises(adcc.InvalidRequestError, match="fixed obstacles|obstacle"):
        client.upload_world(remote, cell)
