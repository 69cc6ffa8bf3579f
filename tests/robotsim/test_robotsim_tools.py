"""The clamp picks up and lets go of things (a big one by its edge, never furniture), the scissors
cut a wire, idle keeps standing."""
import pytest

from robotsim import ActionRefused, Robot
from robotsim.model import SceneObject, WorldScene


@pytest.fixture(scope="module")
def robot():
    scene = WorldScene(name="bench", objects=[
        SceneObject("可疑包裹", 0.36, 0.15, 0.02, 0.02, 0.02, categories=("危险品",)),
        SceneObject("电线", 0.36, -0.15, 0.10, 0.008, 0.008),
    ])
    return Robot(scene, render=False, realtime_factor=0)


def run(robot, **action):
    action.setdefault("id", action["type"])
    return robot.execute(action)


def test_clamp_grasps_carries_and_releases(robot):
    run(robot, type="set_gait", gait="1+5")
    run(robot, type="limb_lift", limb="left_limb")
    run(robot, type="tool", tool="clamp", op="open")
    res = run(robot, type="limb_reach", limb="left_limb", x=0.36, y=0.15, z=-0.20)
    assert res["status"] == "done" and res["at_floor"]
    res = run(robot, type="tool", tool="clamp", op="close")
    assert res["holding"] == "可疑包裹" and robot.telemetry()["holding"] == "可疑包裹"
    # where it lay when taken (放回原处 goes back there): map frame, its base
    lay = robot.telemetry()["holding_from"]
    assert (lay["x"], lay["y"], lay["z"]) == (pytest.approx(0.36, abs=0.01), pytest.approx(0.15, abs=0.01), 0.0)
    with pytest.raises(ActionRefused, match="holds"):
        run(robot, type="limb_lower", limb="left_limb")
    run(robot, type="limb_reach", limb="left_limb", x=0.35, y=0.12, z=0.02)
    obj_z = float(robot.data.mocap_pos[0][2])
    assert obj_z > 0.10                           # lifted off the floor with the clamp
    res = run(robot, type="tool", tool="clamp", op="open")
    assert res["released"] == "可疑包裹" and robot.telemetry()["holding"] is None
    assert robot.telemetry()["holding_from"] is None
    assert float(robot.data.mocap_pos[0][2]) == pytest.approx(0.02)
    run(robot, type="tool", tool="clamp", op="close")
    assert run(robot, type="limb_lower", limb="left_limb")["status"] == "done"


def test_scissors_cut_a_wire_in_reach(robot):
    run(robot, type="limb_lift", limb="right_limb")
    run(robot, type="tool", tool="scissors", op="open")
    res = run(robot, type="limb_reach", limb="right_limb", x=0.36, y=-0.15, z=-0.20)
    assert res["status"] == "done"
    res = run(robot, type="tool", tool="scissors", op="close")
    assert res["status"] == "done" and res["cut"] == "电线"
    assert robot.telemetry()["tools"]["scissors"] == "closed"
    assert run(robot, type="limb_lower", limb="right_limb")["status"] == "done"
    tel = robot.telemetry()
    assert tel["limbs"] == {"left_limb": "down", "right_limb": "down"} and tel["stability"]["stable"]


def test_idle_keeps_physics_running_standing(robot):
    t0 = robot.telemetry()["t"]
    p0 = robot.telemetry()["pose"]
    robot.idle(1.0)
    tel = robot.telemetry()
    assert tel["t"] - t0 == pytest.approx(1.0, abs=0.02)
    assert abs(tel["pose"]["x"] - p0["x"]) < 0.005 and not tel["busy"]


