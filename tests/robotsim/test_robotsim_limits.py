"""Out-of-range actions are refused before anything moves; walk/turn/path results are measured."""
import json
import math
import subprocess
import sys
from pathlib import Path

import pytest

from robotsim import ActionRefused, Robot

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def robot():
    return Robot("flat", render=False, realtime_factor=0)


@pytest.mark.parametrize("action, reason", [
    ({"type": "walk", "distance_m": 1e9, "speed_mm_s": 60, "gait": "3+3"}, "exceeds 1000 m"),
    ({"type": "walk", "distance_m": 1000.5}, "exceeds 1000 m"),
    ({"type": "walk", "distance_m": -1}, "≥ 0"),
    ({"type": "walk", "distance_m": float("nan")}, "must be a number"),
    ({"type": "walk", "distance_m": float("inf")}, "must be a number"),
    ({"type": "walk", "distance_m": "3"}, "must be a number"),
    ({"type": "walk", "distance_m": True}, "must be a number"),
    ({"type": "walk", "distance_m": 1, "speed_mm_s": 0}, "never arrives"),
    ({"type": "walk", "distance_m": 1, "speed_mm_s": 201}, "outside 0–200"),
    ({"type": "walk", "distance_m": 1, "speed_mm_s": -5}, "outside 0–200"),
    ({"type": "walk", "distance_m": 1, "heading_deg": 1e7}, "heading"),
    ({"type": "turn", "angle_deg": 1e6}, "exceeds ±3600°"),
    ({"type": "turn", "angle_deg": -3600.1}, "exceeds ±3600°"),
    ({"type": "turn", "angle_deg": float("nan")}, "must be a number"),
    ({"type": "set_speed", "speed_mm_s": 1e6}, "outside 0–200"),
    ({"type": "follow_path", "waypoints": [[float("nan"), 0.0]]}, "not a finite number"),
    ({"type": "follow_path", "waypoints": [[1.0, float("inf")]]}, "not a finite number"),
    ({"type": "follow_path", "waypoints": [["1", 0.0]]}, "not a finite number"),
    ({"type": "follow_path", "waypoints": [{"x": 1.0, "y": 0.0, "floor": 2.5}]}, "not an integer"),
    ({"type": "follow_path", "waypoints": [[20000.0, 0.0]]}, "beyond ±10000 m"),
    ({"type": "follow_path", "waypoints": [[9000.0, 0.0], [-9000.0, 0.0]]}, "km long"),
    ({"type": "follow_path", "waypoints": "0,0"}, "must be a list"),
    ({"type": "follow_path", "waypoints": [[1.0, 0.0]], "speed_mm_s": 0}, "never arrives"),
    ({"type": "limb_reach", "limb": "left_limb", "x": float("nan"), "y": 0.0, "z": 0.0}, "must be a number"),
    ({"type": "limb_reach", "limb": "left_limb", "x": 0.3, "y": 1e9, "z": 0.0}, "cannot reach"),
])
def test_out_of_range_actions_are_refused_up_front(robot, action, reason):
    before = robot.telemetry()
    with pytest.raises(ActionRefused, match=reason) as exc:
        robot.execute(dict(action, id="x"))
    assert exc.value.reason
    after = robot.telemetry()
    assert after["t"] == before["t"] and after["pose"] == before["pose"]    # nothing moved


def test_limits_are_inclusive(robot):
    # The bounds themselves pass validation (a zero-length walk and a zero turn then run at once).
    assert robot.execute({"id": "w0", "type": "walk", "distance_m": 0.0})["status"] == "done"
    assert robot.execute({"id": "t0", "type": "turn", "angle_deg": 0.0})["status"] == "done"


def test_walk_reports_measured_and_commanded_speed_and_duration(robot):
    # speed_mm_s is measured from the pose while cruising; the commanded speed is reported beside it.
    res = robot.execute({"id": "w", "type": "walk", "distance_m": 0.8, "speed_mm_s": 100, "gait": "3+3"})
    assert res["status"] == "done"
    assert res["commanded_speed_mm_s"] == 100.0
    assert res["speed_mm_s"] == pytest.approx(100, rel=0.10)
    # Accelerating and stopping take time: the walk lasts longer than distance / speed.
    assert 0.8 / 0.1 < res["duration_s"] < 0.8 / 0.1 + 10
    res = robot.execute({"id": "t", "type": "turn", "angle_deg": 30})
    assert res["status"] == "done" and res["duration_s"] > 30 / math.degrees(0.45)
    x, y = robot.telemetry()["pose"]["x"], robot.telemetry()["pose"]["y"]
    res = robot.execute({"id": "p", "type": "follow_path", "waypoints": [[x + 0.5, y]], "speed_mm_s": 60})
    assert res["status"] == "done" and res["commanded_speed_mm_s"] == 60.0
    assert 30 < res["speed_mm_s"] <= 66 and res["duration_s"] > res["distance_m"] / 0.066


def cli(module, *args, stdin=""):
    return subprocess.run([sys.executable, "-m", module, *args], cwd=ROOT, input=stdin, capture_output=True,
                          text=True, timeout=120)


def test_executor_cli_bad_input_is_a_usage_error():
    out = cli("robotsim.executor", "--world", "flat", stdin='{"type": "wait", "duration_s": 0}\n{bad json\n')
    assert out.returncode == 2 and "action 2 is not JSON" in out.stderr and "Traceback" not in out.stderr
    assert out.stdout == ""                                 # nothing ran: the input is checked first
    out = cli("robotsim.executor", "--world", "bogus", '{"type": "wait", "duration_s": 0}')
    assert out.returncode == 2 and "unknown world 'bogus'" in out.stderr and "Traceback" not in out.stderr
    out = cli("robotsim.executor", "--world", "flat", '{"type":"walk","distance_m":1e9,"speed_mm_s":60,"gait":"3+3"}')
    assert out.returncode == 1
    assert "exceeds 1000 m" in json.loads(out.stdout.splitlines()[0])["reason"]


def test_model_cli_unknown_world_is_a_usage_error():
    out = cli("robotsim.model", "--check", "--world", "bogus")
    assert out.returncode == 2 and "unknown world 'bogus'" in out.stderr and "Traceback" not in out.stderr
