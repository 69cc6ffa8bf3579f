"""The QA audit's defects: never a wrong plan, never a traceback, the held object carried through
a plan, tool-only posture verbs, stance caps on set_speed, the bilingual leg refusal, the CLI."""
import json
import subprocess
import sys
from pathlib import Path

import pytest
from helpers_tasks import act, cmd, kinds, lifted, obj, place

from planning.tasks import PlanningError, plan
from planning.tasks.robot import default_state, robot_data

ROOT = Path(__file__).resolve().parents[2]
SPEC_SCHEMA = ROOT.parent / "shared" / "spec" / "commands.schema.json"


def refused(c, state=None):
    with pytest.raises(PlanningError) as info:
        plan(c, state)
    return info.value


def forward(distance):
    return cmd(act("Move", direction="forward", distance=distance))


# ---- 1. numbers out of range are refused before any fact is made ----------------------------

@pytest.mark.parametrize("c, field", [
    (forward({"steps": 1000000000}), "distance.steps"),     # overflowed clingo's 32-bit ints
    (forward({"m": -5}), "distance"),
    (forward({"m": 1e9}), "distance.m"),
    (forward({"m": float("inf")}), "distance.m"),
    (forward({"m": float("nan")}), "distance.m"),
    (cmd(act("Keep", duration_s=-5)), "duration_s"),
    (cmd(act("Keep", duration_s=1e9)), "duration_s"),
    (cmd(act("Keep", duration_s=3600.5)), "duration_s"),
    (cmd(act("Turn", direction="left", angle_deg=0)), "angle_deg"),
    (cmd(act("Turn", direction="left", angle_deg=-30)), "angle_deg"),
    (cmd(act("Turn", direction="left", angle_deg=1e7)), "angle_deg"),
    (cmd(act("Move", direction="forward", speed={"mm_s": 0})), "speed"),
])
def test_out_of_range_numbers_are_bad_values(c, field):
    e = refused(c)
    assert e.reason == "bad_value" and field in e.detail and e.source == 0
    assert "<=" in e.detail or "minimum" in e.detail     # the allowed range is named
    # and the operator reads it in Chinese first, as every other refusal (it was English only)
    assert e.zh.startswith("第1步（") and ("超出范围" in e.zh or "无效" in e.zh), e.zh
    assert e.text.startswith(e.zh)


def test_limits_live_in_robot_json_and_the_largest_values_still_plan():
    lim = robot_data()["limits"]
    assert lim == {"walk_m": 1000.0, "wait_s": 3600.0, "turn_deg": 3600.0, "pose_m": 1000.0}
    (w,) = plan(forward({"m": 1000})).to_json()["actions"]
    assert w["distance_m"] == 1000.0
    (k,) = plan(cmd(act("Keep", duration_s=3600))).to_json()["actions"]
    assert k["duration_s"] == 3600.0
    assert refused(forward({"m": 1000.5})).reason == "bad_value"


def test_a_huge_speed_is_over_the_limit_not_an_overflow():
    e = refused(cmd(act("Move", direction="forward", speed={"mm_s": 1e12})))
    assert e.reason == "speed_over_limit" and "200" in e.detail


# ---- 2. malformed Commands and states are refused with a reason ------------------------------

BAD_COMMANDS = [
    (forward({"m": "inf"}), "bad_value"),
    (forward({"m": "five"}), "bad_value"),
    (cmd(act("Move", target="a306")), "bad_command"),
    (cmd(act("Cut", object="电线")), "bad_command"),
    ({"text": "", "actions": [None], "deixis": None, "needs": [], "error": None}, "bad_command"),
    ({"text": "", "actions": "Move", "deixis": None, "needs": [], "error": None}, "bad_command"),
    (cmd(act("Fly")), "unknown_verb"),
    (cmd(act("PutUp", use="tentacle")), "bad_command"),
    (cmd(act("Move", direction="forward", speed={"level": "turbo"})), "bad_value"),
    (cmd(act("Move", target=place("a306", kind="space"))), "bad_command"),
    (cmd(act("Change", gait="4+2")), "bad_command"),
    (dict(cmd(act("Stop")), needs="direction"), "bad_command"),
    (cmd(act("Move", direction="sideways")), "bad_command"),
    ("Move forward", "bad_command"),
    ([act("Stop")], "bad_command"),
]