def test_clamp_grips_a_big_thing_by_its_edge_but_not_furniture():
    """A 30 × 20 cm parcel (the world's 可疑包裹 is 40 × 30 cm) is gripped by its near edge, and the
    scissors cut it open; a box the world has as an obstacle is neither, though in reach: it is
    furniture."""
    scene = WorldScene(name="bench", objects=[
        SceneObject("可疑包裹", 0.51, 0.12, 0.15, 0.10, 0.10, categories=("危险品",)),
        SceneObject("箱子", 0.61, -0.15, 0.25, 0.15, 0.2, obstacle=True),
    ])
    robot = Robot(scene, render=False, realtime_factor=0)
    run(robot, type="set_gait", gait="1+5")
    run(robot, type="limb_lift", limb="left_limb")
    run(robot, type="tool", tool="clamp", op="open")
    assert run(robot, type="limb_reach", limb="left_limb", x=0.36, y=0.12, z=-0.08)["status"] == "done"
    res = run(robot, type="tool", tool="clamp", op="close")
    assert res["holding"] == "可疑包裹" and robot.telemetry()["holding"] == "可疑包裹"
    assert run(robot, type="tool", tool="clamp", op="open")["released"] == "可疑包裹"
    assert run(robot, type="limb_reach", limb="left_limb", x=0.36, y=-0.08, z=-0.08)["status"] == "done"
    assert run(robot, type="tool", tool="clamp", op="close")["holding"] is None
    assert robot.telemetry()["holding"] is None
    # the scissors the same: the parcel's wrapping is cut open, the box is not cut
    run(robot, type="limb_lift", limb="right_limb")
    for y, cut in ((0.06, "可疑包裹"), (-0.1, None)):
        run(robot, type="tool", tool="scissors", op="open")
        assert run(robot, type="limb_reach", limb="right_limb", x=0.36, y=y, z=-0.08)["status"] == "done"
        assert run(robot, type="tool", tool="scissors", op="close")["cut"] == cut, y


def take_up(robot, x, y, z):
    """Lift the left limb, take hold of what lies at (x, y, z) in the body frame, lift it."""
    run(robot, type="set_gait", gait="1+5")
    run(robot, type="limb_lift", limb="left_limb")
    run(robot, type="tool", tool="clamp", op="open")
    run(robot, type="limb_reach", limb="left_limb", x=x, y=y, z=z)
    held = run(robot, type="tool", tool="clamp", op="close")["holding"]
    run(robot, type="limb_reach", limb="left_limb", x=0.35, y=0.12, z=0.02)
    return held


def test_a_thing_set_down_elsewhere_is_reported_moved_and_stays_there():
    """Carried half a metre and let go: telemetry ``moved`` says from where to where (the host
    plans with it there), the jaws closed at once close on air (they took it again, and the limb
    could not be lowered), and a scene built again has it where it was left."""
    scene = WorldScene(name="bench", objects=[SceneObject("可疑包裹", 0.36, 0.15, 0.10, 0.10, 0.10)])
    robot = Robot(scene, render=False, realtime_factor=0)
    assert take_up(robot, 0.36, 0.15, -0.10) == "可疑包裹"
    assert run(robot, type="walk", heading_deg=0, distance_m=0.5, speed_mm_s=60, gait="1+5")["status"] == "done"
    run(robot, type="limb_reach", limb="left_limb", x=0.38, y=0.0, z=-0.15)
    assert robot.telemetry()["moved"] == []
    assert run(robot, type="tool", tool="clamp", op="open")["released"] == "可疑包裹"
    (m,) = robot.telemetry()["moved"]
    assert m["name"] == "可疑包裹" and (m["from"]["x"], m["from"]["y"]) == (0.36, 0.15)
    assert m["to"]["x"] > 0.7 and m["to"]["z"] == 0.0
    assert run(robot, type="tool", tool="clamp", op="close")["holding"] is None
    assert run(robot, type="limb_lower", limb="left_limb")["status"] == "done"
    robot._load_scene(scene)                # as riding back to this floor builds it again
    (_, bid), = robot._objects
    assert [float(v) for v in robot.data.mocap_pos[int(robot.model.body_mocapid[bid])][:2]] == \
        [pytest.approx(m["to"]["x"], abs=1e-3), pytest.approx(m["to"]["y"], abs=1e-3)]
    assert robot.telemetry()["moved"] == [m]


def test_a_thing_set_down_where_it_lay_is_not_moved(robot):
    """Taken up and let go again within a few centimetres of where it lay: not moved."""
    assert take_up(robot, 0.36, 0.15, -0.20) == "可疑包裹"
    run(robot, type="tool", tool="clamp", op="open")
    assert robot.telemetry()["moved"] == []
    run(robot, type="tool", tool="clamp", op="close")
    run(robot, type="limb_lower", limb="left_limb")


