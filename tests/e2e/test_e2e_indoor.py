"""The default world end to end: a room named in Chinese → HPA* route → follow_path on the MuJoCo floor."""
import asyncio
import contextlib
import json
import math
import re
import time

import pytest

pytestmark = pytest.mark.e2e


@pytest.fixture(scope="module")
def indoor(host):
    from hostproc import manage

    host.robot_tokens["indoor-1"] = manage(host.env, "add_robot", "indoor-1")
    proc = host.start_agent("indoor-1", "--camera-hz", "0", "--no-render")
    yield host
    proc.terminate()
    proc.wait(timeout=15)


def test_go_into_a_room_follows_the_planned_path_through_the_door(indoor):
    host = indoor
    from planning.world import load_world

    room = load_world().place("a301")
    status, rec = host.request("POST", "/api/commands", {"text": "进入a301房间", "robot": "indoor-1"})
    assert status == 201, rec
    types = [a["type"] for a in rec["plan"]["actions"]]
    assert "follow_path" in types, rec["plan"]
    path = next(a for a in rec["plan"]["actions"] if a["type"] == "follow_path")
    assert len(path["waypoints"]) >= 2
    final = host.wait_status(rec["id"], timeout=240)
    assert final["status"] == "done", final
    _, tel = host.request("GET", "/api/robots/indoor-1")
    end = path["waypoints"][-1]
    assert math.hypot(tel["pose"]["x"] - end[0], tel["pose"]["y"] - end[1]) < 0.5, (tel["pose"], end)
    assert tel["pose"]["y"] > 9.0  # north of the corridor wall: inside the room
    assert abs(tel["pose"]["x"] - room.x) < 4.5


def test_this_room_is_the_room_the_robot_is_in(indoor):
    """In a301 (the test before), 检查这个房间 looks there (it asked for a pointing); 检查那个房间 and
    去这个房间 still ask which."""
    host = indoor
    status, rec = host.request("POST", "/api/commands", {"text": "检查这个房间有没有易燃物", "robot": "indoor-1"})
    assert status == 201 and [a["type"] for a in rec["plan"]["actions"]] == ["observe"], rec
    assert rec["command"]["actions"][0]["target"]["name"] == "房间" and rec["command"]["deixis"]["word"] == "这个"
    assert host.wait_status(rec["id"], timeout=60)["status"] in ("done", "failed")     # failed: none seen
    for text in ("检查那个房间", "去这个房间"):
        status, rec = host.request("POST", "/api/commands", {"text": text, "robot": "indoor-1"})
        assert status == 201 and rec["plan"] is None and "缺少目标的方向" in rec["reason"], (text, rec)


def test_going_in_at_a_door_said_while_walking_there(indoor):
    """快速去a301门口, then at once 进去看看: the second is planned from the door the first walk ends
    at, so 进去 (which asked where) goes into a301 and looks."""
    host = indoor
    status, walk = host.request("POST", "/api/commands", {"text": "快速去a301门口", "robot": "indoor-1"})
    assert status == 201 and walk["plan"], walk["reason"]
    status, rec = host.request("POST", "/api/commands", {"text": "进去看看", "robot": "indoor-1"})
    assert status == 201 and rec["plan"], rec["reason"]
    assert [a["type"] for a in rec["plan"]["actions"]] == ["follow_path", "observe"]
    assert rec["plan"]["actions"][0]["waypoints"][-1][1] > 9.0          # north of the corridor: in a301
    assert host.wait_status(walk["id"], timeout=240)["status"] == "done"
    assert host.wait_status(rec["id"], timeout=240)["status"] in ("done", "failed")     # failed: nothing seen
    _, tel = host.request("GET", "/api/robots/indoor-1")
    assert tel["pose"]["y"] > 9.0, tel["pose"]


def test_unknown_place_is_rejected_with_the_reason(indoor):
    status, rec = indoor.request("POST", "/api/commands", {"text": "去火星基地", "robot": "indoor-1"})
    assert status == 201
    assert rec["status"] == "rejected"
    assert rec["reason"]


