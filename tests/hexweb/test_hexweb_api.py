"""The REST API and the robot link against a real host on loopback: contract and every bad input."""
import asyncio
import json
import math
import re

import jsonschema
import pytest
from websockets.asyncio.client import connect
from websockets.exceptions import ConnectionClosed

from robotsim import link


def test_health_lists_robots_without_auth(host):
    status, body = host.request("GET", "/api/health", auth=False)
    assert status == 200
    assert body["status"] == "ok"
    assert any(r["id"] == "sim-1" and isinstance(r["connected"], bool) for r in body["robots"])


def test_openapi_describes_every_endpoint(host):
    status, schema = host.request("GET", "/api/openapi.json", auth=False)
    assert status == 200
    assert schema["openapi"].startswith("3.")
    for p in ("/api/health", "/api/commands", "/api/commands/{id}", "/api/robots/{robot_id}",
              "/api/robots/{robot_id}/stop", "/api/speech"):
        assert p in schema["paths"], p
    # The Command schema inside it is the contract's own, usable as JSON Schema.
    cmd = schema["components"]["schemas"]["Command"]
    assert set(cmd["required"]) == {"text", "actions", "deixis", "needs", "error"}


@pytest.mark.parametrize("headers", [{}, {"Authorization": "Token nope"}, {"Authorization": "Bearer x"}])
def test_no_or_bad_token_is_401(host, headers):
    status, body = host.request("POST", "/api/commands", {"text": "停下", "robot": "sim-1"}, auth=False,
                                headers=headers)
    assert status == 401
    assert "token" in body["error"]


def test_not_json_is_400(host):
    status, body = host.request("POST", "/api/commands", raw=b"{not json", headers={"Content-Type": "application/json"})
    assert status == 400 and "JSON" in body["error"]


def test_json_but_not_an_object_is_400(host):
    status, body = host.request("POST", "/api/commands", ["向前走"])
    assert status == 400 and "object" in body["error"]


@pytest.mark.parametrize("body,word", [({"robot": "sim-1"}, "text"), ({"text": "向前走1米"}, "robot"),
                                       ({"text": 5, "robot": "sim-1"}, "text")])
def test_missing_or_wrong_fields_are_400(host, body, word):
    status, reply = host.request("POST", "/api/commands", body)
    assert status == 400 and word in reply["error"]


def test_megabyte_text_is_413(host):
    status, body = host.request("POST", "/api/commands", {"text": "走" * (1024 * 1024), "robot": "sim-1"})
    assert status == 413 and "large" in body["error"]


def test_long_text_under_body_cap_is_413(host):
    status, body = host.request("POST", "/api/commands", {"text": "向前走" * 400, "robot": "sim-1"})
    assert status == 413 and "long" in body["error"]


def test_unknown_robot_is_404(host):
    status, body = host.request("POST", "/api/commands", {"text": "向前走1米", "robot": "nobody"})
    assert status == 404 and "nobody" in body["error"]
    status, body = host.request("GET", "/api/robots/nobody")
    assert status == 404
    status, body = host.request("POST", "/api/robots/nobody/stop")
    assert status == 404


def test_unknown_interaction_and_endpoint_are_404_json(host):
    status, body = host.request("GET", "/api/commands/999999")
    assert status == 404 and "999999" in body["error"]
    status, body = host.request("GET", "/api/nothing-here")
    assert status == 404 and "error" in body


def test_wrong_method_is_405(host):
    status, body = host.request("DELETE", "/api/commands")
    assert status == 405


def test_non_command_is_recorded_as_rejected_with_reason(host):
    status, rec = host.request("POST", "/api/commands", {"text": "今天天气怎么样", "robot": "sim-1"})
    assert status == 201
    assert rec["status"] == "rejected"
    assert rec["command"]["error"] == "no_action"
    assert rec["plan"] is None and rec["reason"]
    status, again = host.request("GET", f"/api/commands/{rec['id']}")
    assert status == 200 and again["text"] == "今天天气怎么样" and again["status"] == "rejected"


@pytest.fixture(scope="module")
def offline_robot(host):
    """A registered robot that no agent ever connects as: its plans wait in the outbox."""
    from hostproc import manage

    manage(host.env, "add_robot", "offline-1")
    return "offline-1"


def test_a_command_queued_behind_others_is_planned_from_where_they_leave_the_robot(host):
    """To a robot whose agent has not connected, 向前走两米 then 去a306 (its route begins where the
    walk ends, 2 m on from the world's start), then 拿起包裹 and 放下包裹 (planned as holding what the
    first takes up: it was refused, holding nothing). Each waits in the outbox."""
    from hostproc import manage
    from planning.world import load_world

    manage(host.env, "add_robot", "queued-1")
    start = load_world().start
    status, walk = host.request("POST", "/api/commands", {"text": "向前走两米", "robot": "queued-1"})
    assert status == 201 and walk["status"] == "queued", walk
    status, go = host.request("POST", "/api/commands", {"text": "去a306", "robot": "queued-1"})
    assert status == 201 and go["plan"], go["reason"]
    yaw = math.radians(start.get("yaw", 0.0))
    first = go["plan"]["actions"][0]["waypoints"][0]
    assert math.hypot(first[0] - (start["x"] + 2 * math.cos(yaw)), first[1] - (start["y"] + 2 * math.sin(yaw))) < 0.3, first
    status, took = host.request("POST", "/api/commands", {"text": "拿起包裹", "robot": "queued-1"})
    assert status == 201 and took["plan"], took["reason"]
    status, down = host.request("POST", "/api/commands", {"text": "放下包裹", "robot": "queued-1"})
    assert status == 201 and down["status"] == "queued" and down["plan"], down["reason"]
    assert "limb_lower" in [a["type"] for a in down["plan"]["actions"]]


@pytest.mark.parametrize("text, word", [("去a509灭火", "灭火"), ("去a302开门", "开门"), ("把箱子推开", "推开"),
                                        ("拿起包裹然后打开包裹", "打开包裹")])     # it let go of the 包裹
def test_what_the_robot_cannot_do_is_refused_whole_with_the_word(host, offline_robot, text, word):
    """去a509灭火 went to a place named 灭火 (去a302开门: walked to a302 and stopped): the command is
    rejected with what the robot cannot do, and nothing is sent. 拿起灭火器 is no such command."""
    status, rec = host.request("POST", "/api/commands", {"text": text, "robot": offline_robot})
    assert status == 201 and rec["status"] == "rejected" and rec["plan"] is None
    assert rec["reason"].startswith(f"机器人不会{word}，指令未发送") and rec["command"]["text"] == text
    status, rec = host.request("POST", "/api/commands", {"text": "拿起灭火器", "robot": offline_robot})
    assert status == 201 and "不会" not in (rec["reason"] or "")
    assert rec["command"]["actions"][0]["verb"] == "PickUp"