def test_closing_after_a_release_takes_nothing_set_down_there_before():
    """把所有易燃物搬到a301 sets both down on one spot: the jaws closed after letting go of the
    second closed on the first (and the limb could not be lowered)."""
    scene = WorldScene(name="bench", objects=[SceneObject("易燃物", 0.36, 0.15, 0.05, 0.05, 0.05),
                                              SceneObject("危险品", 0.36, -0.10, 0.05, 0.05, 0.05)])
    robot = Robot(scene, render=False, realtime_factor=0)
    for name, y in (("易燃物", 0.15), ("危险品", -0.10)):
        assert take_up(robot, 0.36, y, -0.15) == name
        run(robot, type="limb_reach", limb="left_limb", x=0.38, y=0.0, z=-0.15)
        assert run(robot, type="tool", tool="clamp", op="open")["released"] == name
    assert run(robot, type="tool", tool="clamp", op="close")["holding"] is None
    assert run(robot, type="limb_lower", limb="left_limb")["status"] == "done"


def test_what_is_only_looked_at_is_neither_gripped_nor_cut():
    """A fire (the world's 火焰, look_only) in reach of the jaws and the blade: the clamp closes on
    nothing and the scissors cut nothing, as for furniture, whatever action the agent is sent."""
    scene = WorldScene(name="bench", objects=[SceneObject("火焰", 0.51, 0.0, 0.15, 0.15, 0.3, look_only=True)])
    robot = Robot(scene, render=False, realtime_factor=0)
    run(robot, type="set_gait", gait="1+5")
    run(robot, type="limb_lift", limb="left_limb")
    run(robot, type="tool", tool="clamp", op="open")
    assert run(robot, type="limb_reach", limb="left_limb", x=0.36, y=0.0, z=-0.08)["status"] == "done"
    assert run(robot, type="tool", tool="clamp", op="close")["holding"] is None
    run(robot, type="limb_lower", limb="left_limb")
    run(robot, type="limb_lift", limb="right_limb")
    run(robot, type="tool", tool="scissors", op="open")
    assert run(robot, type="limb_reach", limb="right_limb", x=0.36, y=0.0, z=-0.08)["status"] == "done"
    assert run(robot, type="tool", tool="scissors", op="close")["cut"] is None
    assert robot.telemetry()["holding"] is None


def test_a_reach_with_an_aim_goes_to_the_map_point_from_where_the_robot_stands():
    """A plan's reach for the parcel, worked out for a robot 6 cm to the side of where it stands: the
    clamp closes on air. With the plan's ``aim`` (the parcel's point on the map, robotsim.link) the
    reach is corrected by those 6 cm and the clamp takes it; an aim far off, or out of reach, is
    not taken, and one that is no point is refused."""
    scene = WorldScene(name="bench", objects=[SceneObject("可疑包裹", 0.36, 0.15, 0.02, 0.02, 0.02)])
    for aim, holding in ((None, None), ([0.36, 0.15 + 0.02], "可疑包裹")):
        robot = Robot(scene, render=False, realtime_factor=0)
        run(robot, type="set_gait", gait="1+5")
        run(robot, type="limb_lift", limb="left_limb")
        run(robot, type="tool", tool="clamp", op="open")
        reach = {"type": "limb_reach", "limb": "left_limb", "x": 0.36, "y": 0.15 + 0.02 + 0.06, "z": -0.20}
        res = run(robot, **reach, **({"aim": aim} if aim else {}))
        assert res["status"] == "done"
        assert res.get("aimed_m") == (pytest.approx(0.06, abs=0.01) if aim else None), res
        assert run(robot, type="tool", tool="clamp", op="close")["holding"] == holding, aim
    robot = Robot(scene, render=False, realtime_factor=0)
    run(robot, type="set_gait", gait="1+5")
    run(robot, type="limb_lift", limb="left_limb")
    far = run(robot, type="limb_reach", limb="left_limb", x=0.36, y=0.15, z=-0.20, aim=[3.0, 0.15])
    assert far["status"] == "done" and "aimed_m" not in far and far["target"][:2] == [0.36, 0.15]
    with pytest.raises(ActionRefused, match="aim must be a map point"):
        run(robot, type="limb_reach", limb="left_limb", x=0.36, y=0.15, z=-0.20, aim=[0.3, "x"])