def test_asking_the_way_shows_the_route_and_the_robot_stays(indoor):
    """去a306怎么走 in the console: a route message with the plan from where the robot stands
    and its length, an answered record, and nothing sent: the robot does not move."""
    from consoleclient import Console

    host = indoor
    _, before = host.request("GET", "/api/robots/indoor-1")

    async def go():
        async with Console(host, robot="indoor-1") as c:
            await c.set_mode("speech")
            await c.send({"type": "command", "text": "去a306怎么走", "robot": "indoor-1"})
            return await c.expect("route")

    m = asyncio.run(go())
    rec = m["interaction"]
    assert rec["status"] == "answered" and rec["actions"] == [], rec["reason"]
    (leg,) = [a for a in rec["plan"]["actions"] if a["type"] == "follow_path"]
    start = leg["waypoints"][0]
    assert math.hypot(start[0] - before["pose"]["x"], start[1] - before["pose"]["y"]) < 1.0
    assert rec["reason"].startswith("路线 ") and m["event"]["kind"] == "query"
    time.sleep(1.0)
    _, after = host.request("GET", "/api/robots/indoor-1")
    assert math.hypot(after["pose"]["x"] - before["pose"]["x"], after["pose"]["y"] - before["pose"]["y"]) < 0.05


def test_back_to_where_the_last_command_started(indoor):
    """后退半米, then 回到刚才的位置: the host keeps where the robot stood when the walk was sent,
    and the route goes back there."""
    host = indoor

    def pose():
        _, tel = host.request("GET", "/api/robots/indoor-1")
        return tel["pose"]

    def run(text):
        status, rec = host.request("POST", "/api/commands", {"text": text, "robot": "indoor-1"})
        assert status == 201 and rec["plan"], rec["reason"]
        return rec, host.wait_status(rec["id"], timeout=240)

    p0 = pose()
    assert run("后退半米")[1]["status"] == "done"
    time.sleep(0.5)
    p1 = pose()
    assert math.hypot(p1["x"] - p0["x"], p1["y"] - p0["y"]) > 0.35
    rec, final = run("回到刚才的位置")
    assert final["status"] == "done", final
    (path,) = [a for a in rec["plan"]["actions"] if a["type"] == "follow_path"]
    assert path["waypoints"][-1][:2] == [pytest.approx(p0["x"], abs=0.01), pytest.approx(p0["y"], abs=0.01)]
    time.sleep(0.5)
    p2 = pose()
    assert math.hypot(p2["x"] - p0["x"], p2["y"] - p0["y"]) < 0.3, (p0, p2)


def test_back_to_the_room_before(indoor):
    """去a302, 去a303, then 回到上一个房间: the host finds the room the robot was in before a303 from
    the routes it walked, and the robot goes back to a302; 回到上一个房间 again goes to a303.
    (Earlier tests leave the robot in a301 or by it: each command here walks.)"""
    from planning.world import load_world

    host, world = indoor, load_world()

    def run(text):
        status, rec = host.request("POST", "/api/commands", {"text": text, "robot": "indoor-1"})
        assert status == 201 and rec["plan"], rec["reason"]
        final = host.wait_status(rec["id"], timeout=240)
        assert final["status"] == "done", final
        paths = [a for a in rec["plan"]["actions"] if a["type"] == "follow_path"]
        assert paths, rec["plan"]
        return paths[-1]["waypoints"][-1]

    run("去a302")
    run("去a303")
    for room in ("a302", "a303"):
        end = run("回到上一个房间")
        assert end[:2] == [pytest.approx(world.place(room).x), pytest.approx(world.place(room).y)], room


def test_the_other_rooms_are_those_the_robot_has_not_been_in(indoor):
    """检查其他房间 after the walks above (a302, a303, back to each): the tour leaves out the rooms the
    host saw the robot's routes begin or end in, a302 and a303 among them (it was no order). The
    robot is stopped before it gets far."""
    from planning.tasks.worldview import view_of
    from planning.world import load_world

    host, wv = indoor, view_of(load_world())
    status, rec = host.request("POST", "/api/commands", {"text": "检查其他房间", "robot": "indoor-1"})
    assert status == 201 and rec["plan"], rec["reason"]
    host.request("POST", "/api/commands", {"text": "停下", "robot": "indoor-1"})
    toured = [next(n for n in wv.places_at(a["waypoints"][-1][0], a["waypoints"][-1][1], 3)
                   if wv.world.place(n).entry.category == "room")
              for a in rec["plan"]["actions"] if a["type"] == "follow_path"]
    assert toured and not {"a302", "a303"} & set(toured) and len(toured) == len(set(toured)) <= 8, toured
    assert [a["type"] for a in rec["plan"]["actions"]].count("observe") == len(toured)
    assert host.wait_status(rec["id"], timeout=60)["status"] in ("cancelled", "failed", "done")