@pytest.mark.parametrize("text, word, hint", [("从楼梯上五楼", "走楼梯", "上下楼坐电梯，如“坐电梯去五楼”"),
                                              ("爬楼梯去三楼", "爬楼梯", "上下楼坐电梯，如“坐电梯去五楼”"),
                                              ("跨过障碍物", "跨过", "路线会绕开障碍物，如“绕过障碍物继续前进”"),
                                              ("每隔十秒报告一次位置", "定时执行",
                                               "控制台一直显示机器人的位置、状态和画面，随时可以问“你在哪里”“报告状态”")])
def test_a_refusal_says_what_to_say_instead(host, offline_robot, text, word, hint):
    """从楼梯上五楼 walked to the stairs, then took the elevator; 跨过障碍物 was no instruction, and
    每隔五分钟拍一张照片 looked once. The robot climbs no stairs, steps over nothing and repeats
    nothing on a timer: refused, with the lexicon's hint; the way it does go (坐电梯去五楼, 去楼梯口)
    is sent."""
    status, rec = host.request("POST", "/api/commands", {"text": text, "robot": offline_robot})
    assert status == 201 and rec["status"] == "rejected" and rec["plan"] is None
    assert rec["reason"].startswith(f"机器人不会{word}，指令未发送（{hint}）。"), rec["reason"]
    from hostproc import manage

    robot = f"stairs-{sum(map(ord, text))}"
    manage(host.env, "add_robot", robot)      # its own: what it queues leaves the shared robot alone
    for ok in ("坐电梯去五楼", "去楼梯口"):
        assert host.request("POST", "/api/commands", {"text": ok, "robot": robot})[1]["status"] == "queued"


@pytest.mark.parametrize("text, said", [("左转-30度", "-30度"), ("向前走负五米", "负五米"), ("向前走0米", "0米"),
                                        ("加速到-50", "-50")])
def test_a_measure_of_zero_or_less_is_refused_whole(host, offline_robot, text, said):
    """左转-30度 turned the default 90°, 向前走负五米 walked 5 m, 向前走0米 walked to a thing named 0米: the
    sign or the measure was dropped. The Command cannot hold one, so the host refuses it with the
    measure as said; 向前走3-5米 (a range) is a walk."""
    status, rec = host.request("POST", "/api/commands", {"text": text, "robot": offline_robot})
    assert status == 201 and rec["status"] == "rejected" and rec["plan"] is None
    assert rec["reason"].startswith(f"数值有误：{said}（"), rec["reason"]
    assert host.request("POST", "/api/commands", {"text": "向前走3-5米", "robot": offline_robot})[1]["status"] == "queued"


@pytest.mark.parametrize("text, said", [("左转二十次", "二十次"), ("向前走一米，重复十一遍", "十一遍"),
                                        ("巡逻走廊零次", "零次")])
def test_a_count_of_times_beyond_the_limit_is_refused_whole(host, offline_robot, text, said):
    """左转三次 turns three times; 左转二十次 is neither done once (a thing named 二十次) nor cut to ten:
    it is refused with the count as said, and nothing is sent."""
    status, rec = host.request("POST", "/api/commands", {"text": text, "robot": offline_robot})
    assert status == 201 and rec["status"] == "rejected" and rec["plan"] is None
    assert rec["reason"].startswith(f"次数有误：{said}（重复的次数可以是 1 到 10 次），指令未发送"), rec["reason"]
    status, rec = host.request("POST", "/api/commands", {"text": "左转三次", "robot": offline_robot})
    assert rec["status"] == "queued" and [a["type"] for a in rec["plan"]["actions"]] == ["turn"] * 3


def test_command_record_matches_the_contract(host, offline_robot):
    schema = json.loads((__import__("pathlib").Path(__file__).resolve().parents[2]
                         / "hexweb" / "data" / "commands.schema.json").read_text())
    status, rec = host.request("POST", "/api/commands", {"text": "左转90度", "robot": offline_robot})
    assert status == 201
    jsonschema.validate(rec["command"], schema)
    assert rec["command"]["actions"][0]["verb"] == "Turn"
    assert rec["plan"]["actions"][0]["type"] == "turn"
    assert rec["status"] == "queued"
    # The robot is not connected: the plan waits. Stopping cancels it, so it never runs later.
    status, stopped = host.request("POST", f"/api/robots/{offline_robot}/stop")
    assert status == 200 and rec["id"] in stopped["cancelled"] and not stopped["connected"]
    assert host.request("GET", f"/api/commands/{rec['id']}")[1]["status"] == "cancelled"


async def _say_hello(ws, robot: str, token: str, pose: tuple | None = None) -> None:
    """Open the robot link as ``robot`` (a fresh agent, nothing held) and, with ``pose`` (x, y),
    send one telemetry with the robot there on floor 3, facing east."""
    await ws.send(json.dumps({"type": "hello", "robot": robot, "token": token, "boot": "b",
                              "protocol": link.PROTOCOL_VERSION, "held": [], "last_done": None}))
    assert json.loads(await ws.recv())["type"] == "welcome"
    if pose is not None:
        await ws.send(json.dumps({"type": "telemetry", "telemetry": {
            "pose": {"x": pose[0], "y": pose[1], "yaw": 0.0}, "floor": 3}}))


async def _plan_sent(host, ws, robot: str, text: str) -> tuple[dict, dict]:
    """Say ``text`` to ``robot`` over the REST API: its record, and the plan message the link then
    carries for it (other messages on the way are skipped)."""
    status, rec = await asyncio.to_thread(host.request, "POST", "/api/commands", {"text": text, "robot": robot})
    assert status == 201 and rec["plan"], rec
    while True:
        msg = json.loads(await asyncio.wait_for(ws.recv(), timeout=10))
        if msg["type"] == "plan" and msg["plan"]["id"] == rec["plan"]["id"]:
            return rec, msg


async def _close_of(url, first_message):
    async with connect(url) as ws:
        if first_message is not None:
            await ws.send(first_message)
        try:
            while True:
                await asyncio.wait_for(ws.recv(), timeout=10)
        except ConnectionClosed as exc:
            return exc.rcvd.code, exc.rcvd.reason


