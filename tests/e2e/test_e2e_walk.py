"""The whole path on loopback: text → Command → Plan → the real agent → MuJoCo → telemetry back."""
import math
import time

import pytest

pytestmark = pytest.mark.e2e


def pose(host):
    status, tel = host.request("GET", "/api/robots/sim-1")
    assert status == 200 and tel["connected"], tel
    return tel["pose"]


def run(host, text, timeout=120):
    status, rec = host.request("POST", "/api/commands", {"text": text, "robot": "sim-1"})
    assert status == 201, rec
    assert rec["plan"], rec["reason"]
    return host.wait_status(rec["id"], timeout=timeout)


def settle(host):
    """Telemetry after the last action has been reported: let one more telemetry tick arrive."""
    time.sleep(0.5)
    return pose(host)


def test_walk_forward_one_metre(robot):
    host = robot
    p0 = pose(host)
    rec = run(host, "向前走1米")
    assert rec["status"] == "done", rec
    p1 = settle(host)
    yaw = math.radians(p0["yaw"])
    dx, dy = p1["x"] - p0["x"], p1["y"] - p0["y"]
    forward = dx * math.cos(yaw) + dy * math.sin(yaw)
    lateral = -dx * math.sin(yaw) + dy * math.cos(yaw)
    assert forward == pytest.approx(1.0, abs=0.15), (p0, p1)
    assert abs(lateral) < 0.2
    walk = rec["actions"][0]
    assert walk["type"] == "walk" and walk["status"] == "done"
    assert walk["result"]["distance_m"] == pytest.approx(1.0, abs=0.15)
    assert p1["z"] > 0.05  # standing, not fallen


def test_turn_left_ninety_degrees(robot):
    host = robot
    p0 = pose(host)
    rec = run(host, "左转90度")
    assert rec["status"] == "done", rec
    p1 = settle(host)
    turned = (p1["yaw"] - p0["yaw"] + 180) % 360 - 180
    assert turned == pytest.approx(90, abs=10), (p0, p1)
    assert math.hypot(p1["x"] - p0["x"], p1["y"] - p0["y"]) < 0.2  # in place


def test_turning_back_faces_the_way_the_robot_faced_before_the_turn(robot):
    """左转40度, then 转回来: the robot faces as it did before; 原地转一圈 ends facing the same way."""
    host = robot
    yaw0 = settle(host)["yaw"]
    assert run(host, "左转40度")["status"] == "done"
    back = run(host, "转回来")
    assert back["status"] == "done" and back["plan"]["actions"][0]["angle_deg"] == -40, back
    yaw1 = settle(host)["yaw"]
    assert (yaw1 - yaw0 + 180) % 360 - 180 == pytest.approx(0, abs=8)
    assert run(host, "原地转一圈")["status"] == "done"
    assert (settle(host)["yaw"] - yaw1 + 180) % 360 - 180 == pytest.approx(0, abs=10)


def test_record_keeps_text_command_plan_and_outcomes(robot):
    host = robot
    rec = run(host, "向后退半米")
    assert rec["text"] == "向后退半米"
    assert rec["command"]["actions"][0]["verb"] == "MoveBack"
    assert rec["plan"]["actions"][0]["type"] == "walk"
    assert [a["status"] for a in rec["actions"]] == ["done"]
    _, listing = host.request("GET", "/api/commands?limit=5")
    assert any(r["id"] == rec["id"] for r in listing["results"])


def test_stop_preempts_a_running_walk(robot):
    host = robot
    status, rec = host.request("POST", "/api/commands", {"text": "向前走10米", "robot": "sim-1"})
    assert status == 201
    host.wait_running(rec["id"])
    status, body = host.request("POST", "/api/robots/sim-1/stop")
    assert status == 200 and body["stopped"]
    final = host.wait_status(rec["id"], timeout=60)
    assert final["status"] in ("cancelled", "done")
    walked = final["actions"][0]["result"] or {}
    assert final["actions"][0]["status"] == "stopped", final
    assert walked.get("distance_m", 0) < 9.0
    p1 = settle(host)
    time.sleep(1.0)
    p2 = pose(host)
    assert math.hypot(p2["x"] - p1["x"], p2["y"] - p1["y"]) < 0.05  # it stays stopped