@contextlib.contextmanager
def console_of(host, robot: str):
    """The operator console in the real browser, logged in, with ``robot`` picked."""
    from playwright.sync_api import sync_playwright
    from test_e2e_console import ARGS, CHROMIUM, login

    with sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path=CHROMIUM, args=ARGS)
        try:
            page = browser.new_page()
            login(page, host)
            page.select_option("#robot", robot)
            yield page
        finally:
            browser.close()


def _at_rest(host, timeout_s: float = 10.0, robot: str = "indoor-1") -> None:
    """Wait for the robot to come to rest: a stop mid-walk or mid-turn (the round of the rooms
    above) reported a pose still changing for a moment."""
    deadline, last = time.monotonic() + timeout_s, None
    while time.monotonic() < deadline:
        p = host.request("GET", f"/api/robots/{robot}")[1]["pose"]
        if last is not None and abs(p["yaw"] - last["yaw"]) < 0.2 and \
                math.hypot(p["x"] - last["x"], p["y"] - last["y"]) < 0.01:
            return
        last = p
        time.sleep(0.5)


def test_asking_where_the_robot_is(indoor):
    """你在哪里 over REST and in the console: the floor, the place it is in, the position and
    heading from its latest telemetry; nothing is sent."""
    from consoleclient import Console

    host = indoor
    _at_rest(host)          # the test before stops a round of the rooms
    _, tel = host.request("GET", "/api/robots/indoor-1")
    status, rec = host.request("POST", "/api/commands", {"text": "你在哪里", "robot": "indoor-1"})
    assert status == 201 and rec["status"] == "answered" and rec["actions"] == []
    assert rec["reason"].startswith("在3楼") and f"x {tel['pose']['x']:.1f} m" in rec["reason"] and "朝" in rec["reason"]

    async def go():
        async with Console(host, robot="indoor-1") as c:
            await c.send({"type": "command", "text": "报告一下你的位置", "robot": "indoor-1"})
            return await c.expect("route")

    m = asyncio.run(go())
    assert m["event"]["kind"] == "where" and m["interaction"]["status"] == "answered"
    assert m["interaction"]["reason"] == rec["reason"] and m["interaction"]["actions"] == []
    # 报告状态: the place, then the gait, speed, limbs, tools, body and balance; nothing is sent
    status, st = host.request("POST", "/api/commands", {"text": "报告状态", "robot": "indoor-1"})
    assert status == 201 and st["status"] == "answered" and st["actions"] == []
    assert st["reason"].startswith("在3楼") and f"步态 {tel['gait']}" in st["reason"]
    assert "左臂放下" in st["reason"] and "夹钳闭合" in st["reason"] and "机身站立" in st["reason"]
    # 还有多少电: the simulated robot reports no battery, and the answer says so; 到哪了 is 你在哪里
    _, charge = host.request("POST", "/api/commands", {"text": "还有多少电", "robot": "indoor-1"})
    assert charge["status"] == "answered" and "电量未上报" in charge["reason"]
    _, far = host.request("POST", "/api/commands", {"text": "你到哪了", "robot": "indoor-1"})
    assert far["status"] == "answered" and far["reason"] == rec["reason"], far


def test_the_console_map_shows_the_robots_floor_and_its_things(indoor):
    """The console's map is of the floor the robot is on (it drew floor 1's walls under a robot on
    floor 3), with that floor's things on it (test_e2e_console: the flat world's robot gets none).
    It runs before the things are moved below."""
    from planning.world import load_world

    on3 = sorted(o["name"] for o in load_world().objects if o["floor"] == 3)
    with console_of(indoor, "indoor-1") as page:
        page.wait_for_function("document.getElementById('map').dataset.floor === '3' && "
                               "document.getElementById('map').dataset.things !== ''", timeout=30000)
        assert sorted(page.get_attribute("#map", "data-things").split(",")) == on3
        assert "夹着" not in page.text_content("#tools")


