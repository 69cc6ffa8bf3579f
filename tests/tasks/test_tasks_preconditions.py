"""The steps the operator leaves out, and what the planner must refuse with a reason."""
import math

import pytest
from helpers_tasks import act, cmd, in_front_of, kinds, lifted, obj, place

from planning.tasks import PlanningError, plan
from planning.world import load_world

SPEC_PARAMS = {
    "walk": {"heading_deg", "distance_m", "speed_mm_s", "gait"}, "turn": {"angle_deg", "gait"},
    "set_gait": {"gait"}, "body_height": {"level"}, "body_rotate": {"angle_deg"},
    "limb_lift": {"limb"}, "limb_lower": {"limb"}, "limb_reach": {"limb", "x", "y", "z"},
    "tool": {"tool", "op"}, "observe": {"object"}, "follow_path": {"waypoints", "speed_mm_s", "gait"},
    "wait": {"duration_s"}, "stop": set(), "set_speed": {"speed_mm_s"},
}


@pytest.fixture(scope="module")
def world():
    return load_world()


def actions(c, state=None, world=None):
    return plan(c, state, world).to_json()["actions"]


def refused(c, state=None, world=None) -> PlanningError:
    with pytest.raises(PlanningError) as err:
        plan(c, state, world)
    assert str(err.value)
    return err.value


# ---- inserted steps ---------------------------------------------------------------------------

def test_cut_out_of_reach_approaches_first_with_all_legs_down(world):
    got = actions(cmd(act("Cut", object=obj("电线"))), None, world)
    ks = [a["type"] for a in got]
    assert ks[0] == "follow_path" and ks.index("limb_lift") > max(
        k for k, t in enumerate(ks) if t in ("follow_path", "walk", "turn"))
    assert all(a["gait"] == "3+3" for a in got if a["type"] in ("follow_path", "walk", "turn"))
    assert {a["source"] for a in got} == {0}


def test_cut_when_already_prepared_only_reaches_and_cuts(world):
    st = dict(in_front_of(world, "电线", floor=3), **lifted("right_limb", tools={"scissors": "open"}))
    assert kinds(plan(cmd(act("Cut", object=obj("电线"))), st, world)) == ["limb_reach", "tool"]


def test_a_lifted_limb_walks_in_the_wave_gait_without_a_change():
    (a,) = actions(cmd(act("Move", direction="forward", distance={"m": 1})), lifted("left_limb"))
    assert a["gait"] == "1+5"


def test_walking_with_the_speculum_out_pulls_it_in_first():
    st = lifted("right_limb", tools={"speculum": "extended"})
    got = actions(cmd(act("Move", direction="forward", distance={"m": 1})), st)
    assert [(a["type"], a.get("op")) for a in got] == [("tool", "retract"), ("walk", None)]


def test_put_down_what_the_clamp_holds_releases_it_then_restores_the_limb():
    st = lifted("left_limb", holding="可疑包裹")
    got = actions(cmd(act("PutDown", use="left_limb")), st)
    assert [(a["type"], a.get("op") or a.get("limb") or a.get("gait")) for a in got] == [
        ("limb_reach", "left_limb"), ("tool", "open"), ("tool", "close"),
        ("limb_lower", "left_limb"), ("set_gait", "3+3")]
    assert got[0]["z"] < 0       # set down on the ground


def test_put_down_returns_to_the_gait_the_operator_chose():
    got = actions(cmd(act("Change", gait="2+4"), act("PutUp", use="left_limb"),
                      act("Move", direction="forward"), act("PutDown", use="left_limb"),
                      act("Move", direction="forward")))
    assert [(a["type"], a.get("gait")) for a in got] == [
        ("set_gait", "2+4"), ("set_gait", "1+5"), ("limb_lift", None), ("walk", "1+5"),
        ("limb_lower", None), ("set_gait", "2+4"), ("walk", "2+4")]


def test_clamp_then_cut_the_same_wire(world):
    st = in_front_of(world, "电线", floor=3)
    got = actions(cmd(act("Clamp", object=obj("电线")), act("Cut", object=obj("电线"))), st, world)
    lifts = [a["limb"] for a in got if a["type"] == "limb_lift"]
    assert lifts == ["left_limb", "right_limb"]
    assert [a["source"] for a in got] == sorted(a["source"] for a in got)