@pytest.mark.parametrize("message,code,word", [
    (json.dumps({"type": "hello", "robot": "ghost", "token": "x"}), link.CLOSE_UNKNOWN_ROBOT, "unknown robot"),
    (json.dumps({"type": "hello", "robot": "sim-1", "token": "wrong"}), link.CLOSE_BAD_TOKEN, "bad token"),
    ("this is not json", link.CLOSE_BAD_MESSAGE, "JSON"),
    (json.dumps({"type": "telemetry"}), link.CLOSE_BAD_MESSAGE, "hello"),
])
def test_robot_link_refuses_with_clear_close_code(host, message, code, word):
    got_code, reason = asyncio.run(_close_of(host.ws + "/ws/robot/", message))
    assert got_code == code
    assert word in reason
    assert host.request("GET", "/api/health", auth=False)[0] == 200  # the host keeps serving


def test_console_socket_requires_login(host):
    async def attempt():
        async with connect(host.ws + "/ws/console/", origin=host.url) as ws:
            try:
                await asyncio.wait_for(ws.recv(), timeout=10)
            except ConnectionClosed as exc:
                return exc.rcvd.code if exc.rcvd else None
        return None

    try:
        code = asyncio.run(attempt())
    except Exception as exc:  # refused during the handshake is also a refusal
        code = getattr(getattr(exc, "response", None), "status_code", 403)
    assert code in (4401, 403)


@pytest.mark.parametrize("text", ["去a306怎么走", "a306在哪里"])
def test_a_route_question_is_answered_and_nothing_is_sent(host, offline_robot, text):
    """去a306怎么走: the route from where the robot is, its length and time, recorded as answered;
    no action is queued for the robot (a stop cancels nothing of it)."""
    status, rec = host.request("POST", "/api/commands", {"text": text, "robot": offline_robot})
    assert status == 201
    assert rec["status"] == "answered" and rec["actions"] == []
    assert rec["command"]["text"] == text and rec["command"]["actions"][0]["target"]["name"] == "a306"
    (leg,) = [a for a in rec["plan"]["actions"] if a["type"] == "follow_path"]
    assert leg["waypoints"][-1][2] == 3
    assert rec["reason"].startswith("路线 ") and "米" in rec["reason"] and "未发送" in rec["reason"]
    status, stopped = host.request("POST", f"/api/robots/{offline_robot}/stop")
    assert status == 200 and rec["id"] not in stopped["cancelled"]
    assert host.request("GET", f"/api/commands/{rec['id']}")[1]["status"] == "answered"


@pytest.mark.parametrize("text", ["危险品在哪里", "哪个房间有危险品"])
def test_where_a_thing_is_is_answered_with_the_way_to_the_nearest(host, offline_robot, text):
    """危险品在哪里: the room and floor of the nearest one (the robot, never connected, stands at the
    world's start on floor 3), the rooms of the others, and the way there; nothing is sent."""
    status, rec = host.request("POST", "/api/commands", {"text": text, "robot": offline_robot})
    assert status == 201 and rec["status"] == "answered" and rec["actions"] == []
    assert rec["reason"].startswith("危险品：最近的在 a306（3楼）；另有 a506（5楼）。路线 "), rec["reason"]
    assert [a["type"] for a in rec["plan"]["actions"]][0] == "follow_path"


@pytest.mark.parametrize("text", ["回到起点", "右臂复位"])
def test_nothing_to_do_is_done_at_once_and_nothing_is_sent(host, offline_robot, text):
    """回到起点 where the robot starts, 右臂复位 with the arm down: the plan is empty, so the record is
    done with why (it stayed queued for ever, no action there to report on)."""
    status, rec = host.request("POST", "/api/commands", {"text": text, "robot": offline_robot})
    assert status == 201
    assert rec["plan"]["actions"] == [] and rec["actions"] == []
    assert rec["status"] == "done" and rec["reason"].startswith("无需执行")
    assert host.request("GET", f"/api/commands/{rec['id']}")[1]["status"] == "done"


def test_a_rule_for_walks_to_come_is_answered(host, offline_robot):
    """遇到障碍就停下 alone: answered with how walks keep off walls, nothing sent (it was refused: no
    障碍 to walk to)."""
    status, rec = host.request("POST", "/api/commands", {"text": "遇到障碍就停下", "robot": offline_robot})
    assert status == 201 and rec["status"] == "answered" and rec["plan"] is None, rec
    assert "走不通就拒绝" in rec["reason"]


def test_asking_where_the_robot_is_is_answered_from_telemetry(host, offline_robot):
    """你在哪里 for a robot that has never reported: answered, with no position to give and nothing
    queued (the indoor e2e test asks a connected robot)."""
    status, rec = host.request("POST", "/api/commands", {"text": "你在哪里", "robot": offline_robot})
    assert status == 201
    assert rec["status"] == "answered" and rec["actions"] == [] and rec["plan"] is None
    assert "还没有收到机器人的位置" in rec["reason"]


def test_asking_what_the_robot_is_doing_names_the_command_and_the_time_left(host):
    """你在干什么 (还要多久, 任务进度怎么样): its state, then the command under way, its step and the time
    its plan leaves, and how many wait behind it; here nothing has started (no agent connects)."""
    from hostproc import manage

    manage(host.env, "add_robot", "offline-eta")
    _, first = host.request("POST", "/api/commands", {"text": "向前走1米", "robot": "offline-eta"})
    host.request("POST", "/api/commands", {"text": "左转30度", "robot": "offline-eta"})
    for text in ("你在干什么", "还要多久", "任务进度怎么样"):
        status, rec = host.request("POST", "/api/commands", {"text": text, "robot": "offline-eta"})
        assert status == 201 and rec["status"] == "answered" and rec["actions"] == [], text
        assert f"等待执行 #{first['id']}「向前走1米」（共 1 步，约 " in rec["reason"], rec["reason"]
        assert rec["reason"].endswith("（另有 1 条指令排队）"), rec["reason"]
    host.request("POST", "/api/robots/offline-eta/stop")
    _, rec = host.request("POST", "/api/commands", {"text": "你在干什么", "robot": "offline-eta"})
    assert "等待执行" not in rec["reason"] and "正在执行" not in rec["reason"]


def test_asking_how_long_is_left_of_a_walk_under_way(robot):
    """还要多久 while the real robot walks: 正在执行 #id「…」：第 1/1 步，约还需 … (the share of the walk
    not yet walked), then the stop ends it."""
    import re
    import time

    robot.request("POST", "/api/robots/sim-1/stop")         # nothing of earlier tests ahead of it
    _, walk = robot.request("POST", "/api/commands", {"text": "向前走20米", "robot": "sim-1"})
    deadline = time.time() + 60
    while robot.request("GET", f"/api/commands/{walk['id']}")[1]["status"] != "running":
        assert time.time() < deadline, "the walk never started"
        time.sleep(0.2)
    _, rec = robot.request("POST", "/api/commands", {"text": "还要多久", "robot": "sim-1"})
    robot.request("POST", "/api/robots/sim-1/stop")
    m = re.search(rf"正在执行 #{walk['id']}「向前走20米」：第 1/1 步，约还需 (?:(\d+) 分 )?(\d+) 秒", rec["reason"])
    assert m, rec["reason"]
    assert 0 < int(m.group(1) or 0) * 60 + int(m.group(2)) <= walk["plan"]["estimate_s"] + 1