def test_a_thing_taken_in_one_command_is_put_back_in_the_next(indoor):
    """去a302拿起可疑包裹然后去a301, then 放回去: the agent's telemetry says where the clamp took the
    parcel (holding_from), the host plans from it, and the robot walks back and sets it down there.
    Carried elsewhere, it is reported moved, and looked for there."""
    from planning.world import load_world

    host = indoor
    parcel = next(o for o in load_world().objects if o["name"] == "可疑包裹" and o["place"] == "a302")

    def run(text):
        status, rec = host.request("POST", "/api/commands", {"text": text, "robot": "indoor-1"})
        assert status == 201 and rec["plan"], rec["reason"]
        final = host.wait_status(rec["id"], timeout=300)
        assert final["status"] == "done", final
        time.sleep(0.5)
        return final, host.request("GET", "/api/robots/indoor-1")[1]

    took, tel = run("去a302拿起可疑包裹然后去a301")
    assert tel["holding"] == "可疑包裹"
    # the reach for it went to its point on the map from where the walk ended (the plan's aims)
    reach = next(a for a in took["actions"] if a["type"] == "limb_reach" and a["id"] in took["plan"]["aims"])
    assert 0 <= reach["result"]["aimed_m"] < 0.15, reach["result"]
    lay = tel["holding_from"]
    assert math.hypot(lay["x"] - parcel["x"], lay["y"] - parcel["y"]) < 0.05 and lay["floor"] == 3
    rec, tel = run("放回去")
    assert tel["holding"] is None and tel["holding_from"] is None
    paths = [a for a in rec["plan"]["actions"] if a["type"] == "follow_path"]
    assert paths and math.hypot(paths[-1]["waypoints"][-1][0] - parcel["x"], paths[-1]["waypoints"][-1][1] - parcel["y"]) < 1.0
    assert rec["plan"]["actions"][-1]["type"] == "tool" and rec["plan"]["actions"][-1]["op"] == "open"
    assert tel["moved"] == []           # back where it lay
    # carried to a301 and set down (the limb goes down: the jaws no longer take it again), the
    # agent reports it moved, and the next pick-up goes to a301 for it
    _, tel = run("把可疑包裹搬到a301")
    assert tel["holding"] is None and tel["limbs"]["left_limb"] == "down"
    (m,) = tel["moved"]
    assert m["name"] == "可疑包裹" and math.hypot(m["to"]["x"] - 9.5, m["to"]["y"] - 12.5) < 1.0
    rec, tel = run("拿起可疑包裹")
    assert tel["holding"] == "可疑包裹"
    assert math.hypot(tel["pose"]["x"] - m["to"]["x"], tel["pose"]["y"] - m["to"]["y"]) < 0.8


def test_walk_on_after_a_round_of_the_rooms_was_stopped_carries_the_round_on(indoor):
    """检查所有房间, stopped on its way round, then 继续走: the round planned again from where the
    robot stopped (it walked a metre)."""
    host = indoor
    status, rec = host.request("POST", "/api/commands", {"text": "检查所有房间", "robot": "indoor-1"})
    assert status == 201 and rec["status"] == "queued", rec
    looks = sum(a["type"] == "observe" for a in rec["plan"]["actions"])
    host.wait_running(rec["id"])
    host.request("POST", "/api/robots/indoor-1/stop")
    assert host.wait_status(rec["id"], timeout=60)["status"] == "cancelled"
    status, on = host.request("POST", "/api/commands", {"text": "继续走", "robot": "indoor-1"})
    assert status == 201 and on["status"] == "queued", on
    assert sum(a["type"] == "observe" for a in on["plan"]["actions"]) == looks
    host.request("POST", "/api/robots/indoor-1/stop")
    assert host.wait_status(on["id"], timeout=60)["status"] == "cancelled"


