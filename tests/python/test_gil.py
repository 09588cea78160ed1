"""The GIL is released while checking: two Python threads check at once, and the C++ check
intervals (BatchResult.started / finished, on time.monotonic()'s clock) overlap. With the GIL held
the second thread could not even enter its call until the first returned, so the intervals could
not overlap; this asserts the timestamps, not any speed-up."""

import threading
import time

import numpy as np

import adcc


def test_two_threads_check_at_once(demo):
    # Enough segments that one batch takes a good fraction of a second on a loaded machine.
    segs = demo.sample_segments(400, seed=41, reach=1.0)
    checker = adcc.Checker(demo, threads=1, cache=False)
    solo = checker.check_batch(segs[:50])
    assert solo.finished >= solo.started
    assert abs(solo.finished - time.monotonic()) < 60  # the same clock as time.monotonic()
    results = [None, None]
    barrier = threading.Barrier(2)

    def work(i):
        barrier.wait()
        results[i] = checker.check_batch(segs)

    threads = [threading.Thread(target=work, args=(i,)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    a, b = results
    np.testing.assert_array_equal(a.verdicts, b.verdicts)
    assert a.started < b.finished and b.started < a.finished, (a.started, a.finished, b.started, b.finished)

