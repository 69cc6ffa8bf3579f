"""Seeded random Commands, well-formed and broken: plan() returns a sane Plan or raises
PlanningError, never another exception and never a non-finite or non-positive walk/wait/speed."""
import copy
import json
import math
import random
from pathlib import Path

import pytest
from helpers_tasks import act, cmd, obj, place

from planning.tasks import PlanningError, plan

SCHEMA = json.loads((Path(__file__).resolve().parents[2] / "planning" / "tasks" / "data"
                     / "commands.schema.json").read_text())["$defs"]
VERBS = SCHEMA["action"]["properties"]["verb"]["enum"]
USES = SCHEMA["action"]["properties"]["use"]["enum"]
DIRS = SCHEMA["dir"]["enum"]
OBJECTS = ["可疑包裹", "电线", "箱子", "易燃物", "钢筋", "包裹", "防爆罐"]
PLACES = [("a306", "indoor"), ("图书馆", "outdoor"), ("a501", "indoor"), ("室内", "indoor"),
          ("箱子", "object"), ("a999", "indoor")]
STATES = [None, {"holding": "可疑包裹", "gait": "1+5", "limbs": {"left_limb": "lifted"}},
          {"gait": "1+5", "limbs": {"right_limb": "lifted"}, "tools": {"speculum": "extended"}},
          {"speed_mm_s": 150}]
JUNK = [None, 0, -1, 1e9, 10 ** 12, float("inf"), float("nan"), "", "x", "电线", [], {}, [None], True,
        {"name": "x"}, {"m": 1}, {"steps": 3}, {"level": "fast"}, "left", "3+3"]
SLOTS = ["verb", "use", "object", "target", "direction", "distance", "angle_deg", "duration_s",
         "speed", "gait"]


def random_action(rnd):
    a = act(rnd.choice(VERBS))
    if rnd.random() < .6:
        a["use"] = rnd.choice(USES)
    if rnd.random() < .4:
        a["object"] = obj(rnd.choice(OBJECTS), dir=rnd.choice([None, None, "left", "right"]))
    if rnd.random() < .3:
        name, kind = rnd.choice(PLACES)
        a["target"] = place(name, kind, rnd.choice(["to", "into", "in"]))
    if rnd.random() < .4:
        a["direction"] = rnd.choice(DIRS)
    if rnd.random() < .3:
        a["distance"] = rnd.choice([{"m": rnd.uniform(0.01, 1000)}, {"steps": rnd.randint(1, 6666)},
                                    {"amount": "little"}])
    if rnd.random() < .3:
        a["angle_deg"] = rnd.uniform(0.1, 3600)
    if rnd.random() < .2:
        a["duration_s"] = rnd.uniform(0.1, 3600)
    if rnd.random() < .3:
        a["speed"] = rnd.choice([{"level": "fast"}, {"level": "slow"}, {"mm_s": rnd.uniform(0.1, 200)}])
    if rnd.random() < .2:
        a["gait"] = rnd.choice(["3+3", "2+4", "1+5"])
    return a


def check(c, state):
    try:
        p = plan(c, state).to_json()
    except PlanningError as e:
        assert e.reason and e.detail
        json.dumps(e.to_json())
        return
    for a in p["actions"]:
        for key in ("distance_m", "duration_s", "speed_mm_s", "length_m"):
            v = a.get(key)
            assert v is None or (math.isfinite(v) and v > 0), (a, c)
        if "angle_deg" in a:
            assert math.isfinite(a["angle_deg"]), (a, c)


@pytest.mark.parametrize("seed", range(4))
def test_well_formed_random_commands(seed):
    rnd = random.Random(seed)
    for _ in range(30):
        check(cmd(*[random_action(rnd) for _ in range(rnd.choice([1, 1, 2, 3]))]), rnd.choice(STATES))


@pytest.mark.parametrize("seed", range(4))
def test_broken_random_commands(seed):
    rnd = random.Random(100 + seed)
    for _ in range(40):
        c = cmd(*[random_action(rnd) for _ in range(rnd.choice([1, 2]))])
        for _ in range(rnd.randint(1, 3)):
            if isinstance(c["actions"], list) and c["actions"] and rnd.random() < .85:
                a = rnd.choice(c["actions"])
                if isinstance(a, dict):
                    a[rnd.choice(SLOTS)] = copy.deepcopy(rnd.choice(JUNK))
            else:
                c[rnd.choice(["actions", "needs", "text", "deixis", "error"])] = copy.deepcopy(rnd.choice(JUNK))
        check(c, rnd.choice(STATES + ["hello", {"pose": "x"}, {"limbs": []}]))