def test_three_verbs_with_preconditions(world):
    c = cmd(act("Move", target=place("a309")), act("Cut", object=obj("电线")),
            act("TakeBack", use="scissors"))
    got = actions(c, None, world)
    assert got[0]["type"] == "follow_path" and got[0]["source"] == 0
    assert [a["type"] for a in got][-2:] == ["limb_lower", "set_gait"] and got[-1]["gait"] == "3+3"


def test_action_params_are_exactly_those_of_robot_md(world):
    c = cmd(act("Move", target=place("a309")), act("Cut", object=obj("电线")),
            act("Observe", object=obj("电线")), act("Keep", duration_s=1),
            act("TakeBack", use="scissors"), act("Turn", use="body", angle_deg=5, direction="left"),
            act("PutDown", use="body"), act("IncreaseSpeed"), act("Stop"))
    p = plan(c, None, world).to_json()
    ids = [a["id"] for a in p["actions"]]
    assert len(set(ids)) == len(ids) and all(i.startswith(p["id"] + "-") for i in ids)
    for a in p["actions"]:
        extra = set(a) - {"id", "type", "source", "estimate_s"}
        assert extra == SPEC_PARAMS[a["type"]], a
    assert p["estimate_s"] == pytest.approx(sum(a["estimate_s"] for a in p["actions"]), abs=0.05)
    assert p["text"]


def test_a_reach_on_a_thing_names_its_map_point_for_the_agent(world):
    """拿起可疑包裹: the reach for the parcel keeps spec/robot.md's params, and the plan's ``aims``
    give the map point its x and y were worked out for (robotsim.link), which is on the parcel;
    a reach to a point of the body's own (抬起左臂 then 左臂向前伸) has none."""
    from interaction.language import parse

    parcel = next(o for o in world.objects if o["name"] == "可疑包裹" and o["place"] == "a302")
    st = {"pose": {"x": parcel["x"] - 0.8, "y": parcel["y"], "z": 0, "yaw": 0.0}, "floor": 3}
    p = plan(parse("拿起可疑包裹").to_json(), st, world).to_json()
    reaches = {a["id"]: a for a in p["actions"] if a["type"] == "limb_reach"}
    assert p["aims"] and set(p["aims"]) <= set(reaches), p
    (aid, (ax, ay)), *_ = p["aims"].items()
    hx, hy = (s / 2 for s in parcel["size"][:2])
    assert abs(ax - parcel["x"]) <= hx + 0.01 and abs(ay - parcel["y"]) <= hy + 0.01, (ax, ay, parcel)
    assert set(reaches[aid]) - {"id", "type", "source", "estimate_s"} == SPEC_PARAMS["limb_reach"]
    lifted = {"gait": "1+5", "limbs": {"left_limb": "lifted", "right_limb": "down"}}
    assert "aims" not in plan(cmd(act("Stretch", use="left_limb")), lifted, world).to_json()


# ---- reasons ----------------------------------------------------------------------------------

def test_unknown_place(world):
    e = refused(cmd(act("Move", target=place("a999"))), None, world)
    assert e.reason == "unknown_place" and "a999" in e.detail and e.source == 0


def test_object_not_found(world):
    e = refused(cmd(act("Cut", object=obj("钢筋"))), None, world)
    assert e.reason == "object_not_found" and "钢筋" in e.detail


def test_object_on_the_wrong_side_is_not_found(world):
    st = {"pose": {"x": 7.0, "y": 8.0, "z": 0, "yaw": 0.0}, "floor": 3}   # 电线 of a309 lies to the right
    assert actions(cmd(act("Cut", object=obj("电线", dir="right"))), st, world)
    e = refused(cmd(act("Cut", object=obj("电线", dir="left"))), st, world)
    assert e.reason == "object_not_found" and "no 电线 on the left" in e.detail      # the side is why
    assert "on the" not in refused(cmd(act("Cut", object=obj("钢筋", dir="left"))), st, world).detail