@pytest.mark.parametrize("c, reason", BAD_COMMANDS)
def test_malformed_commands_raise_planning_errors(c, reason):
    e = refused(c)
    assert e.reason == reason and e.detail
    json.dumps(e.to_json())


def test_the_detail_names_the_field_at_fault():
    e = refused(cmd(act("Move", target=place("a306", kind="space"))))
    assert "target.kind" in e.detail and "space" in e.detail
    assert "use" in refused(cmd(act("PutUp", use="tentacle"))).detail


@pytest.mark.parametrize("state", [
    "hello", 42, ["gait"], {"gait": "4+2"}, {"gait": 3}, {"pose": "here"},
    {"pose": {"x": "far", "y": 0, "z": 0, "yaw": 0}}, {"pose": {"x": float("inf"), "y": 0}},
    {"speed_mm_s": -10}, {"speed_mm_s": 1e9}, {"limbs": {"left_limb": "waving"}},
    {"tools": {"clamp": "ajar"}}, {"holding": 5}, {"floor": "three"}, {"body": {"height": "tall"}},
])
def test_malformed_states_are_bad_states(state):
    e = refused(cmd(act("Move", direction="forward")), state)
    assert e.reason == "bad_state" and e.detail


def test_a_partial_command_dict_is_read_with_empty_defaults():
    (a,) = plan({"actions": [{"verb": "Turn", "direction": "left", "angle_deg": 45}]}).to_json()["actions"]
    assert a["type"] == "turn" and a["angle_deg"] == 45


def test_the_schema_copy_matches_the_spec():
    if not SPEC_SCHEMA.exists():
        pytest.skip("shared/spec not found")
    mine = ROOT / "planning" / "tasks" / "data" / "commands.schema.json"
    assert json.loads(mine.read_text()) == json.loads(SPEC_SCHEMA.read_text())


# ---- 3. PutDown with no object puts down what the limb holds at that point -------------------

@pytest.mark.parametrize("use", ["left_limb", None])
def test_put_down_after_pick_up_in_the_same_plan(use):
    p = plan(cmd(act("PickUp", object=obj("可疑包裹")), act("PutDown", use=use))).to_json()
    after = [a for a in p["actions"] if a["source"] == 1]
    assert [a["type"] for a in after] == ["limb_reach", "tool", "tool", "limb_lower", "set_gait"]
    assert after[0]["z"] == pytest.approx(robot_data()["reach_points"]["ground"][2])
    assert (after[1]["op"], after[2]["op"]) == ("open", "close")
    assert after[-1]["gait"] == "3+3"


def test_closing_the_closed_clamp_in_between_keeps_what_it_holds():
    p = plan(cmd(act("PickUp", object=obj("可疑包裹")), act("Clamp", use="clamp"), act("PutDown"))).to_json()
    last = [a for a in p["actions"] if a["source"] == 2]
    assert [a["type"] for a in last] == ["limb_reach", "tool", "tool", "limb_lower", "set_gait"]


def test_put_down_of_the_right_limb_does_not_drop_the_clamps_load():
    p = plan(cmd(act("PickUp", object=obj("可疑包裹")), act("PutDown", use="right_limb"))).to_json()
    assert not [a for a in p["actions"] if a["source"] == 1 and a.get("tool") == "clamp"]


def test_put_down_of_the_object_held_at_start_still_works():
    st = lifted("left_limb", holding="可疑包裹")
    ks = kinds(plan(cmd(act("PutDown", use="left_limb")), st))
    assert ks == ["limb_reach", "tool", "tool", "limb_lower", "set_gait"]


# ---- 4. posture verbs on the tool itself ------------------------------------------------------

@pytest.mark.parametrize("verb, use, tools, limb, op", [
    ("Clamp", "clamp", {"clamp": "open"}, "left_limb", "close"),
    ("Cut", "scissors", {"scissors": "open"}, "right_limb", "close"),
])
def test_close_the_tool_with_no_object(verb, use, tools, limb, op):
    p = plan(cmd(act(verb, use=use)), lifted(limb, tools=tools)).to_json()
    assert [(a["type"], a.get("tool"), a.get("op")) for a in p["actions"]] == [("tool", use, op)]