def test_listing_records_by_robot_and_status_page_by_page(host):
    """GET /api/commands?robot=&status=&limit=&before=: one robot's records, newest first, of those
    statuses, a page at a time (next_before); a bad limit, status or before is a 400, an unknown robot
    a 404 (limit=abc was a 500)."""
    from hostproc import manage

    manage(host.env, "add_robot", "list-1")
    ids = [host.request("POST", "/api/commands", {"text": t, "robot": "list-1"})[1]["id"]
           for t in ("向前走1米", "去a306怎么走", "谢谢")]        # queued, answered, rejected
    _, page = host.request("GET", "/api/commands?robot=list-1")
    assert [r["id"] for r in page["results"]] == ids[::-1] and page["next_before"] is None
    assert {r["robot"] for r in page["results"]} == {"list-1"}
    _, page = host.request("GET", "/api/commands?robot=list-1&status=queued,rejected")
    assert [r["id"] for r in page["results"]] == [ids[2], ids[0]]
    _, page = host.request("GET", "/api/commands?robot=list-1&limit=2")
    assert [r["id"] for r in page["results"]] == [ids[2], ids[1]] and page["next_before"] == ids[1]
    _, page = host.request("GET", f"/api/commands?robot=list-1&limit=2&before={page['next_before']}")
    assert [r["id"] for r in page["results"]] == [ids[0]] and page["next_before"] is None
    for query, code, word in (("limit=abc", 400, "limit"), ("limit=0", 400, "limit"), ("limit=201", 400, "limit"),
                              ("before=-3", 400, "before"), ("status=lost", 400, "status"),
                              ("robot=nobody", 404, "robot")):
        status, body = host.request("GET", f"/api/commands?{query}")
        assert status == code and word in body["error"], (query, body)
    assert host.request("GET", "/api/health", auth=False)[0] == 200


def test_a_gait_change_that_names_no_gait_asks_which(host, offline_robot):
    """换个步态 was no action: it is refused asking which of the three, with how to say it."""
    status, rec = host.request("POST", "/api/commands", {"text": "换个步态", "robot": offline_robot})
    assert status == 201 and rec["status"] == "rejected" and rec["command"]["needs"] == ["gait"]
    assert rec["reason"].startswith("换成哪种步态？3+3（最快）、2+4 或 1+5（最稳）") and "切换到2+4步态" in rec["reason"]


def test_asking_for_help_is_answered_with_what_to_say(host, offline_robot):
    status, rec = host.request("POST", "/api/commands", {"text": "你能做什么？", "robot": offline_robot})
    assert status == 201 and rec["status"] == "answered" and rec["actions"] == []
    assert "向前走1米" in rec["reason"] and "你在哪里" in rec["reason"]


def test_repeat_sends_the_last_sent_command_again(host):
    """重复 (再来一次) over REST: the robot's last command that had a plan, planned and queued again;
    with none yet, an answer that there is nothing to repeat."""
    from hostproc import manage

    manage(host.env, "add_robot", "repeat-1")
    status, rec = host.request("POST", "/api/commands", {"text": "重复", "robot": "repeat-1"})
    assert status == 201 and rec["status"] == "answered" and "没有可重复的指令" in rec["reason"]
    host.request("POST", "/api/commands", {"text": "你在哪里", "robot": "repeat-1"})      # answered: not sent
    _, first = host.request("POST", "/api/commands", {"text": "左转30度", "robot": "repeat-1"})
    host.request("POST", "/api/commands", {"text": "去a999", "robot": "repeat-1"})        # rejected: not sent
    status, again = host.request("POST", "/api/commands", {"text": "再来一次", "robot": "repeat-1"})
    assert status == 201 and again["status"] == "queued"
    assert again["id"] != first["id"] and again["command"]["actions"] == first["command"]["actions"]
    assert [a["type"] for a in again["plan"]["actions"]] == ["turn"]
    assert again["plan"]["actions"][0]["angle_deg"] == first["plan"]["actions"][0]["angle_deg"] == 30
    host.request("POST", "/api/robots/repeat-1/stop")


def test_a_correction_puts_right_the_command_before_and_cuts_it_short(host):
    """不对，是a306 after a refused 去a999 sends the walk to a306; 不对，是a307 while that one waits
    cancels it (its reason says by what) and sends the walk to a307. A bare 不对, a word the
    command before has no place for, and an order on a condition are answered, nothing stopped."""
    from hostproc import manage

    manage(host.env, "add_robot", "fix-1")

    def say(text):
        status, rec = host.request("POST", "/api/commands", {"text": text, "robot": "fix-1"})
        assert status == 201, rec
        return rec

    rec = say("不对，是a307")
    assert rec["status"] == "answered" and "没有可以更正的指令" in rec["reason"]
    assert say("去a999")["status"] == "rejected"
    first = say("不对，是a306")
    assert first["status"] == "queued" and first["command"]["text"] == "不对，是a306"
    assert [(a["verb"], a["target"]["name"]) for a in first["command"]["actions"]] == [("Move", "a306")]
    second = say("不对，是a307")
    assert second["status"] == "queued" and second["command"]["actions"][0]["target"]["name"] == "a307"
    _, cut = host.request("GET", f"/api/commands/{first['id']}")
    assert cut["status"] == "cancelled" and cut["reason"] == "已被更正：不对，是a307。corrected", cut
    rec = say("不对")
    assert rec["status"] == "answered" and "哪里不对" in rec["reason"] and "移动 a307" in rec["reason"]
    rec = say("不对，用右臂")
    assert rec["status"] == "answered" and "用右臂" in rec["reason"]
    assert host.request("GET", f"/api/commands/{second['id']}")[1]["status"] == "queued"     # not stopped
    say("如果a306有人就停下")
    rec = say("不对，是a305")
    assert rec["status"] == "answered" and "条件指令" in rec["reason"]
    host.request("POST", "/api/robots/fix-1/stop")