def test_carry_on_after_a_stop_walks_the_rest(robot):
    """快速向前走2米, stopped on the way, then 继续: a new plan walks what was left (not 2 m again),
    so the robot ends 2 m from where it began; 继续 again, with nothing cut short, is answered."""
    host = robot
    p0 = pose(host)
    status, rec = host.request("POST", "/api/commands", {"text": "快速向前走2米", "robot": "sim-1"})
    assert status == 201
    host.wait_running(rec["id"], progress=0.2)
    host.request("POST", "/api/robots/sim-1/stop")
    cut = host.wait_status(rec["id"], timeout=60)
    assert cut["status"] == "cancelled" and cut["actions"][0]["status"] == "stopped", cut
    walked = cut["actions"][0]["result"]["distance_m"]       # how far it had walked, reported at the stop
    assert cut["actions"][0]["result"]["progress"] == pytest.approx(walked / 2.0, abs=0.01)
    status, rest = host.request("POST", "/api/commands", {"text": "继续", "robot": "sim-1"})
    assert status == 201 and rest["plan"], rest
    (walk,) = rest["plan"]["actions"]
    assert walk["type"] == "walk" and walk["distance_m"] == pytest.approx(2.0 - walked, abs=0.02)
    assert walk["speed_mm_s"] == 150 and rest["command"]["actions"][0]["distance"]["m"] < 2.0
    assert host.wait_status(rest["id"], timeout=60)["status"] == "done"
    p1 = settle(host)
    yaw = math.radians(p0["yaw"])
    ahead = (p1["x"] - p0["x"]) * math.cos(yaw) + (p1["y"] - p0["y"]) * math.sin(yaw)
    assert ahead == pytest.approx(2.0, abs=0.12), (p0, p1)
    status, again = host.request("POST", "/api/commands", {"text": "继续", "robot": "sim-1"})
    assert status == 201 and again["status"] == "answered" and "没有被停下的指令" in again["reason"]
    # 别停，继续走 with nothing cut short is a walk of its own, the last walk's way (ahead)
    status, on = host.request("POST", "/api/commands", {"text": "别停，继续走", "robot": "sim-1"})
    assert status == 201 and on["status"] == "queued", on
    (walk,) = on["plan"]["actions"]
    assert walk["type"] == "walk" and walk["heading_deg"] == 0 and walk["distance_m"] == pytest.approx(1.0)
    assert host.wait_status(on["id"], timeout=60)["status"] == "done"


def test_a_correction_cuts_the_walk_short_and_ends_where_it_would_have(robot):
    """慢慢向前走两米, then 不对，往右走 while it walks: the walk stops (its record says it was put right),
    the robot walks back what it had walked ahead, then the two metres to the right: it ends two
    metres to the right of where it began, as 往右走两米 would have put it."""
    host = robot
    p0 = pose(host)
    status, rec = host.request("POST", "/api/commands", {"text": "慢慢向前走两米", "robot": "sim-1"})
    assert status == 201
    host.wait_running(rec["id"], progress=0.1)
    status, fixed = host.request("POST", "/api/commands", {"text": "不对，往右走", "robot": "sim-1"})
    assert status == 201 and fixed["status"] == "queued", fixed
    cut = host.wait_status(rec["id"], timeout=60)
    # cut short by the correction, unless the simulation had walked it all before it came
    assert (cut["status"], cut["reason"], cut["actions"][0]["status"]) == \
        ("cancelled", "已被更正：不对，往右走。corrected", "stopped") or cut["status"] == "done", cut
    walked = cut["actions"][0]["result"]["distance_m"]      # however far the simulation got by the stop
    back, right = fixed["command"]["actions"]
    assert (back["verb"], back["distance"]["m"]) == ("MoveBack", pytest.approx(walked, abs=0.05))
    assert (right["verb"], right["direction"], right["distance"]) == ("Move", "right", {"m": 2})
    assert host.wait_status(fixed["id"], timeout=120)["status"] == "done"
    p1 = settle(host)
    yaw = math.radians(p0["yaw"])
    dx, dy = p1["x"] - p0["x"], p1["y"] - p0["y"]
    assert dx * math.sin(yaw) - dy * math.cos(yaw) == pytest.approx(2.0, abs=0.2), (p0, p1)
    assert dx * math.cos(yaw) + dy * math.sin(yaw) == pytest.approx(0.0, abs=0.2), (p0, p1)


def test_a_look_that_finds_nothing_says_so_in_the_operators_words(robot):
    """看看有没有人 with nobody there: failed, and the record says which step and why in Chinese
    first (it was the agent's English alone: no 人 in view)."""
    status, rec = robot.request("POST", "/api/commands", {"text": "向右转10度然后看看有没有人", "robot": "sim-1"})
    assert status == 201, rec
    final = robot.wait_status(rec["id"], timeout=60)
    assert final["status"] == "failed"
    assert final["reason"].startswith("第2步（观察）：视野里没有人。") and "no 人 in view" in final["reason"], final