@pytest.mark.parametrize("verb, use", [("Clamp", "clamp"), ("Cut", "scissors")])
def test_closing_a_closed_tool_is_nothing_to_do(verb, use):
    p = plan(cmd(act(verb, use=use))).to_json()
    assert p["actions"] == [] and p["text"].startswith("nothing to do")


@pytest.mark.parametrize("verb, use, limb, op", [
    ("Loosen", "clamp", "left_limb", "open"), ("Loosen", "scissors", "right_limb", "open"),
])
def test_open_the_tool_lifts_its_limb_first(verb, use, limb, op):
    p = plan(cmd(act(verb, use=use))).to_json()
    assert [a["type"] for a in p["actions"]] == ["set_gait", "limb_lift", "tool"]
    assert p["actions"][0]["gait"] == "1+5" and p["actions"][1]["limb"] == limb
    assert (p["actions"][2]["tool"], p["actions"][2]["op"]) == (use, op)


def test_open_then_close_the_clamp_as_postures_do():
    p = plan(cmd(act("Loosen", use="clamp"), act("Clamp", use="clamp"))).to_json()
    assert [(a["type"], a.get("op")) for a in p["actions"]][-2:] == [("tool", "open"), ("tool", "close")]


def test_speculum_out_and_back():
    ks = plan(cmd(act("Stretch", use="speculum"))).to_json()["actions"]
    assert (ks[-1]["tool"], ks[-1]["op"]) == ("speculum", "extend")
    back = plan(cmd(act("TakeBack", use="speculum")),
                lifted("right_limb", tools={"speculum": "extended"})).to_json()["actions"]
    assert (back[0]["tool"], back[0]["op"]) == ("speculum", "retract")


# ---- 5. speed caps and speed directions ------------------------------------------------------

def test_increase_speed_with_a_limb_lifted_stops_at_the_stance_cap():
    (a,) = plan(cmd(act("IncreaseSpeed")), lifted("left_limb", speed_mm_s=60)).to_json()["actions"]
    assert a == {**a, "type": "set_speed", "speed_mm_s": 100}
    e = refused(cmd(act("IncreaseSpeed")), lifted("left_limb", speed_mm_s=100))
    assert e.reason == "at_speed_limit" and "100" in e.detail


def test_every_set_speed_respects_the_stance_cap():
    caps = robot_data()["speed_mm_s"]["max_by_lifted_limbs"]
    for speed in robot_data()["speed_mm_s"]["levels"]:
        try:
            p = plan(cmd(act("IncreaseSpeed")), lifted("left_limb", speed_mm_s=speed)).to_json()
        except PlanningError as e:
            assert e.reason == "at_speed_limit"
            continue
        assert p["actions"][0]["speed_mm_s"] <= caps["1"]


@pytest.mark.parametrize("verb", ["IncreaseSpeedTo", "Change"])
def test_an_explicit_speed_over_the_stance_cap_is_refused(verb):
    e = refused(cmd(act(verb, speed={"mm_s": 150})), lifted("left_limb"))
    assert e.reason == "speed_over_stance" and "150" in e.detail and "100" in e.detail


def test_increase_to_a_lower_speed_and_reduce_to_a_higher_are_refused():
    e = refused(cmd(act("IncreaseSpeedTo", speed={"mm_s": 10})))
    assert e.reason == "bad_value" and "10" in e.detail and "60" in e.detail
    e = refused(cmd(act("ReduceSpeedTo", speed={"mm_s": 100})))
    assert e.reason == "bad_value" and "100" in e.detail and "60" in e.detail
    (a,) = plan(cmd(act("IncreaseSpeedTo", speed={"mm_s": 100}))).to_json()["actions"]
    assert a["speed_mm_s"] == 100


def test_a_speed_set_to_a_value_goes_either_way():
    """速度设为八十 (a Change with a speed) sets it from above or below; it was an IncreaseSpeedTo,
    refused while the robot went faster."""
    from interaction.language import parse

    for present in (30, 150):
        (a,) = plan(parse("速度设为八十").to_json(), {**default_state(), "speed_mm_s": present}).to_json()["actions"]
        assert (a["type"], a["speed_mm_s"]) == ("set_speed", 80), present