def test_it_is_the_thing_of_the_last_command_sent(host):
    """把它放进防爆罐 after 拿起包裹: 它 is the 包裹 (the Take had no object); per robot, and only once a
    command naming a thing was sent; a command naming its own thing keeps it (拿起易燃物然后把它…)."""
    from hostproc import manage

    manage(host.env, "add_robot", "it-1")
    manage(host.env, "add_robot", "it-2")
    _, rec = host.request("POST", "/api/commands", {"text": "把它剪断", "robot": "it-1"})
    assert rec["status"] == "rejected" and rec["command"]["needs"] == ["object"]
    _, took = host.request("POST", "/api/commands", {"text": "拿起包裹", "robot": "it-1"})
    assert took["status"] == "queued"
    status, rec = host.request("POST", "/api/commands", {"text": "把它放进防爆罐", "robot": "it-1"})
    assert status == 201 and rec["command"]["text"] == "把它放进防爆罐"
    assert [(a["verb"], a["object"]["name"]) for a in rec["command"]["actions"]] == [("Take", "包裹")]
    _, own = host.request("POST", "/api/commands", {"text": "拿起易燃物然后把它放进防爆罐", "robot": "it-1"})
    assert {a["object"]["name"] for a in own["command"]["actions"]} == {"易燃物"}
    _, other = host.request("POST", "/api/commands", {"text": "把它剪断", "robot": "it-2"})
    assert other["command"]["needs"] == ["object"]
    for rid in ("it-1", "it-2"):
        host.request("POST", f"/api/robots/{rid}/stop")


def test_again_turns_the_way_of_the_last_turn_sent(host):
    """再转一点 after 左转三十度 turns left a little (it was refused for its missing way), 转回来 turns
    right as far as the turn before it; per robot."""
    from hostproc import manage

    manage(host.env, "add_robot", "again-1")
    _, rec = host.request("POST", "/api/commands", {"text": "再转一点", "robot": "again-1"})
    assert rec["status"] == "rejected" and rec["command"]["needs"] == ["direction"]
    _, rec = host.request("POST", "/api/commands", {"text": "转回来", "robot": "again-1"})
    assert rec["status"] == "rejected" and "没有可以转回的转向" in rec["reason"]
    _, first = host.request("POST", "/api/commands", {"text": "左转三十度", "robot": "again-1"})
    assert first["status"] == "queued"
    _, more = host.request("POST", "/api/commands", {"text": "再转一点", "robot": "again-1"})
    assert more["status"] == "queued" and more["command"]["actions"][0]["direction"] == "left", more
    assert more["plan"]["actions"][0]["type"] == "turn" and more["plan"]["actions"][0]["angle_deg"] > 0
    _, first = host.request("POST", "/api/commands", {"text": "左转三十度", "robot": "again-1"})
    _, back = host.request("POST", "/api/commands", {"text": "转回来", "robot": "again-1"})    # the other way
    assert back["status"] == "queued" and [(a["verb"], a["direction"], a["angle_deg"]) for a in
                                           back["command"]["actions"]] == [("Turn", "right", 30)], back
    assert back["plan"]["actions"][0]["angle_deg"] == -first["plan"]["actions"][0]["angle_deg"]
    host.request("POST", "/api/robots/again-1/stop")


def test_a_whole_turn_is_not_asked_which_way(host, offline_robot):
    """原地转一圈, 转半圈: either way round ends facing the same way, so the host turns left rather
    than refuse them for a missing way; a quarter turn (转九十度) still asks."""
    for text, angle in (("原地转一圈", 360), ("转半圈", 180)):
        _, rec = host.request("POST", "/api/commands", {"text": text, "robot": offline_robot})
        assert rec["status"] == "queued", rec
        assert [(a["type"], a["angle_deg"]) for a in rec["plan"]["actions"]] == [("turn", angle)]
    _, rec = host.request("POST", "/api/commands", {"text": "转九十度", "robot": offline_robot})
    assert rec["status"] == "rejected" and rec["command"]["needs"] == ["direction"]
    host.request("POST", f"/api/robots/{offline_robot}/stop")


def test_a_route_question_to_nowhere_says_so(host, offline_robot):
    status, rec = host.request("POST", "/api/commands", {"text": "a999怎么走", "robot": offline_robot})
    assert status == 201
    assert rec["status"] == "rejected" and rec["plan"] is None and "a999" in rec["reason"]


def test_parse_alone_gives_the_command_and_for_a_condition_what_waits(host):
    """GET /api/parse: the Command and its brackets, sending nothing; for 如果发现爆炸物就剪断电线, the
    check a robot would be sent first and what waits on its look; a too long text is refused."""
    from urllib.parse import quote

    def host_get(path, auth=True):
        return host.request("GET", path, auth=auth)

    status, got = host_get(f"/api/parse?text={quote('向前走1米')}")
    assert status == 200 and got["command"]["actions"][0]["verb"] == "Move" and got["condition"] is None
    assert got["brackets"].startswith("[['Move'")
    status, got = host_get(f"/api/parse?text={quote('如果发现爆炸物就剪断电线,否则后退')}")
    assert status == 200 and got["condition"] == {"check": "看看有没有爆炸物", "thing": "爆炸物", "then": "剪断电线",
                                                  "absent": False, "otherwise": "后退"}
    status, got = host_get(f"/api/parse?text={quote('前' * 2000)}")
    assert status == 413 and got["error"]
    status, _ = host_get("/api/parse?text=x", auth=False)
    assert status == 401