def test_turning_to_face_a_thing(indoor):
    """转向电线: the robot turns to face the wire (the Command asked which way; the host reads a
    turn to a thing as facing it), and its heading then points at it; 转向火星 is refused."""
    from planning.world import load_world

    host = indoor
    # the test before stops a round of the rooms: the turn is measured from the telemetry
    _at_rest(host)
    status, rec = host.request("POST", "/api/commands", {"text": "转向电线", "robot": "indoor-1"})
    assert status == 201 and rec["status"] == "queued", rec
    assert [a["type"] for a in rec["plan"]["actions"]] == ["turn"]
    assert host.wait_status(rec["id"], timeout=120)["status"] == "done"
    _, tel = host.request("GET", "/api/robots/indoor-1")
    p = tel["pose"]
    wire = min((o for o in load_world().objects if o["name"] == "电线" and o["floor"] == tel["floor"]),
               key=lambda o: math.hypot(o["x"] - p["x"], o["y"] - p["y"]))
    bearing = math.degrees(math.atan2(wire["y"] - p["y"], wire["x"] - p["x"]))
    assert abs((bearing - p["yaw"] + 180) % 360 - 180) < 5.0, (p, wire)
    status, rec = host.request("POST", "/api/commands", {"text": "转向火星", "robot": "indoor-1"})
    assert rec["status"] == "rejected" and "找不到火星" in rec["reason"]


def test_going_past_a_thing_ends_on_its_far_side(indoor):
    """绕过防爆罐: the robot walks round the can on its floor to the far side of it (as it came up
    to it) and stops there, clear of it, facing on; the can is a solid body in the simulation."""
    from planning.world import load_world

    host = indoor
    status, rec = host.request("POST", "/api/commands", {"text": "绕过防爆罐", "robot": "indoor-1"})
    assert status == 201 and rec["status"] in ("queued", "running"), rec
    assert [a["type"] for a in rec["plan"]["actions"]][:1] == ["follow_path"], rec["plan"]
    wps = rec["plan"]["actions"][0]["waypoints"]
    assert host.wait_status(rec["id"], timeout=300)["status"] == "done"
    _, tel = host.request("GET", "/api/robots/indoor-1")
    p, end = tel["pose"], wps[-1]
    can = min((o for o in load_world().objects if o["name"] == "防爆罐" and o["floor"] == end[2]),
              key=lambda o: math.hypot(o["x"] - end[0], o["y"] - end[1]))
    assert tel["floor"] == can["floor"] and math.hypot(p["x"] - end[0], p["y"] - end[1]) < 0.5, (p, end)
    # beyond it: the way in (the route's last 2 m) and the end lie on opposite sides of the can
    back, left = wps[-1], 2.0
    for a, b in zip(wps[::-1], wps[-2::-1]):
        seg = math.hypot(b[0] - a[0], b[1] - a[1])
        back = [a[0] + (b[0] - a[0]) * min(1.0, left / seg), a[1] + (b[1] - a[1]) * min(1.0, left / seg)] if seg else a
        left -= seg
        if left <= 0:
            break
    ahead = (p["x"] - can["x"]) * (back[0] - can["x"]) + (p["y"] - can["y"]) * (back[1] - can["y"])
    assert ahead < 0, (p, back, can)
    gap = max(abs(p["x"] - can["x"]) - can["size"][0] / 2, abs(p["y"] - can["y"]) - can["size"][1] / 2)
    assert gap > 0.2, (p, can)


def test_a_look_for_a_thing_in_a_room_sees_it(indoor):
    """检查a308的爆炸物: the robot goes into a308, turns to the 爆炸物 the world has there and looks;
    the agent's camera finds it (the look faced the way the route ended, and could miss it)."""
    host = indoor
    if host.request("GET", "/api/robots/indoor-1")[1].get("holding"):
        # the test above ends holding the parcel, which the camera would see and little else
        status, rec = host.request("POST", "/api/commands", {"text": "放下可疑包裹", "robot": "indoor-1"})
        assert status == 201 and host.wait_status(rec["id"], timeout=120)["status"] == "done"
    status, rec = host.request("POST", "/api/commands", {"text": "检查a308的爆炸物", "robot": "indoor-1"})
    # (the turn to it comes when the route ends facing more than 25° off it: tests/tasks)
    assert status == 201 and [a["type"] for a in rec["plan"]["actions"]][-1] == "observe", rec["plan"]
    final = host.wait_status(rec["id"], timeout=300)
    assert final["status"] == "done", (final["reason"], host.request("GET", "/api/robots/indoor-1")[1]["pose"])
    look = next(a for a in final["actions"] if a["type"] == "observe")
    assert look["result"]["found"] and any(d["object"] == "爆炸物" for d in look["result"]["matches"]), look