# ---- 7. a lone walking leg is refused in both languages --------------------------------------

@pytest.mark.parametrize("leg, zh", [("leg_3", "3号腿"), ("leg_5", "5号腿"), ("leg_6", "6号腿")])
def test_lone_leg_refusal_says_why_in_chinese_and_english(leg, zh):
    e = refused(cmd(act("PutUp", use=leg)))
    assert e.reason == "leg_not_liftable"
    assert zh in e.zh and "集成肢体" in e.zh and e.zh.startswith("第1步（抬起）：")
    assert leg in e.detail and "only the integrated limbs" in e.detail
    assert e.text == f"{e.zh}。{e.detail}"       # what the console shows: both


# ---- the command line ------------------------------------------------------------------------

@pytest.mark.parametrize("stdin", ["not json", "[1, 2]", '"Move"', '{"command": {"actions": "Move"}}',
                                   '{"command": {"actions": [{"verb": "Stop"}]}, "state": "hello"}'])
def test_cli_prints_one_line_of_error_json_and_exits_2(stdin):
    out = subprocess.run([sys.executable, "-m", "planning.tasks", "plan", "--indent", "2"], input=stdin,
                         capture_output=True, text=True, cwd=ROOT, timeout=60)
    assert out.returncode == 2 and "Traceback" not in out.stderr
    lines = out.stdout.strip().splitlines()
    assert len(lines) == 1
    err = json.loads(lines[0])
    assert err["error"] == "PlanningError" and err["reason"] in ("bad_request", "bad_command", "bad_state")


# ---- 6. what derives from the world is made once per process ---------------------------------

def test_one_world_view_per_world_and_cached_routes_are_copies():
    from planning.tasks.worldview import default_world, view_of

    world = default_world()
    assert view_of(world) is view_of(world)
    c = cmd(act("Move", target=place("a306")))
    first = plan(c).to_json()["actions"][0]["waypoints"]
    first.append([0.0, 0.0, 3])                      # a caller mutating its plan ...
    again = plan(c).to_json()["actions"][0]["waypoints"]
    assert again != first and again == first[:-1]    # ... leaves the cached route untouched


def test_warm_up_builds_every_floor_planner_of_the_world():
    from planning.tasks import warm_up
    from planning.tasks.worldview import default_world

    assert warm_up() > 0
    world = default_world()
    assert set(world.planners) == set(world.floors)


def test_a_plan_longer_than_its_hint_still_plans():
    # the speculum must come in and the limb go down before the walk: past PickUp's 7-step hint
    st = lifted("right_limb", tools={"speculum": "extended"})
    ks = kinds(plan(cmd(act("PickUp", object=obj("可疑包裹"))), st))
    assert ks[0] == "tool" and "follow_path" in ks and ks[-2:] == ["tool", "limb_reach"]
    assert len(ks) > robot_data()["plan_length_hint"]["PickUp"]


@pytest.mark.parametrize("state", [
    {"pose": {"x": 1e9, "y": 0, "z": 0, "yaw": 0}, "floor": 3},      # overflowed the mm facts
    {"speed_mm_s": 0},                                                 # a walk at 0 mm/s never arrives
    {"floor": 99},
])
def test_states_that_would_make_wrong_plans_are_bad_states(state):
    for c in (cmd(act("PickUp", object=obj("可疑包裹"))), cmd(act("Move", target=place("a306")))):
        assert refused(c, state).reason == "bad_state"


def test_outdoors_is_a_floor_of_the_world():
    from planning.world import OUTDOOR

    p = plan(cmd(act("Move", target=place("图书馆", kind="outdoor"))),
             {"pose": {"x": 0.0, "y": -30.0, "z": 0, "yaw": 0}, "floor": OUTDOOR}).to_json()
    assert p["actions"][0]["type"] == "follow_path"


def test_values_json_cannot_write_are_still_reported():
    e = refused(forward({(1, 2): 3}))
    assert e.reason == "bad_value" and "(1, 2)" in e.detail
    assert refused(forward({1, 2})).reason == "bad_value"
