"""Achieved speed per gait, the head camera, and a robot that runs on when rendering cannot."""
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from robotsim import Robot

ROOT = Path(__file__).resolve().parents[2]


@pytest.mark.parametrize("gait", ["3+3", "2+4", "1+5"])
@pytest.mark.parametrize("speed", [30, 60, 150])
def test_achieved_speed_within_ten_percent(gait, speed):
    robot = Robot("flat", render=False, realtime_factor=0)
    samples = []
    dist = 0.6
    res = robot.execute({"id": "w", "type": "walk", "distance_m": dist, "speed_mm_s": speed, "gait": gait},
                        progress=lambda f, info: samples.append((robot.data.time, info.get("distance_m", 0.0))))
    assert res["status"] == "done"
    cruise = [(t, s) for t, s in samples if 0.25 * dist <= s <= 0.8 * dist]
    achieved = (cruise[-1][1] - cruise[0][1]) / (cruise[-1][0] - cruise[0][0]) * 1000
    assert abs(achieved / speed - 1) < 0.10
    tel = robot.telemetry()
    assert tel["stability"]["stable"] and tel["stability"]["tilt_deg"] < 10


def test_camera_renders_rgb_and_depth_into_the_telemetry():
    robot = Robot("flat", render=True, realtime_factor=0)
    try:
        if not robot.camera.wait_frame(20.0):
            pytest.skip(f"no offscreen OpenGL here: {robot.camera.error}")
        jpeg = robot.camera_jpeg()
        assert jpeg[:2] == b"\xff\xd8" and len(jpeg) > 1000
        depth = robot.depth()
        assert depth.shape == (240, 320) and np.isfinite(depth).all()
        # The 箱子 straight ahead at about 1.9 m fills the middle of the depth image.
        assert 1.5 < float(np.median(depth[100:140, 150:170])) < 2.1
        frame = robot.camera_frame()
        k = frame["intrinsics"]
        assert k["width"] == 320 and k["fy"] == pytest.approx(120 / np.tan(np.radians(30)))
        # The camera looks along +x of the map from the head, 0.1 - 0.2 m above the floor.
        assert -frame["rotation"][:, 2] == pytest.approx([1, 0, 0], abs=0.05)
        assert 0.1 < frame["position"][2] < 0.25
        first = robot.camera.frames
        robot.execute({"id": "w", "type": "wait", "duration_s": 0.1})
        robot.camera._closed.wait(0.5)
        assert robot.camera.frames > first
    finally:
        robot.close()


def test_robot_runs_without_a_rendering_backend():
    code = ("import logging; logging.basicConfig(level=logging.WARNING)\n"
            "from robotsim import Robot\n"
            "r = Robot('flat', render=True, realtime_factor=0)\n"
            "r.camera.wait_frame(10)\n"
            "res = r.execute({'id': 'w', 'type': 'walk', 'distance_m': 0.2})\n"
            "print(res['status'], r.camera_jpeg(), r.depth(), bool(r.camera.error))\n")
    # A windowed backend with no display fails when the renderer starts, as on a bare server.
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY", "PYOPENGL_PLATFORM")}
    env.update(MUJOCO_GL="glfw", PYTHONPATH=str(ROOT))
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, env=env, capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout.split() == ["done", "None", "None", "True"]
    assert "camera off" in out.stderr