def test_object_not_at_the_place_or_thing_said(world):
    """把a305的包裹拿起来, 把桌子上的包裹拿起来: the world's 包裹 lie elsewhere, and the error says so;
    a place the world does not know is the error itself (把a999的包裹拿起来)."""
    def at(name, kind="indoor", relation="in"):
        return {"name": name, "kind": kind, "relation": relation, "in": [], "dir": None}

    assert actions(cmd(act("PickUp", object=obj("包裹", at=at("a302")))), None, world)
    for where, kind, relation in (("a305", "indoor", "in"), ("桌子", "object", "on")):    # 桌子上的, as parsed
        e = refused(cmd(act("PickUp", object=obj("包裹", at=at(where, kind, relation)))), None, world)
        assert e.reason == "object_not_found" and f"no 包裹 at {where}: the world's 包裹 are elsewhere" in e.detail
    e = refused(cmd(act("PickUp", object=obj("包裹", at=at("a999")))), None, world)
    assert (e.reason, e.source) == ("unknown_place", 0) and "a999" in e.detail


def test_a_thing_of_no_kind_is_the_nearest_on_the_side_pointed_at(world):
    """把那个东西拿起来 + 1Right: 东西 names any object but furniture, the side filters it (the wire
    of a309 lies right of the start, the parcel of a302 left)."""
    wire = next(o for o in world.objects if o["name"] == "电线" and o["floor"] == 3)
    parcel = next(o for o in world.objects if o["name"] == "可疑包裹" and o["floor"] == 3)
    for side, o in (("right", wire), ("left", parcel)):
        got = actions(cmd(act("PickUp", object=obj("东西", dir=side))), None, world)
        end = [a for a in got if a["type"] == "follow_path"][-1]["waypoints"][-1]
        assert math.hypot(end[0] - o["x"], end[1] - o["y"]) < 1.0, (side, end)


def test_limb_busy(world):
    st = lifted("left_limb", holding="可疑包裹")
    e = refused(cmd(act("Clamp", object=obj("电线"))), st, world)
    assert e.reason == "limb_busy" and "可疑包裹" in e.detail


def test_speed_over_the_limit():
    e = refused(cmd(act("Move", direction="forward", speed={"mm_s": 250})))
    assert e.reason == "speed_over_limit" and "250" in e.detail
    assert refused(cmd(act("IncreaseSpeedTo", speed={"mm_s": 300}))).reason == "speed_over_limit"
    assert refused(cmd(act("IncreaseSpeed")), {"speed_mm_s": 200}).reason == "at_speed_limit"


def test_needs_not_empty():
    e = refused(cmd(act("Move"), needs=["direction"]))
    assert e.reason == "needs" and "direction" in e.detail


def test_no_action_and_unknown_verb():
    assert refused(cmd()).reason == "no_action"
    assert refused(cmd(act("Fly"))).reason == "unknown_verb"


def test_unstable_gait_with_a_lifted_limb():
    e = refused(cmd(act("Move", direction="forward", gait="3+3")), lifted("left_limb"))
    assert e.reason == "unstable_gait"
    e = refused(cmd(act("PutUp", use="right_limb"), act("Change", gait="2+4")))
    assert e.reason == "unstable_gait" and e.source == 1


def test_a_late_failure_gives_no_partial_plan(world):
    e = refused(cmd(act("Move", direction="forward"), act("Turn", direction="left"),
                    act("Cut", object=obj("钢筋"))), None, world)
    assert e.source == 2


def test_other_reasons():
    assert refused(cmd(act("PutUp", use="leg_5"))).reason == "leg_not_liftable"
    assert refused(cmd(act("Turn", use="body", angle_deg=30, direction="left"))).reason == "rotate_over_limit"
    assert refused(cmd(act("Cut", object=None))).reason == "missing"
    assert refused(cmd(act("Move", direction="up", distance={"m": 1}))).reason == "bad_direction"
    assert refused(cmd(act("PutDown", object=obj("箱子")))).reason in ("not_holding", "object_not_found")


def test_planning_error_serialises():
    e = refused(cmd(act("Move", direction="forward", speed={"mm_s": 250})))
    assert e.to_json() == {"error": "PlanningError", "reason": "speed_over_limit", "detail": e.detail,
                           "zh": "第1步（移动）：速度 250 mm/s 超过上限 200 mm/s", "source": 0}


