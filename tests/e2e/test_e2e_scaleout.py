"""Scale-out with the same code: PostgreSQL (DATABASE_URL) and Redis (REDIS_URL), two host workers.

The robot connects to one worker and the command is posted to the other: the
plan reaches the robot only through the Redis channel layer, and the record
lives in PostgreSQL. Both servers run on loopback, started here.
"""
import os
import pwd
import shutil
import subprocess
import tempfile
import time
from pathlib import Path

import pytest

pytestmark = pytest.mark.e2e

PG_BIN = sorted(Path("/usr/lib/postgresql").glob("*/bin"))


def _wait_port(port, timeout=30):
    import socket

    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        with socket.socket() as s:
            if s.connect_ex(("127.0.0.1", port)) == 0:
                return
        time.sleep(0.2)
    raise RuntimeError(f"nothing listens on {port}")


@pytest.fixture(scope="module")
def services():
    from hostproc import free_port

    assert shutil.which("redis-server"), "redis-server is missing (.ci/run installs it)"
    assert PG_BIN, "PostgreSQL is missing (.ci/run installs it)"
    bin_dir = PG_BIN[-1]
    procs = []
    redis_port, pg_port = free_port(), free_port()
    procs.append(subprocess.Popen(["redis-server", "--port", str(redis_port), "--bind", "127.0.0.1",
                                   "--save", "", "--appendonly", "no"], stdout=subprocess.DEVNULL))
    # PostgreSQL refuses to run as root: its own user owns a throwaway cluster.
    data = Path(tempfile.mkdtemp(prefix="hexpg-"))
    user = "postgres" if os.geteuid() == 0 else pwd.getpwuid(os.geteuid()).pw_name
    as_user = ["runuser", "-u", user, "--"] if os.geteuid() == 0 else []
    if os.geteuid() == 0:
        shutil.chown(data, user)
    subprocess.run(as_user + [str(bin_dir / "initdb"), "-D", str(data / "db"), "-A", "trust", "-U", "hex"],
                   check=True, capture_output=True)
    procs.append(subprocess.Popen(as_user + [str(bin_dir / "postgres"), "-D", str(data / "db"), "-p",
                                             str(pg_port), "-h", "127.0.0.1", "-k", str(data)],
                                  stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
    _wait_port(redis_port)
    _wait_port(pg_port)
    deadline = time.monotonic() + 30
    while subprocess.run(as_user + [str(bin_dir / "createdb"), "-h", "127.0.0.1", "-p", str(pg_port),
                                    "-U", "hex", "hexcommand"], capture_output=True).returncode != 0:
        assert time.monotonic() < deadline, "could not create the database"
        time.sleep(0.5)
    yield {"DATABASE_URL": f"postgres://hex@127.0.0.1:{pg_port}/hexcommand",
           "REDIS_URL": f"redis://127.0.0.1:{redis_port}/0"}
    for p in procs:
        p.terminate()
    for p in procs:
        p.wait(timeout=20)
    shutil.rmtree(data, ignore_errors=True)


def test_two_workers_share_postgres_and_redis(services, tmp_path):
    from hostproc import Host, free_port

    host = Host(var=tmp_path, port=free_port(), env=dict(os.environ, **services))
    host.start()
    try:
        second = free_port()
        host.serve(second)
        host.start_agent("sim-1", "--camera-hz", "0", "--no-render", "--world", "flat")  # → first worker
        status, rec = host.request("POST", "/api/commands", {"text": "左转30度", "robot": "sim-1"},
                                   port=second)
        assert status == 201, rec
        final = host.wait_status(rec["id"], timeout=120)
        assert final["status"] == "done", final
        # The second worker sees the robot's link state and telemetry too (shared cache).
        status, tel = host.request("GET", "/api/robots/sim-1", port=second)
        assert status == 200 and tel["connected"] and "pose" in tel
        # And the record is in PostgreSQL, not in a local file.
        assert not list(tmp_path.glob("*.sqlite3"))
    finally:
        host.stop()
