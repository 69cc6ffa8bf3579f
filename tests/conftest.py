"""Shared test set-up: one thread per numeric library (two cores), and the real host as a fixture."""
import os
import sys
from pathlib import Path

import pytest

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("MKL_NUM_THREADS", "1")
os.environ.setdefault("MUJOCO_GL", "egl")
os.environ.setdefault("DJANGO_SETTINGS_MODULE", "hexweb.settings")

sys.path.insert(0, str(Path(__file__).resolve().parent / "e2e"))


@pytest.fixture(scope="session")
def host(tmp_path_factory):
    """A real HexCommand host (uvicorn, SQLite in a temp folder) on a free loopback port."""
    from hostproc import Host, free_port

    h = Host(var=tmp_path_factory.mktemp("hexvar"), port=free_port(), env=dict(os.environ))
    h.start()
    yield h
    h.stop()


@pytest.fixture(scope="session")
def robot(host):
    """The real robot agent process (MuJoCo simulation, as fast as the CPU allows) connected as sim-1.

    On the flat world, so that the motions the tests measure meet no wall wherever earlier tests left
    the robot; the default indoor world has its own test.
    """
    host.start_agent("sim-1", "--camera-hz", "2", "--world", "flat")
    yield host
    host.stop_agents()