@pytest.fixture(scope="module")
def blocked(host):
    """A second robot on the default floor, with rubble that the host's map does not show across
    the south half of the corridor, 3 m east of the start."""
    from hostproc import manage

    host.robot_tokens["blocked-1"] = manage(host.env, "add_robot", "blocked-1")
    proc = host.start_agent("blocked-1", "--camera-hz", "0", "--no-render", "--debris", "10,7.6,0.8,0.6")
    host.blocked_agent = proc           # SIGUSR1 takes its rubble away
    yield host
    del host.blocked_agent
    proc.terminate()
    proc.wait(timeout=15)


def test_a_route_blocked_by_rubble_goes_round_it_and_what_was_said_behind_is_planned_again(blocked):
    """去a302门口's route runs along the corridor into rubble the map does not show. The robot stops
    pushing at it and reports what its range finder saw; the host puts that on the map and sends
    the rest of the command again, round the rubble's north side. 回到出发点, said at once, had been
    planned from a302's door; it is planned again after the detour, from the same door, and the
    robot comes back, round the rubble again. The console's map shows the rubble and lists it;
    cleared there (已清除), it is off the host's map and off the console's."""
    from planning.world import load_world

    host = blocked
    world = load_world()
    start, door = world.start, world.place("a302门口").locations[0]
    status, go = host.request("POST", "/api/commands", {"text": "去a302门口", "robot": "blocked-1"})
    assert status == 201 and go["plan"] and "after" not in go["plan"], go
    status, back = host.request("POST", "/api/commands", {"text": "回到出发点", "robot": "blocked-1"})
    assert status == 201 and back["plan"]["after"] == go["plan"]["actions"][-1]["id"], back

    failed = host.wait_status(go["id"], timeout=120)
    assert failed["status"] == "failed" and "路被挡住了" in failed["reason"], failed
    walk = next(a for a in failed["actions"] if a["status"] == "failed")
    assert walk["result"]["pose"]["x"] < 9.7 and walk["result"]["blockage"], walk["result"]
    deadline, detour = time.monotonic() + 30, None
    while detour is None and time.monotonic() < deadline:
        rows = host.request("GET", "/api/commands?robot=blocked-1")[1]["results"]
        detour = next((r for r in rows if r["id"] > back["id"] and r["plan"] and r["plan"].get("detour")), None)
        time.sleep(0.2)
    assert detour is not None and detour["reason"].startswith("路线被地图上没有的东西挡住了：它已记入地图"), rows
    path = detour["plan"]["actions"][0]["waypoints"]
    assert any(9.3 < x < 10.6 and y > 8.1 for x, y, *_ in path), path        # north of the rubble
    assert host.wait_status(detour["id"], timeout=120)["status"] == "done", detour

    done = host.wait_status(back["id"], timeout=120)
    assert done["status"] == "done" and done["reason"].startswith("前面的动作没有完成，已按机器人现在的位置重新规划"), done
    again = done["plan"]["actions"][0]["waypoints"]
    assert math.hypot(again[0][0] - door.x, again[0][1] - door.y) < 0.6, again     # from the door
    assert any(9.3 < x < 10.6 and y > 8.1 for x, y, *_ in again), again
    _at_rest(host, robot="blocked-1")
    p = host.request("GET", "/api/robots/blocked-1")[1]["pose"]
    assert math.hypot(p["x"] - start["x"], p["y"] - start["y"]) < 0.5, p

    found = [b for b in host.request("GET", "/api/blockages")[1]["results"] if b["interaction"] == go["id"]]
    assert len(found) == 1 and found[0]["floor"] == 3 and found[0]["robot"] == "blocked-1", found
    assert found[0]["where"].startswith("3楼 走廊（x "), found[0]
    # the rubble's west face and its north edge (x 9.6–10.4, y 7.3–7.9); the walls seen too are on the map
    assert all(9.55 < x < 10.45 and 7.25 < y < 7.95 for x, y in found[0]["points"]), json.dumps(found[0]["points"])
    with console_of(host, "blocked-1") as page:      # the console's map draws it, and drops it when cleared
        page.wait_for_function("document.getElementById('map').dataset.floor === '3' && "
                               "document.getElementById('map').dataset.blockages === '1'", timeout=30000)
        item = page.locator(f"#blockages li[data-id='{found[0]['id']}']")
        assert re.fullmatch(r"障碍：3楼 走廊（x (9\.\d|10\.[0-4]) m，y 7\.\d m）附近，blocked-1 遇到已清除",
                            item.text_content()), item.text_content()
        item.locator("button").click()      # 已清除: the way is open again
        page.wait_for_function("document.getElementById('map').dataset.blockages === '0' && "
                               "document.getElementById('blockages').hidden", timeout=10000)
    cleared = host.request("GET", "/api/blockages?all=1")[1]["results"]
    assert [b["cleared"] is not None for b in cleared if b["id"] == found[0]["id"]] == [True], cleared
    assert found[0]["id"] not in [b["id"] for b in host.request("GET", "/api/blockages")[1]["results"]]
    status, ask = host.request("POST", "/api/commands", {"text": "去a302门口怎么走", "robot": "blocked-1"})
    assert status == 201 and not any(y > 8.1 for x, y, *_ in ask["plan"]["actions"][0]["waypoints"]), ask


