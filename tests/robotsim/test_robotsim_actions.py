"""Every executable action of spec/robot.md runs by physics and reports measured results."""
import math

import pytest

from robotsim import ActionRefused, Robot


@pytest.fixture(scope="module")
def robot():
    return Robot("flat", render=False, realtime_factor=0)


def run(robot, **action):
    action.setdefault("id", action["type"])
    return robot.execute(action)


def test_body_height_and_rotation(robot):
    z0 = robot.telemetry()["pose"]["z"]
    res = run(robot, type="body_height", level="hunker")
    assert res["status"] == "done" and res["height_change_m"] < -0.03
    assert robot.telemetry()["body"]["height"] == "hunker"
    res = run(robot, type="body_height", level="stand")
    assert res["status"] == "done" and abs(robot.telemetry()["pose"]["z"] - z0) < 0.01
    yaw0 = robot.telemetry()["pose"]["yaw"]
    res = run(robot, type="body_rotate", angle_deg=12)
    assert res["status"] == "done" and abs(res["angle_deg"] - 12) < 2.0
    assert robot.telemetry()["body"]["rotate_deg"] == pytest.approx(12, abs=0.1)
    with pytest.raises(ActionRefused, match="over limits"):
        run(robot, type="body_rotate", angle_deg=20)
    # Walking rotates the body back onto its feet first.
    run(robot, type="walk", distance_m=0.1)
    assert robot.telemetry()["body"]["rotate_deg"] == 0
    yaw1 = robot.telemetry()["pose"]["yaw"]
    assert abs((yaw1 - yaw0 + 180) % 360 - 180) < 3
    with pytest.raises(ActionRefused, match="bad params"):
        run(robot, type="body_height", level="crouch")


def test_gait_changes_and_lifted_limb_constraints(robot):
    assert robot.telemetry()["gait"] == "3+3"
    with pytest.raises(ActionRefused, match="unstable.*set_gait 1\+5"):
        run(robot, type="limb_lift", limb="left_limb")
    assert run(robot, type="set_gait", gait="1+5")["gait"] == "1+5"
    res = run(robot, type="limb_lift", limb="left_limb")
    assert res["status"] == "done"
    tel = robot.telemetry()
    assert tel["limbs"]["left_limb"] == "lifted" and tel["stability"]["stable"]
    assert 1 not in tel["stability"]["feet_down"]
    assert res["limb_pose"]["tip"][2] > -0.05          # the tool is up off the floor
    with pytest.raises(ActionRefused, match="unstable"):
        run(robot, type="walk", distance_m=0.2, gait="3+3")
    with pytest.raises(ActionRefused, match="unstable"):
        run(robot, type="set_gait", gait="2+4")
    res = run(robot, type="walk", distance_m=0.3, speed_mm_s=60, gait="1+5")
    assert res["status"] == "done" and abs(res["distance_m"] - 0.3) < 0.05
    assert robot.telemetry()["stability"]["stable"]


def test_reach_and_tools(robot):
    res = run(robot, type="limb_reach", limb="left_limb", x=0.36, y=0.15, z=-0.05)
    assert res["status"] == "done" and res["error_m"] < 0.03
    with pytest.raises(ActionRefused, match="over limits"):
        run(robot, type="limb_reach", limb="left_limb", x=1.0, y=0.0, z=0.0)
    with pytest.raises(ActionRefused, match="right_limb"):
        run(robot, type="tool", tool="scissors", op="open")
    res = run(robot, type="tool", tool="clamp", op="open")
    assert res["status"] == "done" and res["state"] == "open" and res["position"] > 0.7
    res = run(robot, type="tool", tool="clamp", op="close")
    assert res["status"] == "done" and res["position"] < 0.1 and res["holding"] is None
    with pytest.raises(ActionRefused, match="bad params"):
        run(robot, type="tool", tool="clamp", op="extend")
    assert robot.telemetry()["tools"]["clamp"] == "closed"