def test_commands_planned_after_a_step_that_failed_are_planned_again_in_order(host):
    """Over the link, as the agent speaks it: 向前走两米, then 左转30度 and 去a306 said while it runs.
    Each later plan names the action it was planned to follow (``after``). The walk fails half a
    metre on and the agent cancels the two that follow it (link.REPLAN). The host plans them again,
    from the pose the robot reports, in the order they were said: the turn from the robot as it is,
    and the route after the new turn, from where the robot stopped. 放下可疑包裹 after a failed
    拿起可疑包裹 cannot be planned holding nothing: it is cancelled, saying why."""
    from hostproc import manage

    token = manage(host.env, "add_robot", "link-1")
    start = {"x": 7.0, "y": 8.0, "z": 0.12, "yaw": 0.0}

    async def go():
        async with connect(host.ws + "/ws/robot/") as ws:
            await ws.send(json.dumps({"type": "hello", "robot": "link-1", "token": token, "boot": "b1",
                                      "protocol": link.PROTOCOL_VERSION, "held": [], "last_done": None}))
            assert json.loads(await ws.recv())["type"] == "welcome"
            await ws.send(json.dumps({"type": "telemetry", "telemetry": {"pose": start, "floor": 3}}))
            plans = []

            async def next_plan():
                while True:
                    msg = json.loads(await asyncio.wait_for(ws.recv(), timeout=20))
                    if msg["type"] == "plan":
                        await ws.send(json.dumps({"type": "ack", "ack": msg["seq"],
                                                  "actions": [a["id"] for a in msg["plan"]["actions"]]}))
                        plans.append(msg["plan"])
                        return msg["plan"]

            async def report(aid, status, result=None):
                await ws.send(json.dumps({"type": "report", "action_id": aid, "status": status,
                                          "progress": None, "result": result}))

            async def say(text):
                status, rec = await asyncio.to_thread(host.request, "POST", "/api/commands",
                                                      {"text": text, "robot": "link-1"})
                assert status == 201 and rec["plan"], rec
                return rec, await next_plan()

            walk_rec, walk = await say("向前走两米")
            turn_rec, turn = await say("左转30度")
            go_rec, route = await say("去a306")
            assert "after" not in walk and turn["after"] == walk["actions"][-1]["id"]
            assert route["after"] == turn["actions"][-1]["id"]
            stopped = {**start, "x": 7.5}
            await ws.send(json.dumps({"type": "telemetry", "telemetry": {"pose": stopped, "floor": 3}}))
            await report(walk["actions"][0]["id"], "running")
            await report(walk["actions"][0]["id"], "failed", {"status": "failed", "reason": "walked 0.5 m of 2.0 m",
                                                              "pose": stopped})
            for a in turn["actions"] + route["actions"]:
                await report(a["id"], "cancelled", {"status": "cancelled", "reason": link.REPLAN})
            turn2, route2 = await next_plan(), await next_plan()

            take_rec, take = await say("拿起可疑包裹")
            down_rec, down = await say("放下可疑包裹")
            for a in route2["actions"] + turn2["actions"]:
                await report(a["id"], "done", {"status": "done"})
            assert down["after"] == take["actions"][-1]["id"]
            await report(take["actions"][0]["id"], "failed", {"status": "failed", "reason": "walked 0.1 m of 9.0 m"})
            for a in take["actions"][1:]:
                await report(a["id"], "cancelled", {"status": "cancelled", "reason": "an earlier step failed"})
            for a in down["actions"]:
                await report(a["id"], "cancelled", {"status": "cancelled", "reason": link.REPLAN})
            await asyncio.sleep(1.0)
            return walk_rec, turn_rec, go_rec, turn, route, turn2, route2, down_rec

    walk_rec, turn_rec, go_rec, turn, route, turn2, route2, down_rec = asyncio.run(go())
    assert turn2["id"] != turn["id"] and "after" not in turn2, turn2
    assert [a["type"] for a in turn2["actions"]] == ["turn"] and turn2["actions"][0]["angle_deg"] == 30
    assert route2["id"] != route["id"] and route2["after"] == turn2["actions"][-1]["id"], route2
    first = route2["actions"][0]["waypoints"][0]
    assert math.hypot(first[0] - 7.5, first[1] - 8.0) < 0.5, first         # from where the walk stopped
    recs = [host.request("GET", f"/api/commands/{r['id']}")[1] for r in (walk_rec, turn_rec, go_rec)]
    assert [r["status"] for r in recs] == ["failed", "done", "done"], recs
    assert recs[2]["plan"]["id"] == route2["id"] and "重新规划" in recs[2]["reason"]
    down = host.request("GET", f"/api/commands/{down_rec['id']}")[1]
    assert down["status"] == "cancelled" and "前面的动作没有完成，从机器人现在的位置无法执行" in down["reason"], down


def test_a_blocked_route_report_with_bad_points_stores_nothing_and_the_link_goes_on(host):
    """A report with a number no JSON column takes (1e999, inf: it broke the link with a database
    error) is refused with an error, and the link goes on. A failed route whose ``blocked`` holds
    no usable point (text, a bare number, a floor that is no number) is stored as reported and puts
    nothing on the map. An unknown blockage is a 404."""
    from hostproc import manage

    token = manage(host.env, "add_robot", "bad-block-1")
    before = host.request("GET", "/api/blockages?all=1")[1]["results"]

    async def go():
        async with connect(host.ws + "/ws/robot/") as ws:
            await _say_hello(ws, "bad-block-1", token)
            status, rec = await asyncio.to_thread(host.request, "POST", "/api/commands",
                                                  {"text": "去a302门口", "robot": "bad-block-1"})
            assert status == 201 and rec["plan"], rec
            aid = rec["plan"]["actions"][0]["id"]
            for n, blocked in enumerate([{"floor": 3, "points": [["a", 1], [float("nan"), 2], 7]},
                                         {"floor": "3", "points": [[9.6, 7.7]]}, "rubble", [[9.6, 7.7]]]):
                await ws.send(json.dumps({"type": "report", "seq": n + 1, "action_id": aid, "status": "failed",
                                          "result": {"status": "failed", "reason": "blocked: no headway for 6 s",
                                                     "blocked": blocked}}).replace("NaN", "1e999"))
            answers = []
            while len(answers) < 4:
                msg = json.loads(await asyncio.wait_for(ws.recv(), timeout=10))
                if msg["type"] in ("ack", "error"):
                    answers.append(msg)
            # the first is refused whole (1e999 is no finite number); the others are taken
            assert answers[0]["type"] == "error" and "out of range" in answers[0]["reason"], answers
            assert [m["type"] for m in answers[1:]] == ["ack"] * 3, answers
            return rec

    rec = asyncio.run(go())
    assert host.request("GET", f"/api/commands/{rec['id']}")[1]["status"] == "failed"
    assert host.request("GET", "/api/blockages?all=1")[1]["results"] == before
    assert host.request("DELETE", "/api/blockages/987654")[0] == 404
    assert host.request("GET", "/api/health", auth=False)[0] == 200


