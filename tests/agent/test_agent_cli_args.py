"""The agent's command line refuses arguments that could never work, at once, with the reason."""
import subprocess
import sys
from pathlib import Path

import pytest

from robotsim.agent import Agent, check_host_url

ROOT = Path(__file__).resolve().parents[2]


@pytest.mark.parametrize("args, reason", [
    (["--host", "notaurl"], "must start with ws:// or wss://"),
    (["--host", "http://127.0.0.1:8000"], "must start with ws:// or wss://"),
    (["--host", "ws://"], "names no host"),
    (["--host", "ws://127.0.0.1:port"], "bad host URL"),
    (["--host", "ws://127.0.0.1:9", "--telemetry-hz", "0"], "telemetry rate must be a number > 0"),
    (["--host", "ws://127.0.0.1:9", "--telemetry-hz", "nan"], "telemetry rate must be a number > 0"),
    (["--host", "ws://127.0.0.1:9", "--camera-hz", "-1"], "camera rate"),
    (["--host", "ws://127.0.0.1:9", "--watchdog", "0"], "watchdog"),
    (["--host", "ws://127.0.0.1:9", "--world", "bogus"], "unknown world 'bogus'"),
    (["--host", "ws://127.0.0.1:9", "--world", "floor99"], "no floor 99"),
    (["--host", "ws://127.0.0.1:9", "--log-level", "LOUD"], "unknown log level"),
    (["--host", "ws://127.0.0.1:9", "--debris", "10"], "debris is X,Y[,W,D[,FLOOR]]"),
    (["--host", "ws://127.0.0.1:9", "--debris", "10,8,1"], "debris is X,Y[,W,D[,FLOOR]]"),
    (["--host", "ws://127.0.0.1:9", "--debris", "10,8,nan,1"], "debris is X,Y[,W,D[,FLOOR]]"),
    (["--host", "ws://127.0.0.1:9", "--debris", "10,8,0,1"], "must be > 0"),
    # a token that starts with "-" still parses in the --token=VALUE form (and gets as far as the world check)
    (["--token=-Xy_z", "--host", "ws://127.0.0.1:9", "--world", "bogus"], "unknown world 'bogus'"),
])
def test_bad_arguments_exit_2_with_the_reason(args, reason):
    out = subprocess.run([sys.executable, "-m", "robotsim.agent", "--robot", "r", "--token", "t", "--no-render", *args],
                         cwd=ROOT, capture_output=True, text=True, timeout=30)
    assert out.returncode == 2
    assert reason in out.stderr and "Traceback" not in out.stderr


def test_host_urls():
    assert check_host_url("ws://127.0.0.1:8000/") == "ws://127.0.0.1:8000"
    assert check_host_url("wss://robots.example.org") == "wss://robots.example.org"
    with pytest.raises(ValueError, match="ws://"):
        check_host_url("127.0.0.1:8000")


def test_agent_refuses_a_zero_telemetry_rate():
    with pytest.raises(ValueError, match="telemetry rate"):
        Agent("ws://127.0.0.1:9", "r", "t", robot=None, telemetry_hz=0)
    with pytest.raises(ValueError, match="must start with ws://"):
        Agent("notaurl", "r", "t", robot=None)


def test_ticks_keep_their_schedule_when_each_tick_takes_time():
    """Telemetry's 10 Hz is a schedule, not a sleep after the work: ticks whose work takes 80 %
    of the period still come once a period (a sleep after the work would give 0.55 of them)."""
    import asyncio

    from robotsim.agent import ticks

    async def go():
        loop = asyncio.get_running_loop()
        t0, n = loop.time(), 0
        async for _ in ticks(0.05):
            await asyncio.sleep(0.04)
            n += 1
            if n == 20:
                return loop.time() - t0

    took = asyncio.run(go())
    assert took < 20 * 0.05 * 1.25, took      # ~1.0 s on schedule; 1.8 s if the work added up