def test_a_check_blocked_on_its_way_hands_what_follows_it_to_its_detour(blocked):
    """去a302门口看看有没有人，没有人就回到出发点, with the rubble back off the map (cleared in the test
    before): the check's route runs into it again and fails. Its detour goes round and looks, and
    what follows the look (nobody there: 回到出发点) is sent after the detour's look, not refused
    because the first route did not finish."""
    from planning.world import load_world

    host = blocked
    start = load_world().start
    status, check = host.request("POST", "/api/commands",
                                 {"text": "去a302门口看看有没有人，没有人就回到出发点", "robot": "blocked-1"})
    assert status == 201 and check["condition"]["then"] == "回到出发点", check
    failed = host.wait_status(check["id"], timeout=120)
    assert failed["status"] == "failed" and "路被挡住了" in failed["reason"], failed
    deadline = time.monotonic() + 30
    while time.monotonic() < deadline and failed["condition"]["followup"] is None:
        time.sleep(0.2)
        failed = host.request("GET", f"/api/commands/{check['id']}")[1]
    detour = host.request("GET", f"/api/commands/{failed['condition']['followup']}")[1]
    assert detour["plan"]["detour"] == 1 and detour["condition"]["then"] == "回到出发点", detour
    assert [a["type"] for a in detour["plan"]["actions"]][-1] == "observe", detour["plan"]
    assert host.wait_status(detour["id"], timeout=120)["status"] == "failed"      # nobody at a302's door
    deadline = time.monotonic() + 30
    while time.monotonic() < deadline and detour["condition"]["followup"] is None:
        time.sleep(0.2)
        detour = host.request("GET", f"/api/commands/{detour['id']}")[1]
    back = host.request("GET", f"/api/commands/{detour['condition']['followup']}")[1]
    assert back["command"]["actions"][0]["target"]["name"] == "出发点", back
    assert host.wait_status(back["id"], timeout=120)["status"] == "done", back
    _at_rest(host, robot="blocked-1")
    p = host.request("GET", "/api/robots/blocked-1")[1]["pose"]
    assert math.hypot(p["x"] - start["x"], p["y"] - start["y"]) < 0.5, p