def test_both_limbs_lifted_crawl_and_lower(robot):
    res = run(robot, type="limb_lift", limb="right_limb")
    assert res["status"] == "done" and res["gait"] == "crawl"
    tel = robot.telemetry()
    assert tel["limbs"] == {"left_limb": "lifted", "right_limb": "lifted"}
    assert set(tel["stability"]["feet_down"]) == {3, 4, 5, 6} and tel["stability"]["stable"]
    res = run(robot, type="tool", tool="speculum", op="extend")
    assert res["status"] == "done" and res["position"] > 0.07
    assert robot.telemetry()["tools"]["speculum"] == "extended"
    with pytest.raises(ActionRefused, match="over limits"):
        run(robot, type="walk", distance_m=0.1, speed_mm_s=60)
    res = run(robot, type="walk", distance_m=0.15)
    # The crawl walks at the stance's cap (commanded); what it achieves while cruising is measured.
    assert abs(res["along_m"] - 0.15) < 0.03 and res["commanded_speed_mm_s"] == 20
    assert 5 < res["speed_mm_s"] <= 22
    assert robot.telemetry()["stability"]["stable"]
    assert run(robot, type="tool", tool="speculum", op="retract")["position"] < 0.01
    for limb in ("right_limb", "left_limb"):
        res = run(robot, type="limb_lower", limb=limb)
        assert res["status"] == "done"
    tel = robot.telemetry()
    assert tel["limbs"] == {"left_limb": "down", "right_limb": "down"}
    assert tel["stability"]["feet_down"] == [1, 2, 3, 4, 5, 6]
    assert run(robot, type="set_gait", gait="3+3")["gait"] == "3+3"


def test_wait_set_speed_follow_path_and_observe(robot):
    t0 = robot.telemetry()["t"]
    assert run(robot, type="wait", duration_s=0.5)["status"] == "done"
    assert robot.telemetry()["t"] - t0 >= 0.5
    assert run(robot, type="set_speed", speed_mm_s=150)["speed_mm_s"] == 150
    assert robot.telemetry()["speed_mm_s"] == 150
    p = robot.telemetry()["pose"]
    goal = (p["x"] + 0.6, p["y"] + 0.4)
    res = run(robot, type="follow_path", waypoints=[[p["x"] + 0.5, p["y"]], list(goal)], gait="3+3")
    end = robot.telemetry()["pose"]
    assert res["status"] == "done" and math.hypot(end["x"] - goal[0], end["y"] - goal[1]) < 0.1
    assert res["distance_m"] > 0.7 and res["error_m"] < 0.03
    # Turning while walking, then on the spot: the body ends facing along the last leg of the
    # path (76° from the first), as task planning expects; a short leg is walked sideways first.
    yaw_turned = (end["yaw"] - p["yaw"] + 180) % 360 - 180
    assert yaw_turned == pytest.approx(math.degrees(math.atan2(0.4, 0.1)), abs=3.0)
    p = end
    res = run(robot, type="follow_path", waypoints=[[p["x"], p["y"] - 0.15]], gait="3+3")
    end = robot.telemetry()["pose"]
    assert res["status"] == "done" and abs((end["yaw"] + 90.0 + 180) % 360 - 180) < 3.0     # facing -y
    with pytest.raises(ActionRefused, match="waypoints"):
        run(robot, type="follow_path", waypoints="home")
    run(robot, type="set_speed", speed_mm_s=60)


def test_observe_reports_objects_in_view_with_distance_and_bearing():
    robot = Robot("flat", render=False, realtime_factor=0)
    res = run(robot, type="observe", object="箱子")
    assert res["status"] == "done" and res["found"]
    box = res["matches"][0]
    assert abs(box["bearing_deg"]) < 3 and 1.7 < box["distance_m"] < 2.0
    assert abs(box["pixel"][0] - 159.5) < 5 and 100 < box["pixel"][1] < 140
    # 可疑包裹 is a 危险品 and lies ahead to the left.
    res = run(robot, type="observe", object="危险品")
    assert res["found"] and res["matches"][0]["object"] == "可疑包裹" and res["matches"][0]["bearing_deg"] > 10
    # 包裹 is a word of 可疑包裹 (it was not found, the name alone matched); 东西 is any thing but
    # furniture (the 箱子 is an obstacle) and what is only looked at
    res = run(robot, type="observe", object="包裹")
    assert res["found"] and [m["object"] for m in res["matches"]] == ["可疑包裹"]
    res = run(robot, type="observe", object="东西")
    assert res["found"] and "可疑包裹" in [m["object"] for m in res["matches"]]
    assert not any(m["obstacle"] or m["look_only"] for m in res["matches"])
    # The 防爆罐 is behind the robot: not in view until it turns round.
    res = run(robot, type="observe", object="防爆罐")
    assert res["status"] == "failed" and "no 防爆罐" in res["reason"]
    run(robot, type="turn", angle_deg=150)
    res = run(robot, type="observe", object="防爆罐")
    assert res["status"] == "done" and res["found"]
