"""The robot never falls: margin, height and tilt watched from another thread through whole sequences."""
import threading
import time

import pytest

from robotsim import Robot


class Watcher:
    """Polls telemetry while actions run and keeps the worst stability it saw."""

    def __init__(self, robot):
        self.robot, self.samples = robot, []
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._loop, daemon=True)

    def _loop(self):
        while not self._stop.is_set():
            self.samples.append(self.robot.telemetry())
            time.sleep(0.002)

    def __enter__(self):
        self._thread.start()
        return self

    def __exit__(self, *exc):
        self._stop.set()
        self._thread.join()

    def assert_never_fell(self):
        assert len(self.samples) > 20
        assert min(s["pose"]["z"] for s in self.samples) > 0.07
        assert max(s["stability"]["tilt_deg"] for s in self.samples) < 8
        # Statically stable at every sample where at least three feet stand.
        assert all(s["stability"]["stable"] for s in self.samples)


def test_gait_changes_while_travelling_stay_stable():
    robot = Robot("flat", render=False, realtime_factor=0)
    with Watcher(robot) as w:
        for gait, speed in (("3+3", 150), ("2+4", 60), ("1+5", 30), ("3+3", 60)):
            res = robot.execute({"id": gait, "type": "walk", "distance_m": 0.25, "speed_mm_s": speed, "gait": gait})
            assert res["status"] == "done" and res["gait"] == gait
        res = robot.execute({"id": "t", "type": "turn", "angle_deg": -60, "gait": "2+4"})
        assert res["status"] == "done"
    w.assert_never_fell()
    gaits_seen = {s["gait"] for s in w.samples}
    assert gaits_seen >= {"3+3", "2+4", "1+5"}


def test_lifting_limbs_and_crawling_stay_stable():
    robot = Robot("flat", render=False, realtime_factor=0)
    with Watcher(robot) as w:
        robot.execute({"id": "g", "type": "set_gait", "gait": "1+5"})
        for limb in ("left_limb", "right_limb"):
            assert robot.execute({"id": limb, "type": "limb_lift", "limb": limb})["status"] == "done"
        assert robot.execute({"id": "w", "type": "walk", "distance_m": 0.1})["status"] == "done"
        assert robot.execute({"id": "t", "type": "turn", "angle_deg": 15})["status"] == "done"
        for limb in ("left_limb", "right_limb"):
            assert robot.execute({"id": limb, "type": "limb_lower", "limb": limb})["status"] == "done"
    w.assert_never_fell()
    assert min(s["stability"]["margin_m"] for s in w.samples) > 0.0


def test_stop_during_a_limb_lift_leaves_a_stable_robot_that_carries_on():
    robot = Robot("flat", render=False, realtime_factor=0)
    robot.execute({"id": "g", "type": "set_gait", "gait": "1+5"})
    cancel = threading.Event()

    def progress(f, info):
        if f > 0.2:
            cancel.set()

    with Watcher(robot) as w:
        res = robot.execute({"id": "l", "type": "limb_lift", "limb": "left_limb"}, progress=progress, cancel=cancel)
        assert res["status"] == "stopped"
        res = robot.execute({"id": "l2", "type": "limb_lift", "limb": "left_limb"})
        assert res["status"] == "done" and robot.telemetry()["limbs"]["left_limb"] == "lifted"
        assert robot.execute({"id": "w", "type": "walk", "distance_m": 0.2})["status"] == "done"
    w.assert_never_fell()
