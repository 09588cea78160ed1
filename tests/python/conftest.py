"""Shared fixtures of the adcc Python tests (run by CTest as Python.*; see python/CMakeLists.txt).

ADCC_CLI and ADCCD name the build's executables (CTest sets them); the tests that need one skip
cleanly without it. Remote tests start their own adccd on loopback with a private DDS domain.
"""

import json
import os
import pathlib
import shutil
import signal
import subprocess
import tempfile
import time

import pytest

import adcc

REPO = pathlib.Path(__file__).resolve().parents[2]
DATA = REPO / "tests" / "data"


def _executable(var, name):
    path = os.environ.get(var) or shutil.which(name)
    return path if path and os.access(path, os.X_OK) else None


@pytest.fixture(scope="session")
def cli():
    path = _executable("ADCC_CLI", "adcc")
    if not path:
        pytest.skip("the adcc CLI is not built (set ADCC_CLI)")
    return path


def run_cli(cli, *args):
    """Runs `adcc ARGS --json` and returns its JSON lines."""
    out = subprocess.run([cli, *args, "--json"], check=True, capture_output=True, text=True, timeout=300).stdout
    return [json.loads(line) for line in out.splitlines() if line.strip()]


@pytest.fixture(scope="session")
def demo():
    return adcc.Scene("builtin:demo")


def private_domain(salt=0):
    """A DDS domain id no other test process uses (as tests/service/daemon_fixture.h does, from a
    range of its own: 100-219 there, 220-231 here)."""
    return 220 + (os.getpid() * 7 + salt) % 12


class Daemon:
    """adccd on loopback with a private domain and shared-memory prefix, stopped at the end."""

    def __init__(self, path, domain, *args):
        self.domain = domain
        self.prefix = "adccpy%d" % os.getpid()
        self.log = tempfile.NamedTemporaryFile(prefix="adccd-py-", suffix=".log", delete=False)
        self.proc = subprocess.Popen([path, "--domain", str(domain), "--shm-prefix", self.prefix, "--lease", "2",
                                      *args], stdout=subprocess.DEVNULL, stderr=self.log)

    def log_text(self):
        return pathlib.Path(self.log.name).read_text(errors="replace")

    def stop(self):
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
            try:
                self.proc.wait(timeout=10)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        for shm in pathlib.Path("/dev/shm").glob(self.prefix + "*"):
            shm.unlink(missing_ok=True)
        pathlib.Path(self.log.name).unlink(missing_ok=True)


@pytest.fixture(scope="module")
def daemon():
    path = _executable("ADCCD", "adccd")
    if not path:
        pytest.skip("adccd is not built (set ADCCD)")
    d = Daemon(path, private_domain(), "--threads", "2")
    deadline = time.monotonic() + 30
    while "server_started" not in d.log_text():
        if d.proc.poll() is not None or time.monotonic() > deadline:
            text = d.log_text()
            d.stop()
            pytest.fail("adccd did not start:\n" + text)
        time.sleep(0.05)
    yield d
    d.stop()


def pytest_sessionfinish(session, exitstatus):
    # A test file that collects nothing (a typo, an import that skips everything) must fail
    # under CTest, not pass as pytest's exit status 5 might be taken to mean.
    if exitstatus == 5:
        session.exitstatus = 1
