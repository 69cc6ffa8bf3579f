"""`manage.py serve` (what `make run` starts): the host and its simulated robot come up together
and go down together, however the command is stopped."""
import os
import signal
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

import pytest
from hostproc import ROOT, free_port

pytestmark = pytest.mark.e2e


def _stat(pid: int) -> list[str] | None:
    """The fields of /proc/PID/stat after the command name (state, ppid, …), or None when gone."""
    try:
        raw = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return None
    return raw.rsplit(")", 1)[1].split()


def _children(pid: int) -> list[int]:
    kids = []
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            st = _stat(int(entry.name))
            if st is not None and st[1] == str(pid):
                kids.append(int(entry.name))
    return kids


def _alive(pid: int) -> bool:
    st = _stat(pid)
    return st is not None and st[0] != "Z"


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGINT])
def test_serve_stops_the_host_and_the_agent_with_it(tmp_path, sig):
    """A SIGTERM (a supervisor, kill) stops both children as Ctrl-C does; it used to leave the
    host on its port and the agent stepping its simulation."""
    port = free_port()
    env = dict(os.environ, HEX_VAR_DIR=str(tmp_path), DJANGO_SETTINGS_MODULE="hexweb.settings",
               HEX_WARM_UP="none", PYTHONUNBUFFERED="1", MUJOCO_GL=os.environ.get("MUJOCO_GL", "egl"))
    log = open(tmp_path / "serve.log", "w")
    kids: list[int] = []
    proc = subprocess.Popen([sys.executable, "manage.py", "serve", "--port", str(port),
                             "--agent-args", "--world flat --camera-hz 0"],
                            cwd=ROOT, env=env, stdout=log, stderr=subprocess.STDOUT)
    try:
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline and len(_children(proc.pid)) < 2:
            assert proc.poll() is None, (tmp_path / "serve.log").read_text()
            time.sleep(0.3)
        kids = _children(proc.pid)
        assert len(kids) == 2, (tmp_path / "serve.log").read_text()
        urllib.request.urlopen(f"http://127.0.0.1:{port}/api/health", timeout=5).read()
        proc.send_signal(sig)
        assert proc.wait(timeout=30) is not None
        deadline = time.monotonic() + 15
        while time.monotonic() < deadline and any(_alive(k) for k in kids):
            time.sleep(0.2)
        assert not any(_alive(k) for k in kids), (tmp_path / "serve.log").read_text()
        assert "stopping" in (tmp_path / "serve.log").read_text()
    finally:
        if proc.poll() is None:
            proc.kill()
        for k in kids:              # whatever outlived it (the failure this test is about)
            if _alive(k):
                os.kill(k, signal.SIGKILL)
