"""The MJCF model from named dimensions, its command line, and the scene built from the map data."""
import subprocess
import sys
from pathlib import Path

import mujoco
import pytest

from robotsim import model, world
from robotsim.model import HexapodDimensions, build_mjcf

ROOT = Path(__file__).resolve().parents[2]


def test_model_has_six_three_joint_legs_limbs_tools_and_camera():
    m = mujoco.MjModel.from_xml_string(build_mjcf(world=world.load_world("flat")))
    names = {mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_JOINT, j) for j in range(m.njnt)}
    for i in range(1, 7):
        assert {f"leg{i}_yaw", f"leg{i}_pitch", f"leg{i}_knee"} <= names
    assert {"leg1_wrist", "leg2_wrist", "clamp", "scissors", "speculum"} <= names
    assert m.nu == len(model.joint_names())
    assert all(m.actuator_gaintype[a] == mujoco.mjtGain.mjGAIN_FIXED for a in range(m.nu))  # position servos
    assert mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_CAMERA, "head") >= 0
    # Only the feet and the body shell touch the floor.
    colliding = [g for g in range(m.ngeom) if m.geom_contype[g] and m.geom_bodyid[g] != 0]
    bodies = {mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_BODY, m.geom_bodyid[g]) for g in colliding}
    assert bodies <= {"body", "leg1_wrist_link", "leg2_wrist_link"} | {f"leg{i}_tibia" for i in range(3, 7)}


def test_dimensions_drive_the_model():
    d = HexapodDimensions(tibia_length=0.2, body_mass=3.0)
    m = mujoco.MjModel.from_xml_string(build_mjcf(d, world.load_world("flat")))
    base = mujoco.MjModel.from_xml_string(build_mjcf(world=world.load_world("flat")))
    body = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "body")
    assert m.body_subtreemass[body] == pytest.approx(base.body_subtreemass[body] + 1.4, abs=1e-3)
    foot = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, "leg3_foot")
    assert m.site_pos[foot][0] == pytest.approx(0.2)


def test_cli_prints_xml_that_loads_on_its_own(tmp_path):
    out = subprocess.run([sys.executable, "-m", "robotsim.model", "--xml"], cwd=ROOT, capture_output=True,
                         text=True, timeout=60, check=True)
    path = tmp_path / "hexapod.xml"
    path.write_text(out.stdout, encoding="utf-8")
    m = mujoco.MjModel.from_xml_path(str(path))
    assert m.nu == 23 and "RuntimeWarning" not in out.stderr


def test_grid_boxes_cover_exactly_the_occupied_cells():
    import numpy as np
    rng = np.random.default_rng(1)
    grid = (rng.random((40, 50)) > 0.7).astype(np.uint8)
    grid[5:9, :] = 1
    covered = np.zeros_like(grid)
    for r0, c0, r1, c1 in world.grid_boxes(grid):
        assert not covered[r0:r1 + 1, c0:c1 + 1].any()
        covered[r0:r1 + 1, c0:c1 + 1] = 1
    assert (covered == grid).all()


def test_indoor_floor_from_planning_map_data():
    pytest.importorskip("planning.world")
    scene = world.load_world("floor3")
    assert scene.floor == 3 and len(scene.walls) > 10
    names = {o.name for o in scene.objects}
    assert {"箱子", "易燃物", "电线"} <= names
    assert world.categories_of("易燃物") == ("危险品",)
    assert scene.start[:2] == (7.0, 8.0)
    m = mujoco.MjModel.from_xml_string(build_mjcf(world=scene))
    assert m.ngeom > len(scene.walls)
    # The start point is free: no wall box contains it.
    x, y = scene.start[:2]
    assert not any(abs(x - w.x) < w.hx and abs(y - w.y) < w.hy for w in scene.walls)
    outdoor = world.load_world("outdoor")
    assert "图书馆" in {o.name for o in outdoor.objects}
    with pytest.raises(ValueError):
        world.load_world("mars")


def test_follow_path_rides_the_elevator_to_another_floor():
    pytest.importorskip("planning.world")
    from robotsim import Robot
    robot = Robot(render=False, realtime_factor=0)
    assert robot.telemetry()["floor"] == 3
    # Corridor → elevator car on floor 3 → the same car on floor 5 → out into the corridor.
    wps = [[2.5, 8.0, 3], [2.5, 11.0, 3], [2.5, 11.0, 5], [2.5, 8.0, 5], [4.0, 8.0, 5]]
    res = robot.execute({"id": "f", "type": "follow_path", "waypoints": wps, "speed_mm_s": 150})
    assert res["status"] == "done" and res["floor"] == 5 and res["error_m"] < 0.05
    tel = robot.telemetry()
    assert tel["floor"] == 5 and tel["world"] == "floor5" and tel["stability"]["stable"]
    assert abs(tel["pose"]["x"] - 4.0) < 0.05 and abs(tel["pose"]["y"] - 8.0) < 0.05
    from robotsim import ActionRefused
    with pytest.raises(ActionRefused, match="no floor 7"):
        robot.execute({"id": "g", "type": "follow_path", "waypoints": [[1, 1, 7]]})


def test_a_thing_carried_to_another_floor_goes_with_the_robot_and_stays_there():
    """The clamp holds a302's parcel as the robot rides the elevator: it is in the clamp on floor
    5, let go there it stays there (telemetry ``moved``: from floor 3 to floor 5), and floor 3 built
    again has no parcel in a302 (its body stayed behind, and it vanished when let go)."""
    pytest.importorskip("planning.world")
    from robotsim import Robot
    robot = Robot(render=False, realtime_factor=0)
    k = next(k for k, (o, _) in enumerate(robot._objects) if o.name == "可疑包裹")
    home = robot._objects[k][0]
    with robot._lock:                   # as if the clamp had just taken it
        robot.holding, robot._held = home.name, (k, int(robot.model.body_mocapid[robot._objects[k][1]]))
    wps = [[2.5, 8.0, 3], [2.5, 11.0, 3], [2.5, 11.0, 5], [2.5, 8.0, 5], [4.0, 8.0, 5]]
    assert robot.execute({"id": "f", "type": "follow_path", "waypoints": wps, "speed_mm_s": 150})["floor"] == 5
    on5 = [(o, bid) for o, bid in robot._objects if o.name == "可疑包裹"]
    assert len(on5) == 1 and robot.telemetry()["holding"] == "可疑包裹" and robot.telemetry()["moved"] == []
    tip = robot.data.site_xpos[robot._sites["clamp"]]
    at = robot.data.mocap_pos[int(robot.model.body_mocapid[on5[0][1]])]
    assert abs(float(at[0]) - float(tip[0])) < 0.01 and abs(float(at[1]) - float(tip[1])) < 0.01
    assert robot._release() == "可疑包裹"
    (m,) = robot.telemetry()["moved"]
    assert (m["from"], m["to"]["floor"]) == ({"x": home.x, "y": home.y, "floor": 3}, 5)
    back = [[4.0, 8.0, 5], [2.5, 8.0, 5], [2.5, 11.0, 5], [2.5, 11.0, 3], [2.5, 8.0, 3]]
    assert robot.execute({"id": "g", "type": "follow_path", "waypoints": back, "speed_mm_s": 150})["floor"] == 3
    assert [o.name for o, _ in robot._objects].count("可疑包裹") == 0     # the lobby's is on floor 1
    assert robot.telemetry()["moved"] == [m]