def test_a_limb_nudged_moves_its_tool_tip_that_way(robot):
    """抬起右臂, then 右臂往左移五厘米: the telemetry's tool tip (reach) moves 5 cm to the left in the
    body frame, from where it was; 放下右臂 puts the robot back as it was."""
    host = robot
    assert run(host, "抬起右臂")["status"] == "done"
    time.sleep(0.5)
    tip0 = host.request("GET", "/api/robots/sim-1")[1]["reach"]["right_limb"]
    rec = run(host, "右臂往左移五厘米")
    assert rec["status"] == "done" and [a["type"] for a in rec["actions"]] == ["limb_reach"], rec
    time.sleep(0.5)
    _, tel = host.request("GET", "/api/robots/sim-1")
    tip1 = tel["reach"]["right_limb"]
    assert tip1[1] - tip0[1] == pytest.approx(0.05, abs=0.02), (tip0, tip1)
    assert abs(tip1[0] - tip0[0]) < 0.02 and abs(tip1[2] - tip0[2]) < 0.02, (tip0, tip1)
    assert run(host, "放下右臂")["status"] == "done"
    time.sleep(0.5)
    _, tel = host.request("GET", "/api/robots/sim-1")
    assert tel["reach"]["right_limb"] is None and tel["gait"] == "3+3"


def test_a_pause_stops_waits_and_then_runs_the_rest(robot):
    """暂停两秒然后后退半米: the stop pre-empts what ran before, not the rest of the Command; the
    robot waits the time said, then walks."""
    host = robot
    p0 = pose(host)
    rec = run(host, "暂停两秒然后后退半米")
    assert rec["status"] == "done", rec
    assert [(a["type"], a["status"]) for a in rec["actions"]] == [("stop", "done"), ("wait", "done"), ("walk", "done")]
    assert rec["plan"]["actions"][1]["duration_s"] == 2.0
    p1 = settle(host)
    yaw = math.radians(p0["yaw"])
    back = -((p1["x"] - p0["x"]) * math.cos(yaw) + (p1["y"] - p0["y"]) * math.sin(yaw))
    assert back == pytest.approx(0.5, abs=0.12), (p0, p1)


def test_command_sent_while_robot_offline_is_delivered_on_reconnect(host):
    """Nothing is lost: a plan queued for a disconnected robot runs once the agent connects."""
    host.stop_agents()
    host.wait_connected("sim-1", connected=False, timeout=30)
    status, rec = host.request("POST", "/api/commands", {"text": "右转45度", "robot": "sim-1"})
    assert status == 201 and rec["status"] == "queued"
    host.start_agent("sim-1", "--camera-hz", "0", "--world", "flat")
    final = host.wait_status(rec["id"], timeout=120)
    assert final["status"] == "done", final