def test_the_operator_says_the_way_is_clear_and_the_blockages_there_are_cleared(host):
    """路通了 clears the blockages within 3 m of the robot, a302门口的路通了 those at that place (on
    the floor said), 清除所有障碍记录 every one; with several elsewhere and none near, 路通了 clears
    none and says where they are, and with only one it clears that one. Each is answered, the robot
    is sent nothing, and the map's blockages follow."""
    from hostproc import manage

    token = manage(host.env, "add_robot", "clear-way-1")

    def say(text):
        status, rec = host.request("POST", "/api/commands", {"text": text, "robot": "clear-way-1"})
        assert status == 201, rec
        return rec

    def open_ids():
        return {b["id"] for b in host.request("GET", "/api/blockages")[1]["results"]}

    async def go():
        async with connect(host.ws + "/ws/robot/") as ws:
            await _say_hello(ws, "clear-way-1", token, (8.0, 8.0))
            seq = iter(range(1, 100))

            async def block(points):
                """A blockage as a robot reports one: a step failed, with what its rays met."""
                had = await asyncio.to_thread(open_ids)
                rec = await asyncio.to_thread(say, "左转30度")
                assert rec["plan"], (rec["status"], rec["reason"])
                await ws.send(json.dumps({"type": "report", "seq": next(seq), "action_id": rec["plan"]["actions"][0]["id"],
                                          "status": "failed",
                                          "result": {"status": "failed", "reason": "blocked: no headway for 6 s",
                                                     "blocked": {"floor": 3, "points": points}}}))
                for _ in range(100):
                    new = await asyncio.to_thread(open_ids) - had
                    if new:
                        return new.pop()
                    await asyncio.sleep(0.1)
                raise AssertionError(f"no blockage stored for {points}")

            def said(text):
                return asyncio.to_thread(say, text)

            ids = {"near": await block([[9.0, 8.0], [9.0, 8.2]]), "door": await block([[15.6, 8.2], [15.7, 8.3]]),
                   "far": await block([[30.0, 8.0]]), "farther": await block([[40.0, 8.1]]),
                   "twin": await block([[40.6, 8.1]])}
            recs = {"list": await said("地图上有哪些障碍")}
            recs.update({"near": await said("路通了"), "door": await said("a302门口的障碍物搬走了"),
                    "unknown": await said("a399门口的路通了")})
            left_open = await asyncio.to_thread(open_ids)
            recs["elsewhere"] = await said("前面的路通了")
            recs["floor"] = await said("3楼a308门口的路通了")
            recs["all"] = await said("清除所有障碍记录")
            recs["none"] = await said("路通了")
            recs["list_none"] = await said("哪里有障碍")
            ids["alone"] = await block([[45.0, 8.0]])
            recs["alone"] = await said("路通了")
            return ids, recs, left_open

    try:
        ids, recs, left_open = asyncio.run(go())
    finally:
        for b in host.request("GET", "/api/blockages")[1]["results"]:
            host.request("DELETE", f"/api/blockages/{b['id']}")
    for rec in recs.values():
        assert rec["status"] == "answered" and not rec.get("plan"), rec
    why = {k: r["reason"] for k, r in recs.items()}
    # 地图上有哪些障碍: every one, the nearest first, who met it and how far it is from the robot
    assert why["list"].startswith("地图上记录了 5 处障碍：3楼 走廊（x 9.0 m"), why
    assert "y 8.1 m），clear-way-1 刚才遇到，离机器人约 1 米；" in why["list"] and "路线会绕开它们" in why["list"], why
    assert why["list"].index("x 15.") < why["list"].index("x 30.0 m") < why["list"].index("x 40.0 m"), why
    assert why["list_none"] == "地图上没有记录的障碍：路线可以走地图上所有的路", why
    assert why["near"].startswith("已清除 1 处障碍记录：3楼 走廊（x 9.0 m") and "还有 4 处" in why["near"], why
    assert why["door"].startswith("已清除 1 处障碍记录：3楼 a302门口") and "还有 3 处" in why["door"], why
    assert "不知道「a399门口」" in why["unknown"] and "没有清除" in why["unknown"], why
    assert left_open == {ids["far"], ids["farther"], ids["twin"]}, (left_open, ids)
    assert "附近 3 米内没有记录的障碍，没有清除" in why["elsewhere"] and "x 30.0 m" in why["elsewhere"], why
    assert "说「a308门口的路通了」" in why["elsewhere"], why
    assert why["floor"].startswith("已清除 1 处障碍记录：3楼 a308门口") and "还有 2 处" in why["floor"], why
    assert why["all"].startswith("已清除 2 处障碍记录：") and "还有" not in why["all"], why
    assert why["none"] == "地图上没有记录的障碍，没有要清除的", why
    assert why["alone"].startswith("已清除 1 处障碍记录：3楼") and "x 45.0 m" in why["alone"], why
    every = {b["id"]: b for b in host.request("GET", "/api/blockages?all=1")[1]["results"]}
    assert all(every[i]["cleared"] for i in ids.values()) and not open_ids() & set(ids.values())


def test_plans_carry_the_blockages_to_watch_and_those_seen_gone_are_cleared(host):
    """Each plan message carries the blockages on the map (``watch``: id, floor, points) for the
    robot to look at on its way; a report whose result lists one in ``seen_clear`` clears it
    (unknown ids and ones that are no number are left alone, and the link goes on)."""
    from hostproc import manage

    token = manage(host.env, "add_robot", "watch-1")

    async def go():
        async with connect(host.ws + "/ws/robot/") as ws:
            await _say_hello(ws, "watch-1", token)

            def plan_of(text):
                return _plan_sent(host, ws, "watch-1", text)

            rec, msg = await plan_of("左转30度")
            aid = rec["plan"]["actions"][0]["id"]
            await ws.send(json.dumps({"type": "report", "seq": 1, "action_id": aid, "status": "failed",
                                      "result": {"status": "failed", "reason": "blocked: no headway for 6 s",
                                                 "blocked": {"floor": 3, "points": [[20.0, 8.0], [20.0, 8.2]]}}}))
            stored = None
            for _ in range(100):
                stored = next((b for b in (await asyncio.to_thread(host.request, "GET", "/api/blockages"))[1]["results"]
                               if b["interaction"] == rec["id"]), None)
                if stored:
                    break
                await asyncio.sleep(0.1)
            assert stored, "no blockage stored"
            rec2, msg2 = await plan_of("右转30度")
            watched = {b["id"]: b for b in msg2["watch"]}
            assert watched[stored["id"]] == {"id": stored["id"], "floor": 3, "points": [[20.0, 8.0], [20.0, 8.2]]}
            assert stored["id"] not in {b["id"] for b in msg["watch"]}       # not yet, when the first was sent
            await ws.send(json.dumps({"type": "report", "seq": 2, "action_id": rec2["plan"]["actions"][0]["id"],
                                      "status": "done", "result": {"status": "done",
                                                                   "seen_clear": [stored["id"], 987654, "x", True]}}))
            for _ in range(100):
                left = (await asyncio.to_thread(host.request, "GET", "/api/blockages"))[1]["results"]
                if stored["id"] not in {b["id"] for b in left}:
                    break
                await asyncio.sleep(0.1)
            return stored, rec2

    stored, rec2 = asyncio.run(go())
    every = {b["id"]: b for b in host.request("GET", "/api/blockages?all=1")[1]["results"]}
    assert every[stored["id"]]["cleared"], every[stored["id"]]
    assert host.request("GET", f"/api/commands/{rec2['id']}")[1]["status"] == "done"
    assert host.request("GET", "/api/health", auth=False)[0] == 200


