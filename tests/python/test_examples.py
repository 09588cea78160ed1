"""The Python examples run: the batch plot writes a PNG, the remote planner certifies a path
through the test's own adccd."""

import os
import pathlib
import subprocess
import sys

from conftest import REPO

EXAMPLES = REPO / "examples" / "python"


def run(args, **kw):
    return subprocess.run([sys.executable, *args], capture_output=True, text=True, timeout=600, env=os.environ, **kw)


def test_batch_plot_writes_a_png(tmp_path):
    out = tmp_path / "verdicts.png"
    p = run([str(EXAMPLES / "batch_plot.py"), str(out)])
    assert p.returncode == 0, p.stdout + p.stderr
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "colliding" in p.stdout


def test_remote_planner_certifies_a_path(daemon):
    p = run([str(EXAMPLES / "remote_planner.py"), "--domain", str(daemon.domain), "--connect-timeout", "30"])
    assert p.returncode == 0, p.stdout + p.stderr
    assert "certified path of" in p.stdout
