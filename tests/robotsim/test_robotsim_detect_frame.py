"""Observe reports only what is in the image: pixels and boxes lie inside the frame."""
import math

import mujoco
import pytest

from robotsim import Robot
from robotsim.camera import HEIGHT, WIDTH, detect_objects
from robotsim.model import SceneObject, WorldScene

# Bearings (deg, + left) of 0.1 m cubes 1.5 m ahead of the head camera: inside the 37.6° half
# field of view, just past its edge (part of the cube still in view), and well outside it.
BEARINGS = {"in": 30.0, "edge_left": 38.5, "edge_right": -38.5, "out": 60.0}


@pytest.fixture(scope="module")
def robot():
    probe = Robot("flat", render=False, realtime_factor=0)
    cid = mujoco.mj_name2id(probe.model, mujoco.mjtObj.mjOBJ_CAMERA, "head")
    cx, cy, cz = (float(c) for c in probe.data.cam_xpos[cid])
    objects = [SceneObject(name, cx + 1.5, cy + 1.5 * math.tan(math.radians(b)), 0.1, 0.1, 0.1, z=cz - 0.1)
               for name, b in BEARINGS.items()]
    return Robot(WorldScene(name="fov", objects=objects), render=False, realtime_factor=0)


def test_detections_lie_inside_the_image(robot):
    with robot._lock:
        dets = {d["object"]: d for d in detect_objects(robot.model, robot.data, robot.world, "head")}
    assert set(dets) == {"in", "edge_left", "edge_right"}       # nothing of "out" is in the frame
    for d in dets.values():
        u, v = d["pixel"]
        u0, v0, u1, v1 = d["bbox"]
        assert 0 <= u0 <= u <= u1 <= WIDTH - 1 and 0 <= v0 <= v <= v1 <= HEIGHT - 1
    # Half out of the frame: the pixel is the nearest visible point, on the image edge.
    assert dets["edge_left"]["pixel"][0] == 0.0 and dets["edge_left"]["bbox"][2] > 0
    assert dets["edge_right"]["pixel"][0] == WIDTH - 1 and dets["edge_right"]["bbox"][0] < WIDTH - 1
    # Fully in view: the pixel is the centre's projection, left of the middle for a + bearing.
    assert 0 < dets["in"]["pixel"][0] < (WIDTH - 1) / 2
    assert dets["in"]["bearing_deg"] == pytest.approx(30.0, abs=1.0)


def test_observe_action_reports_the_clipped_detections(robot):
    res = robot.execute({"id": "o", "type": "observe", "object": "edge_left"})
    assert res["status"] == "done" and res["matches"][0]["pixel"][0] == 0.0
    assert all(0 <= d["pixel"][0] <= WIDTH - 1 for d in res["detections"])
