"""Walking, turning and stopping by physics: the feet push the body, nothing is teleported."""
import math
import threading
import time

import pytest

from robotsim import ActionRefused, Robot


@pytest.fixture(scope="module")
def robot():
    # The default world: floor 3 of the 新主楼, starting in the corridor.
    return Robot(render=False, realtime_factor=0)


def test_walk_one_metre_forward_at_default_speed(robot):
    start = robot.telemetry()["pose"]
    seen = []
    res = robot.execute({"id": "w1", "type": "walk", "heading_deg": 0, "distance_m": 1.0, "gait": "3+3"},
                        progress=lambda f, info: seen.append(f))
    end = robot.telemetry()["pose"]
    assert res["status"] == "done"
    moved = math.hypot(end["x"] - start["x"], end["y"] - start["y"])
    assert abs(moved - 1.0) <= 0.15
    assert abs(res["distance_m"] - moved) < 0.01
    assert seen and seen[-1] == 1.0 and all(0.0 <= f <= 1.0 for f in seen)
    tel = robot.telemetry()
    assert tel["stability"]["stable"] and tel["stability"]["tilt_deg"] < 10
    assert 0.08 < tel["pose"]["z"] < 0.16
    assert tel["speed_mm_s"] == 60


def test_turn_ninety_left(robot):
    yaw0 = robot.telemetry()["pose"]["yaw"]
    res = robot.execute({"id": "t1", "type": "turn", "angle_deg": 90, "gait": "3+3"})
    yaw1 = robot.telemetry()["pose"]["yaw"]
    turned = (yaw1 - yaw0 + 180) % 360 - 180
    assert res["status"] == "done"
    assert abs(turned - 90) <= 10
    assert abs(res["angle_deg"] - turned) < 1.0


def test_turn_right_then_walk_sideways(robot):
    res = robot.execute({"id": "t2", "type": "turn", "angle_deg": -45, "gait": "2+4"})
    assert res["status"] == "done" and abs(res["angle_deg"] + 45) < 5
    p0 = robot.telemetry()["pose"]
    res = robot.execute({"id": "w2", "type": "walk", "heading_deg": 90, "distance_m": 0.3, "gait": "2+4"})
    p1 = robot.telemetry()["pose"]
    assert res["status"] == "done"
    # Heading 90 is to the robot's left: bearing yaw + 90 in the map.
    b = math.radians(p0["yaw"] + 90)
    along = (p1["x"] - p0["x"]) * math.cos(b) + (p1["y"] - p0["y"]) * math.sin(b)
    assert abs(along - 0.3) < 0.05


def test_stop_from_another_thread_brings_a_quick_stand():
    robot = Robot("flat", render=False, realtime_factor=4.0)
    out = {}

    def go():
        out["res"] = robot.execute({"id": "w3", "type": "walk", "distance_m": 5.0, "speed_mm_s": 150})

    th = threading.Thread(target=go)
    th.start()
    time.sleep(0.6)
    assert robot.telemetry()["busy"]
    t_stop = time.perf_counter()
    robot.stop()
    th.join(timeout=5.0)
    assert not th.is_alive()
    assert time.perf_counter() - t_stop < 2.0
    res = out["res"]
    assert res["status"] == "stopped"
    tel = robot.telemetry()
    assert not tel["busy"] and tel["stability"]["stable"]
    # The next action runs normally after a stop.
    assert robot.execute({"id": "w4", "type": "walk", "distance_m": 0.1})["status"] == "done"


def test_cancel_event_stops_and_refusals_carry_reasons():
    robot = Robot("flat", render=False, realtime_factor=0)
    cancel = threading.Event()
    calls = []

    def progress(f, info):
        calls.append(f)
        if f > 0.1:
            cancel.set()

    res = robot.execute({"id": "w5", "type": "walk", "distance_m": 2.0}, progress=progress, cancel=cancel)
    assert res["status"] == "stopped" and res["pose"]["x"] < 1.0
    with pytest.raises(ActionRefused) as e:
        robot.execute({"id": "x", "type": "fly"})
    assert "unknown action" in e.value.reason
    with pytest.raises(ActionRefused) as e:
        robot.execute({"id": "x", "type": "walk", "distance_m": 1.0, "speed_mm_s": 250})
    assert "over limits" in e.value.reason
    with pytest.raises(ActionRefused) as e:
        robot.execute({"id": "x", "type": "walk", "distance_m": "far"})
    assert "bad params" in e.value.reason or "must be a number" in e.value.reason
    with pytest.raises(ActionRefused):
        robot.execute({"id": "x", "type": "walk", "distance_m": 1.0, "gait": "4+2"})


def test_telemetry_is_safe_while_walking_in_a_worker_thread():
    robot = Robot("flat", render=False, realtime_factor=0)
    done = threading.Event()
    snaps = []

    def go():
        robot.execute({"id": "w6", "type": "walk", "distance_m": 0.5, "speed_mm_s": 150})
        done.set()

    th = threading.Thread(target=go)
    th.start()
    while not done.is_set():
        snaps.append(robot.telemetry())
        time.sleep(0.005)
    th.join()
    assert len(snaps) > 3
    ts = [s["t"] for s in snaps]
    assert ts == sorted(ts)
    s = snaps[-1]
    assert set(s) >= {"t", "pose", "gait", "speed_mm_s", "joints", "limbs", "tools", "holding", "body",
                      "stability", "busy"}
    assert set(s["joints"]) >= {"leg1_yaw", "leg6_knee", "leg1_wrist", "clamp", "speculum"}
    assert s["limbs"] == {"left_limb": "down", "right_limb": "down"}
