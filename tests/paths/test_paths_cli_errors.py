"""Bad command-line input to planning.paths is one clear usage error (exit 2), never a traceback."""
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from planning.paths import load_map, load_scenarios
from planning.paths.errors import MapFormatError
from planning.paths.movingai import check_scenarios

ROOT = Path(__file__).resolve().parents[2]
DATA = Path("/work/shared/data/movingai")
DEN = ["--map", str(DATA / "den312d.map"), "--scen", str(DATA / "den312d.map.scen")]


def run(*args):
    return subprocess.run([sys.executable, "-m", "planning.paths", *args], cwd=ROOT, capture_output=True,
                          text=True, timeout=120)


@pytest.mark.parametrize("args, message", [
    (["route", "--to", "{bad json"], "--to is not valid JSON"),
    (["route", "--to", "会议室", "--from", "{bad"], "--from is not valid JSON"),
    (["route", "--to", "会议室", "--from", "[7, 8]"], "--from must be a JSON object"),
    (["route", "--to", "会议室", "--world", "/nonexist.json"], "--world: /nonexist.json: cannot read"),
    (["solve", *DEN, "--cluster", "0"], "--cluster: must be at least 2"),
    (["solve", *DEN, "--cluster", "x"], "--cluster: 'x' is not an integer"),
    (["solve", *DEN, "--limit", "0"], "--limit: must be at least 1"),
    (["solve", *DEN, "--limit", "-3"], "--limit: must be at least 1"),
])
def test_usage_errors(args, message):
    p = run(*args)
    assert p.returncode == 2 and message in p.stderr
    assert "Traceback" not in p.stderr and p.stdout == ""


def test_scenarios_for_another_map_are_one_size_mismatch_error():
    p = run("solve", "--map", str(DATA / "den312d.map"), "--scen", str(DATA / "8room_000.map.scen"), "--limit", "5")
    assert p.returncode == 2 and p.stdout == ""
    assert "size mismatch" in p.stderr and "8room_000.map (512x512)" in p.stderr and "is 65x81" in p.stderr
    assert p.stderr.count("\n") == 1


def test_check_scenarios():
    den = load_map(DATA / "den312d.map")
    check_scenarios(den, load_scenarios(DATA / "den312d.map.scen"))          # its own: fine
    with pytest.raises(MapFormatError, match="size mismatch"):
        check_scenarios(den, load_scenarios(DATA / "8room_000.map.scen"))
    with pytest.raises(MapFormatError, match="65x80"):
        check_scenarios(np.zeros((80, 65), bool), load_scenarios(DATA / "den312d.map.scen"))