def test_walking_along_the_wall_stops_short_of_the_rubble_on_the_map(blocked):
    """Back at the start (the test before) and facing east, 贴着右边的墙往前走: a step to the
    corridor's south wall, then east beside it, as far as the way is free. The rubble the check
    before found is on the map by now, so the walk ends short of it instead of running into it. There,
    路通了 typed in the console clears it."""
    host = blocked
    turn = (0 - host.request("GET", "/api/robots/blocked-1")[1]["pose"]["yaw"] + 180) % 360 - 180
    if abs(turn) > 3:       # facing east, along the corridor
        status, rec = host.request("POST", "/api/commands", {
            "text": f"{'左' if turn > 0 else '右'}转{abs(turn):.0f}度", "robot": "blocked-1"})
        assert status == 201 and host.wait_status(rec["id"], timeout=60)["status"] == "done", rec
    status, rec = host.request("POST", "/api/commands", {"text": "贴着右边的墙往前走", "robot": "blocked-1"})
    assert status == 201 and rec["plan"], rec
    (path,) = rec["plan"]["actions"]
    (x0, y0, _), (x1, y1, _), (x2, y2, _) = path["waypoints"]
    assert y1 == y2 and 7.45 < y1 < 7.65 and 8.6 < x2 < 9.3, path["waypoints"]     # the rubble's face: x 9.6
    assert host.wait_status(rec["id"], timeout=120)["status"] == "done"
    _at_rest(host, robot="blocked-1")
    p = host.request("GET", "/api/robots/blocked-1")[1]["pose"]
    assert math.hypot(p["x"] - x2, p["y"] - y2) < 0.2 and abs(p["yaw"]) < 10, p
    # there, 路通了 typed in the console clears the rubble it stands by, on the host's map and the console's
    near = [b["id"] for b in host.request("GET", "/api/blockages")[1]["results"]]
    assert near, "the check before left its rubble on the map"
    with console_of(host, "blocked-1") as page:
        page.wait_for_function("document.getElementById('map').dataset.floor === '3' && "
                               f"document.getElementById('map').dataset.blockages === '{len(near)}'", timeout=30000)
        page.fill("#command-text", "路通了")
        page.press("#command-text", "Enter")
        page.wait_for_function("document.getElementById('command-status').dataset.status === 'answered'",
                               timeout=30000)
        page.wait_for_function("document.getElementById('map').dataset.blockages === '0' && "
                               "document.getElementById('blockages').hidden", timeout=10000)
        assert f"路通了：已清除 {len(near)} 处障碍记录：3楼 走廊" in page.text_content("#messages")
    assert host.request("GET", "/api/blockages")[1]["results"] == []


def test_rubble_taken_away_is_seen_gone_on_the_way_back_and_leaves_the_map(blocked):
    """From beside the rubble (the test before), 去a302门口 runs into it once more: a blockage, and
    a detour north of it to the door. Then the rubble is taken away (the agent's SIGUSR1). 回到出发点
    is planned round the blockage still on the map; on the way the robot looks at it (each plan
    carries the map's blockages), sees it gone and says so, and the host clears it: it leaves the
    map, and the console says which robot saw it gone."""
    import signal

    host = blocked
    status, go = host.request("POST", "/api/commands", {"text": "去a302门口", "robot": "blocked-1"})
    assert status == 201 and go["plan"], go
    failed = host.wait_status(go["id"], timeout=120)
    assert failed["status"] == "failed" and "路被挡住了" in failed["reason"], failed
    deadline, detour = time.monotonic() + 30, None
    while detour is None and time.monotonic() < deadline:
        rows = host.request("GET", "/api/commands?robot=blocked-1")[1]["results"]
        detour = next((r for r in rows if r["id"] > go["id"] and r["plan"] and r["plan"].get("detour")), None)
        time.sleep(0.2)
    assert detour is not None and host.wait_status(detour["id"], timeout=120)["status"] == "done", detour
    (found,) = [b for b in host.request("GET", "/api/blockages")[1]["results"] if b["interaction"] == go["id"]]
    with console_of(host, "blocked-1") as page:
        page.wait_for_function("document.getElementById('map').dataset.blockages === '1'", timeout=30000)
        host.blocked_agent.send_signal(signal.SIGUSR1)
        time.sleep(0.5)         # (the agent takes it away between two control steps)
        status, back = host.request("POST", "/api/commands", {"text": "回到出发点", "robot": "blocked-1"})
        assert status == 201 and any(9.3 < x < 10.6 and y > 8.1 for x, y, *_ in back["plan"]["actions"][0]["waypoints"])
        done = host.wait_status(back["id"], timeout=120)
        assert done["status"] == "done", done
        page.wait_for_function("document.getElementById('map').dataset.blockages === '0' && "
                               "document.getElementById('blockages').hidden", timeout=10000)
        assert "blocked-1 经过时看见3楼 走廊" in page.text_content("#messages"), page.text_content("#messages")
    seen = [a["result"].get("seen_clear") for a in done["actions"] if a["result"]]
    assert [found["id"]] in seen, seen
    cleared = {b["id"]: b for b in host.request("GET", "/api/blockages?all=1")[1]["results"]}
    assert cleared[found["id"]]["cleared"] and host.request("GET", "/api/blockages")[1]["results"] == []