def _after(host, iid, timeout=60):
    """The next interaction recorded after ``iid`` (the one an order on a condition sends on)."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        status, rec = host.request("GET", f"/api/commands/{iid + 1}")
        if status == 200:
            return rec
        time.sleep(0.2)
    raise AssertionError(f"nothing recorded after {iid}\n{host.agent_log()}")


def test_an_order_on_a_condition_waits_for_what_the_look_sees(robot):
    """如果发现爆炸物就后退一米: the look is sent first; the flat world has no 爆炸物, so the walk back is
    recorded as refused (it walked at once). Facing the 可疑包裹, 如果看到可疑包裹就右转30度 turns once
    the look has seen it."""
    host = robot
    status, rec = host.request("POST", "/api/commands", {"text": "如果发现爆炸物就后退一米", "robot": "sim-1"})
    assert status == 201 and [a["type"] for a in rec["plan"]["actions"]] == ["observe"], rec
    assert rec["command"]["text"] == "如果发现爆炸物就后退一米"
    p0 = pose(host)
    assert host.wait_status(rec["id"])["status"] == "failed"
    refused = _after(host, rec["id"])
    assert refused["status"] == "rejected" and "没有发现爆炸物" in refused["reason"], refused
    assert refused["command"]["actions"][0]["verb"] == "MoveBack" and refused["plan"] is None
    p1 = settle(host)
    assert math.hypot(p1["x"] - p0["x"], p1["y"] - p0["y"]) < 0.1       # it did not walk back

    bearing = math.degrees(math.atan2(0.9 - p1["y"], 1.5 - p1["x"]))     # the flat world's 可疑包裹
    turn = (bearing - p1["yaw"] + 180) % 360 - 180
    if abs(turn) > 3:
        assert run(host, f"{'左' if turn > 0 else '右'}转{abs(turn):.0f}度")["status"] == "done"
    yaw0 = settle(host)["yaw"]
    status, rec = host.request("POST", "/api/commands", {"text": "如果看到可疑包裹就右转30度", "robot": "sim-1"})
    assert status == 201, rec
    check = host.wait_status(rec["id"])
    assert check["status"] == "done" and check["actions"][-1]["result"]["found"], check
    then = _after(host, rec["id"])
    assert then["command"]["actions"][0]["verb"] == "Turn", then
    done = host.wait_status(then["id"])
    assert done["status"] == "done", done
    turned = (settle(host)["yaw"] - yaw0 + 180) % 360 - 180
    assert turned == pytest.approx(-30, abs=8)


def test_otherwise_is_done_when_the_look_does_not_see_the_thing(robot):
    """如果发现爆炸物就后退一米,否则左转30度: no 爆炸物 in the flat world, so the robot turns left."""
    host = robot
    yaw0 = settle(host)["yaw"]
    status, rec = host.request("POST", "/api/commands", {"text": "如果发现爆炸物就后退一米,否则左转30度", "robot": "sim-1"})
    assert status == 201 and [a["type"] for a in rec["plan"]["actions"]] == ["observe"], rec
    assert host.wait_status(rec["id"])["status"] == "failed"
    then = _after(host, rec["id"])
    assert [a["verb"] for a in then["command"]["actions"]] == ["Turn"], then
    assert host.wait_status(then["id"])["status"] == "done"
    turned = (settle(host)["yaw"] - yaw0 + 180) % 360 - 180
    assert turned == pytest.approx(30, abs=8)


def test_coming_back_after_a_walk_ends_where_the_robot_set_out(robot):
    """向前走一米然后回来: back to where the command found the robot (it stepped a metre back from the
    far end, wherever the walk had gone); 后退半米看看有没有爆炸物，没有就回来: the flat world has no
    爆炸物, so what follows the look goes back to where the check set out."""
    host = robot
    p0 = settle(host)
    rec = run(host, "向前走一米然后回来")
    assert [a["type"] for a in rec["actions"]] == ["walk", "follow_path"] and rec["status"] == "done", rec
    p1 = settle(host)
    assert math.hypot(p1["x"] - p0["x"], p1["y"] - p0["y"]) < 0.2, (p0, p1)

    status, rec = host.request("POST", "/api/commands", {"text": "后退半米看看有没有爆炸物，没有就回来", "robot": "sim-1"})
    assert status == 201 and [a["type"] for a in rec["plan"]["actions"]] == ["walk", "observe"], rec
    assert host.wait_status(rec["id"])["status"] == "failed"     # the look saw none
    then = _after(host, rec["id"])
    assert then["command"]["actions"][0]["target"]["name"] == "刚才的位置", then
    assert host.wait_status(then["id"])["status"] == "done"
    p2 = settle(host)
    assert math.hypot(p2["x"] - p1["x"], p2["y"] - p1["y"]) < 0.2, (p1, p2)


def test_a_command_sent_while_another_runs_is_planned_from_where_that_one_leaves_the_robot(robot):
    """向前走半米, then at once 向前走半米然后回来: the second runs after the first, so its way back ends
    where the first walk ended (it was planned from where the robot stood when both were said, and
    came back to there); the host's 刚才的位置 for it is that spot too."""
    host = robot
    p0 = settle(host)
    status, first = host.request("POST", "/api/commands", {"text": "向前走半米", "robot": "sim-1"})
    assert status == 201 and first["plan"], first
    rec = run(host, "向前走半米然后回来")
    assert host.wait_status(first["id"])["status"] == "done" and rec["status"] == "done", rec
    p1 = settle(host)
    yaw = math.radians(p0["yaw"])
    forward = (p1["x"] - p0["x"]) * math.cos(yaw) + (p1["y"] - p0["y"]) * math.sin(yaw)
    assert forward == pytest.approx(0.5, abs=0.15), (p0, p1)
    back = rec["plan"]["actions"][-1]
    assert back["type"] == "follow_path" and back["waypoints"][-1][0] == pytest.approx(p0["x"] + 0.5 * math.cos(yaw), abs=0.1)