def test_asking_whether_the_way_is_open_is_answered_from_the_map(host):
    """前面的路通吗: how far the robot could walk straight ahead on the map, and what comes after,
    a blockage robots met (where it is) or the map's walls; facing a wall, that it cannot. 去a301门口
    的路通吗 is the route, said to be open; 去a302门口的路通吗, beyond a blockage across the corridor,
    that there is none. Nothing is sent for any of them."""
    from hostproc import manage

    token = manage(host.env, "add_robot", "ahead-1")

    def say(text):
        status, rec = host.request("POST", "/api/commands", {"text": text, "robot": "ahead-1"})
        assert status == 201 and not rec["actions"], rec       # nothing sent
        return rec["status"], rec["reason"]

    async def go():
        async with connect(host.ws + "/ws/robot/") as ws:
            await _say_hello(ws, "ahead-1", token)

            async def at(x, y, yaw):
                await ws.send(json.dumps({"type": "telemetry", "telemetry": {
                    "pose": {"x": x, "y": y, "yaw": yaw}, "floor": 3}}))
                await asyncio.sleep(0.3)

            await at(8.0, 8.0, 0.0)
            clear = await asyncio.to_thread(say, "前面的路通吗")
            status, rec = await asyncio.to_thread(host.request, "POST", "/api/commands",
                                                  {"text": "左转30度", "robot": "ahead-1"})
            await ws.send(json.dumps({"type": "report", "seq": 1, "action_id": rec["plan"]["actions"][0]["id"],
                                      "status": "failed", "result": {
                                          "status": "failed", "reason": "blocked: no headway for 6 s",
                                          "blocked": {"floor": 3, "points": [[12.0, 7.7 + 0.1 * k] for k in range(7)]}}}))
            for _ in range(100):
                if (await asyncio.to_thread(host.request, "GET", "/api/blockages"))[1]["results"]:
                    break
                await asyncio.sleep(0.1)
            blocked = await asyncio.to_thread(say, "前方有障碍吗")
            door = await asyncio.to_thread(say, "去a301门口的路通吗")
            beyond = await asyncio.to_thread(say, "去a302门口的路通吗")
            await at(7.0, 8.6, 90.0)
            wall = await asyncio.to_thread(say, "这条路走得通吗")
            return clear, blocked, door, beyond, wall

    try:
        clear, blocked, door, beyond, wall = asyncio.run(go())
    finally:
        for b in host.request("GET", "/api/blockages")[1]["results"]:
            host.request("DELETE", f"/api/blockages/{b['id']}")
    for status, _ in (clear, blocked, door, wall):
        assert status == "answered"
    m = re.match(r"前方约 (\d+\.\d) 米可以走，再往前是墙或地图上的障碍物", clear[1])
    assert m and float(m.group(1)) > 10, clear
    m = re.match(r"前方约 (\d+\.\d) 米可以走，再往前是记录的障碍：3楼 \S+（x 12\.0 m", blocked[1])
    assert m and 3.0 < float(m.group(1)) < 4.0, blocked
    assert door[1].startswith("能走通：路线 "), door
    assert beyond[1].startswith("无法到达a302门口"), beyond
    assert wall[1].startswith("前方走不通：") and "墙" in wall[1], wall


def test_a_round_of_looks_ends_done_with_what_each_look_found_by_place(host):
    """检查a301和a302有没有危险品: a look that finds nothing is the round's answer, not its failure:
    the record stays running after it and ends done, its reason what each look found where
    (it was failed, with "视野里没有危险品" once per room). A round stopped part way says what the
    looks so far found; a single look that finds nothing still fails (tests/e2e)."""
    from hostproc import manage

    token = manage(host.env, "add_robot", "round-1")

    def record(rid):
        return host.request("GET", f"/api/commands/{rid}")[1]

    async def go():
        async with connect(host.ws + "/ws/robot/") as ws:
            await _say_hello(ws, "round-1", token, (8.0, 8.0))
            seq = iter(range(1, 1000))

            async def plan_of(text):
                return (await _plan_sent(host, ws, "round-1", text))[0]

            async def report(action, status, result):
                await ws.send(json.dumps({"type": "report", "seq": next(seq), "action_id": action["id"],
                                          "status": status, "result": {"status": status, **result}}))

            async def settled(rid, want):
                for _ in range(100):
                    rec = await asyncio.to_thread(record, rid)
                    if rec["status"] == want:
                        return rec
                    await asyncio.sleep(0.05)
                raise AssertionError(f"record {rid} is {rec['status']}, not {want}")

            rec = await plan_of("检查a301和a302有没有危险品")
            looks = [a for a in rec["plan"]["actions"] if a["type"] == "observe"]
            assert len(looks) == 2, rec["plan"]
            middle = None
            for a in rec["plan"]["actions"]:
                if a is looks[0]:
                    await report(a, "failed", {"reason": "no 危险品 in view", "object": "危险品", "found": False,
                                               "detections": [], "matches": []})
                    middle = await settled(rec["id"], "running")
                elif a is looks[1]:
                    thing = {"object": "危险品", "position": [17.0, 4.0, 0.2]}
                    await report(a, "done", {"reason": None, "object": "危险品", "found": True,
                                             "detections": [thing], "matches": [thing]})
                else:
                    await report(a, "done", {"reason": None})
            done = await settled(rec["id"], "done")

            tour = await plan_of("检查所有房间")
            acts = tour["plan"]["actions"]
            seen = 0
            for a in acts:
                if seen == 2:
                    await report(a, "stopped" if a["type"] == "follow_path" else "cancelled", {"reason": "stop requested"})
                    continue
                if a["type"] == "observe":
                    seen += 1
                    await report(a, "done", {"reason": None, "object": None, "found": seen == 1,
                                             "detections": [{"object": "桌子"}, {"object": "箱子"}] if seen == 1 else []})
                else:
                    await report(a, "done", {"reason": None})
            stopped = await settled(tour["id"], "cancelled")
            return middle, done, stopped

    middle, done, stopped = asyncio.run(go())
    assert middle["reason"] is None, middle
    assert done["reason"] == "侦察结果（2 处）：a302 发现危险品；a301 没有发现危险品", done["reason"]
    assert stopped["reason"].startswith("stopped；侦察结果（2 处）："), stopped["reason"]
    assert " 看到桌子、箱子；" in stopped["reason"] and stopped["reason"].endswith(" 没有看到东西"), stopped["reason"]