@pytest.mark.parametrize("c, zh", [
    (cmd(act("Move", target=place("a999"))), "第1步（移动）：不认识的地点：a999（房间有 a301–a310、a501–a510）"),
    (cmd(act("Cut", object=obj("电线", dir="left"))), "第1步（剪断）：左边没有电线：电线在机器人的其他方向"),
    (cmd(act("Turn", direction="left"), act("Clamp")), "第2步（夹住）：指令没有说明对象"),
    (cmd(act("Move", direction="forward"), needs=["direction"]), "指令不完整：缺少方向"),
])
def test_a_refusal_says_why_in_chinese_too(world, c, zh):
    """The operator reads the reason in Chinese first: the step at fault, counted from 1, the verb
    in words, the reason with its codes in words; the English sentence follows."""
    st = {"pose": {"x": 7.0, "y": 8.0, "z": 0, "yaw": 0.0}, "floor": 3}
    e = refused(c, st, world)
    assert e.zh == zh and e.text == f"{zh}。{e.detail}"


def test_walking_speed_follows_the_legs_down():
    both = {"gait": "1+5", "limbs": {"left_limb": "lifted", "right_limb": "lifted"}}
    (a,) = actions(cmd(act("Move", direction="forward", distance={"m": 0.1})), both)
    assert (a["gait"], a["speed_mm_s"]) == ("1+5", 10)          # the crawl on four legs
    (a,) = actions(cmd(act("Move", direction="forward")), lifted("left_limb", speed_mm_s=150))
    assert a["speed_mm_s"] == 100                               # five legs: as fast as they allow
    e = refused(cmd(act("Move", direction="forward", speed={"level": "fast"})), lifted("left_limb"))
    assert e.reason == "speed_over_stance" and "150" in e.detail


def test_an_object_is_looked_for_where_the_robot_was_sent(world):
    c = cmd(act("Move", target=place("a506")), act("Cut", object=obj("电线")))
    got = actions(c, None, world)
    assert got[0]["waypoints"][-1][2] == 5
    assert all(a["waypoints"][-1][2] == 5 for a in got if a["type"] == "follow_path")


def test_what_each_limb_reaches(world):
    from planning.tasks.facts import limbs_reaching

    o = next(o for o in world.objects if o["name"] == "可疑包裹" and o["floor"] == 3)
    # the robot faces north, south of the parcel, shifted east until only the left limb reaches it
    state = None
    for k in range(1, 60):
        st = {"pose": {"x": o["x"] + 0.01 * k, "y": o["y"] - 0.15 - 0.37, "z": 0.0, "yaw": 90.0},
              "floor": 3}
        if limbs_reaching(st, o) == ["left_limb"]:
            state = st
            break
    assert state is not None
    clamp = actions(cmd(act("Clamp", object=obj("可疑包裹"))), state, world)
    assert not any(a["type"] in ("walk", "turn", "follow_path") for a in clamp)
    cut = actions(cmd(act("Cut", object=obj("可疑包裹"))), state, world)
    assert [a["type"] for a in cut][0] in ("walk", "turn")       # the right limb must be brought up


def test_put_down_the_held_thing_by_a_shorter_name():
    got = actions(cmd(act("PutDown", object=obj("包裹"))), lifted("left_limb", holding="可疑包裹"))
    assert [a["type"] for a in got][:2] == ["limb_reach", "tool"] and got[-1]["type"] == "set_gait"


def test_telemetry_crawl_is_the_plans_wave_gait():
    both = {"gait": "crawl", "limbs": {"left_limb": "lifted", "right_limb": "lifted"}}
    (a,) = actions(cmd(act("Move", direction="forward", distance={"m": 0.1})), both)
    assert a["gait"] == "1+5"


def test_a_limb_lifted_for_work_goes_down_before_four_leg_travel(world):
    c = cmd(act("Clamp", object=obj("电线")), act("Cut", object=obj("电线")),
            act("Take", object=obj("电线"), target=place("防爆罐", kind="object", relation="into")))
    got = actions(c, in_front_of(world, "电线", floor=3), world)
    ks = [(a["type"], a.get("limb")) for a in got]
    lower = ks.index(("limb_lower", "right_limb"))
    first_move = min(k for k, a in enumerate(got) if a["type"] in ("walk", "turn", "follow_path"))
    assert lower < first_move and got[lower]["source"] == 2
    assert all(a["gait"] == "1+5" for a in got[first_move:] if "gait" in a)
    # a limb the operator lifted stays up
    both = {"gait": "1+5", "limbs": {"left_limb": "lifted", "right_limb": "lifted"}}
    assert kinds(plan(cmd(act("Move", direction="forward", distance={"m": 0.1})), both)) == ["walk"]
