"""Turn a Command, the robot state and the world into the facts the encodings read.

Only facts are built here; every rule lives in ``encodings/*.lp``. Units in facts are
integers: millimetres, tenths of a degree, milliseconds, mm/s."""
from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from functools import lru_cache
from typing import Any, Optional

from clingo import Function, Number, String, Symbol

from planning.world.world import OUTDOOR

from .errors import PlanningError, zh_reason, zh_step, zh_word
from .robot import robot_data
from .validate import check_command

VERBS = ("TakeOut", "MoveBack", "PickUp", "PutDown", "Leave", "Keep", "Take", "Turn", "Loosen",
         "PutUp", "MoveIn", "Clamp", "Cut", "TurnAround", "Move", "Observe", "TakeBack", "Stretch",
         "Change", "IncreaseSpeed", "IncreaseSpeedTo", "Stop", "ReduceSpeed", "ReduceSpeedTo")
V2_VERBS = ("Change", "IncreaseSpeed", "IncreaseSpeedTo", "Stop", "ReduceSpeed", "ReduceSpeedTo")
COMPASS_DEG = {"east": 0, "northeast": 45, "north": 90, "northwest": 135, "west": 180,
               "southwest": -135, "south": -90, "southeast": -45}
ANY_THING = ("东西", "物品", "物体", "那个东西", "物件")   # a thing, no kind said: any object the clamp can take


def names_thing(word: str, o: dict[str, Any]) -> bool:
    """Whether ``word`` names the world object ``o``: its name, a word it is part of (包裹 for
    可疑包裹), one it contains, one of its other words (the world's ``thing_aliases``: 炸弹 for
    爆炸物), or 东西 for any thing that is neither furniture nor only to be looked at (火焰, 门缝: the
    world's ``look_only``)."""
    return word in o["name"] or o["name"] in word or any(a == word or a in word for a in o.get("aliases", ())) or \
        (word in ANY_THING and not o.get("obstacle") and not o.get("look_only"))


WALL_WORDS = ("墙边", "墙前", "墙根", "墙壁", "墙", "墙面")    # 往前走到墙边: as far as the way is free
WALL_GAP_M = 0.1       # 走到墙边 stops this short of where the grown grid is blocked
DOOR_ASIDE_M = 2.0     # 左转进入房间: how far to the side of the heading the door ahead may be
AT_SPOT_M = 0.3       # within this of a spot (刚才的位置), the robot is at it
AT_DOOR_M = 1.5       # within this of a room's door, the robot stands at it (进去 goes into that room)
OTHER_FLOOR_M = 30.0   # what a floor change adds to a distance estimate (elevator ride and walk)


def _sym(v: Any) -> Symbol:
    if isinstance(v, Symbol):
        return v
    if isinstance(v, bool):
        raise TypeError("no booleans in facts")
    if isinstance(v, int):
        return Number(v)
    return String(str(v))


def fact(name: str, *args: Any) -> Symbol:
    return Function(name, [_sym(a) for a in args])


def norm_deg(a: float) -> float:
    """An angle in (-180, 180]."""
    a = math.fmod(a, 360.0)
    if a <= -180.0:
        a += 360.0
    elif a > 180.0:
        a -= 360.0
    return a


def mm(m: float) -> int:
    return int(round(float(m) * 1000))


def ddeg(d: float) -> int:
    return int(round(float(d) * 10))


@dataclass
class Scene:
    """What realisation needs besides the solver's atoms: the world view and the objects by id."""

    state: dict[str, Any]
    world: Any = None
    objects: dict[str, dict[str, Any]] = field(default_factory=dict)
    containers: set[str] = field(default_factory=set)
    nudges: dict[str, tuple[float, float, float]] = field(default_factory=dict)    # limb_nudges
    seen: dict[int, "SideView"] = field(default_factory=dict)      # side_views, by action
    aways: dict[int, dict[str, Any]] = field(default_factory=dict)  # away_from_things, by action
    behinds: dict[str, dict[str, Any]] = field(default_factory=dict)  # behind_things, by place name
    looks: set[int] = field(default_factory=set)     # looks for a thing that face it first, by action

    @property
    def floor(self) -> Optional[int]:
        return self.state.get("floor")


def command_actions(command: Any) -> tuple[dict[str, Any], list[dict[str, Any]]]:
    """The Command JSON dict and its actions, checked (validate.check_command) for what planning
    cannot take at all: a wrong structure, a number out of range, unfilled slots, no action.

    A TakeOut that names no source but whose object is said to be somewhere (把箱子里的钥匙拿出来:
    the key, ``at`` the box) takes it out of there, as 从箱子里取出钥匙 says with a ``target``; a
    PutUp of a thing (举起包裹) is a PickUp, and so is a bare PutUp right after taking hold of one
    (夹住箱子然后抬起来: it lifts the thing the clamp holds, not a limb it does not say)."""
    command, actions = check_command(command)
    out: list[dict[str, Any]] = []
    for a in actions:
        prev = out[-1] if out else None
        if a["verb"] == "PutUp" and not a.get("use") and not a.get("object") and not a.get("target") \
                and prev is not None and prev["verb"] in ("Clamp", "PickUp", "TakeOut") and prev.get("object"):
            a = {**a, "object": prev["object"], "use": prev.get("use")}
        out.append(_lift_thing(_source_from_object(a)))
    return command, out


def _lift_thing(a: dict[str, Any]) -> dict[str, Any]:
    """举起包裹, 把包裹抬起来: a PutUp of a thing, not of a limb, picks the thing up."""
    if a["verb"] == "PutUp" and a.get("object") and a.get("use") != "body":
        return {**a, "verb": "PickUp"}
    return a


def _source_from_object(a: dict[str, Any]) -> dict[str, Any]:
    obj = a.get("object") or {}
    if a["verb"] != "TakeOut" or a.get("target") or not obj.get("at"):
        return a
    return {**a, "object": {**obj, "at": None}, "target": {**obj["at"], "relation": "from"}}


# where the Command found the robot: the place a bare "come back" after going somewhere returns to
RETURN_PLACE = "出发时的位置"
# where the robot was before its last command (the state's "previous", kept by the host):
# 回到刚才的位置, 回到上一个位置 (a lexicon place of category "previous")
PREVIOUS_PLACE = "刚才的位置"


# the room the robot was in before the one it is in, or last (the state's "previous_room", kept by
# the host from the routes it has walked): 回到上一个房间, 去刚才那个房间 (category "previous_room")
PREVIOUS_ROOM = "上一个房间"


def names_previous_room(command: dict[str, Any]) -> bool:
    """Whether a Command goes to (or looks in) 上一个房间, by any of its words."""
    from planning.world import find_place

    for a in command.get("actions") or []:
        tgt = a.get("target") or {}
        if tgt.get("name") and tgt.get("kind") != "object":
            entry = find_place(tgt["name"])
            if entry is not None and entry.name == PREVIOUS_ROOM:
                return True
    return False


def previous_room(actions: list[dict[str, Any]], origin: list[int], wv: Any,
                  state: dict[str, Any]) -> list[dict[str, Any]]:
    """上一个房间 as the room it names (the state's ``previous_room``); a PlanningError
    ``unknown_place`` when the host knows of no room the robot was in before."""
    if wv is None:
        return actions
    out = []
    for a, i in zip(actions, origin):
        tgt = a.get("target")
        if tgt and tgt.get("kind") != "object" and wv.canonical(tgt["name"]) == PREVIOUS_ROOM:
            room = state.get("previous_room")
            if not isinstance(room, str) or wv.world.place(room) is None:
                raise PlanningError("unknown_place", f"{a['verb']} (action {i + 1}): {tgt['name']} is the room the "
                                                     f"robot was in before, and it has been in none", i,
                                    zh=f"{zh_step(a['verb'], i)}：不知道“{tgt['name']}”是哪个：机器人还没有到过别的房间")
            a = {**a, "target": {**tgt, "name": room, "kind": "indoor", "in": []}}
        out.append(a)
    return out


def spot_of(name: str, state: dict[str, Any]) -> Optional[tuple[float, float, Optional[int]]]:
    """The point a spot place stands for: RETURN_PLACE where the Command found the robot,
    PREVIOUS_PLACE the state's ``previous``; None for any other name (or no previous)."""
    if name == RETURN_PLACE:
        return state["pose"]["x"], state["pose"]["y"], state.get("floor")
    prev = state.get("previous") if name == PREVIOUS_PLACE else None
    return (prev["x"], prev["y"], prev["floor"] if prev["floor"] is not None else state.get("floor")) if prev else None


def back_to_the_start(actions: list[dict[str, Any]], wv: Any) -> list[dict[str, Any]]:
    """刚才的位置 once the Command has walked (前进两米然后原路返回, 去a306然后回到上一个位置) is where the
    Command found the robot (RETURN_PLACE), not where it was before the command before."""
    if wv is None:
        return actions
    out: list[dict[str, Any]] = []
    walked = False
    for a in actions:
        tgt = a.get("target")
        if walked and tgt and tgt.get("kind") != "object" and a["verb"] in ("Move", "MoveBack") \
                and wv.canonical(tgt["name"]) == PREVIOUS_PLACE:
            a = {**a, "direction": None, "target": {**tgt, "name": RETURN_PLACE, "kind": "indoor"}}
        walked = walked or a["verb"] in _WALKS or bool(a.get("object") and a["verb"] in _OBJECT_TRIPS) \
            or bool(tgt and a["verb"] in PLACE_VISITS)      # 检查a306然后原路返回: the look went there
        out.append(a)
    return out


def previous_known(actions: list[dict[str, Any]], origin: list[int], wv: Any, state: dict[str, Any]) -> None:
    """A PlanningError ``unknown_place`` for 回到刚才的位置 when the host knows no earlier position."""
    if wv is None or state.get("previous"):
        return
    for a, i in zip(actions, origin):
        tgt = a.get("target") or {}
        if tgt and tgt.get("kind") != "object" and wv.canonical(tgt["name"]) == PREVIOUS_PLACE:
            raise PlanningError("unknown_place", f"{a['verb']} (action {i + 1}): {tgt['name']} is where the robot "
                                                 f"was before its last command, and it has had none yet", i,
                                zh=f"{zh_step(a['verb'], i)}：还没有“{tgt['name']}”：机器人还没有执行过行走的指令")


# actions that take the robot to a place or up to an object (the ones that go somewhere)
_OBJECT_TRIPS = ("PickUp", "Take", "TakeOut", "Cut", "Clamp", "PutDown", "Loosen")
_WALKS = ("Move", "MoveIn", "MoveBack", "Leave")


def _bare_move_back(a: dict[str, Any]) -> bool:
    return a["verb"] == "MoveBack" and not a.get("target") and not a.get("distance") \
        and not a.get("duration_s") and a.get("direction") in (None, "backward")


def come_back(actions: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """A bare MoveBack (回来, 回去: no place, distance or time) after an action that went to a
    place or up to an object returns to where the Command found the robot (去a310拿包裹然后回来,
    去a306检查一下然后回来: back along a route, ``RETURN_PLACE``), not a metre backward. Right after
    a TurnAround (掉头回去) it walks ahead, the way the robot now faces: back where it came from.
    A MoveBack after walks and turns only (前进两米然后后退) still steps backward."""
    out: list[dict[str, Any]] = []
    went = False
    for a in actions:
        if _bare_move_back(a) and went:
            a = {**a, "direction": None,
                 "target": {"name": RETURN_PLACE, "kind": "indoor", "relation": "to", "in": [], "dir": None}}
        elif _bare_move_back(a) and out and out[-1]["verb"] == "TurnAround":
            a = {**a, "verb": "Move", "direction": "forward"}
        tgt = a.get("target")
        if (tgt and a["verb"] in PLACE_VISITS and tgt.get("name") != RETURN_PLACE) \
                or (a.get("object") and a["verb"] in _OBJECT_TRIPS):
            went = True
        out.append(a)
    return out


# what may come before a 转向包裹 in the Command: nothing that takes the robot elsewhere
_STAYS = ("Keep", "Change", "IncreaseSpeed", "IncreaseSpeedTo", "ReduceSpeed", "ReduceSpeedTo", "Stop",
          "PutUp", "PutDown", "Stretch", "TakeBack", "Loosen", "Observe")
FACED_M = 0.05       # a thing nearer than this to the robot's centre has no bearing to face


def _faces(a: dict[str, Any]) -> bool:
    """A Turn to a thing or a place, with no angle: 转向包裹 (no way), 转向那个包裹 while pointing right
    (the pointing's way, on the thing too)."""
    tgt = a.get("target") or {}
    return a["verb"] == "Turn" and bool(tgt.get("name")) and not a.get("angle_deg") and \
        (not a.get("direction") or a.get("direction") == tgt.get("dir"))


def face_targets(actions: list[dict[str, Any]], origin: list[int], wv: Any,
                 state: dict[str, Any]) -> tuple[list[dict[str, Any]], list[int]]:
    """转向包裹, 面向门口, 朝向a306 (a Turn to a thing or a place, with no way or angle: the host reads
    it so, dispatch.facing; 转向那个包裹 while pointing right: the nearest on that side): the turn
    that faces it, from where the robot stands and the turns said before it; one already faced
    (within a degree), or held in the clamp, is dropped. After a walk, or an action
    that goes up to a thing, where the robot will stand is not known here: refused, to be said
    on its own."""
    if not any(_faces(a) for a in actions):
        return actions, origin
    x, y = float(state["pose"]["x"]), float(state["pose"]["y"])
    yaw, floor, moved = float(state["pose"]["yaw"]), state.get("floor"), False
    out: list[dict[str, Any]] = []
    kept: list[int] = []
    for a, i in zip(actions, origin):
        tgt = a.get("target") or {}
        if _faces(a):
            name, side = tgt["name"], tgt.get("dir")
            if moved:
                raise PlanningError("turn_target", f"Turn (action {i + 1}): facing {name} after a walk: say it on its "
                                    f"own once the robot is there", i,
                                    zh=f"{zh_step('Turn', i)}：走动之后再转向{name}，请到了以后单独说（转向{name}）")
            if tgt.get("kind") == "object" and state.get("holding") and names_thing(name, {"name": state["holding"]}):
                continue            # 转向包裹 with the parcel in the clamp: in front of the robot already
            at, here = None, {"pose": {"x": x, "y": y, "yaw": yaw}}
            if wv is not None and tgt.get("kind") == "object":
                things = [o for o in wv.objects() if names_thing(name, o) and o.get("floor") == floor
                          and (not side or side in _sides(_bearing(here, o["x"], o["y"])[1]))]
                near = min(things, key=lambda o: math.hypot(o["x"] - x, o["y"] - y), default=None)
                at = (near["x"], near["y"]) if near is not None else None
            elif wv is not None:
                loc = wv.location(wv.canonical(name), floor)
                at = (loc.x, loc.y) if loc is not None and loc.floor == floor else None
            if at is None:
                raise PlanningError("object_not_found", f"Turn (action {i + 1}): object not found: {name}"
                                    + (f" on the {side}" if side else ""), i,
                                    zh=f"{zh_step('Turn', i)}：" + (f"{zh_word(side)}没有{name}" if side else
                                                                   zh_reason('object_not_found', [name])))
            far, rel = _bearing(here, *at)
            if far < FACED_M or abs(rel) < 1.0:
                continue            # faced already (or under the robot)
            a = {**a, "target": None, "direction": "left" if rel > 0 else "right", "angle_deg": round(abs(rel), 1)}
        if a["verb"] == "Turn" and a.get("direction") in ("left", "right") and a.get("use") != "body":
            turned = a.get("angle_deg") or float(robot_data()["default_turn_deg"])
            yaw += turned if a["direction"] == "left" else -turned
        elif a["verb"] == "TurnAround":
            yaw += 180.0
        elif a["verb"] not in _STAYS or (a.get("target") and a["verb"] != "Turn") or \
                (a.get("object") and a["verb"] not in ("Observe", "PutDown")):
            moved = True
        out.append(a)
        kept.append(i)
    return out, kept


def timed_turns(actions: list[dict[str, Any]], state: dict[str, Any]) -> list[dict[str, Any]]:
    """左转五秒: a turn that way for a time, with no angle, turns as far as the gait turns in that
    time (it turned the default 90°), at most one whole turn. The gait is the last one the
    Command sets before it, else the robot's."""
    rates = robot_data()["turn_rate_deg_s"]
    gait = state.get("gait") or "3+3"
    out = []
    for a in actions:
        if a.get("gait"):
            gait = a["gait"]
        if a["verb"] == "Turn" and a.get("duration_s") and a.get("angle_deg") is None and a.get("use") != "body" \
                and a.get("direction") in ("left", "right", "clockwise", "counterclockwise"):
            turned = rates.get(gait, rates["3+3"]) * float(a["duration_s"])
            a = {**a, "angle_deg": min(360, max(1, round(turned))), "duration_s": None}
        out.append(a)
    return out


def timed_pauses(actions: list[dict[str, Any]], origin: list[int]) -> tuple[list[dict[str, Any]], list[int]]:
    """A Stop for a time (暂停五秒然后继续前进, 停五秒) stops, then waits that long, and the actions
    after it then run: the stop pre-empts what was queued before the Command, not the rest of
    it. An Observe for a time (观察十秒) looks, then keeps looking that long. A Stop for no time
    said between two actions of the Command (向前走三米然后等一会然后左转, 然后停一下再…) is a pause:
    it waits as a Keep with no time does, before the next. The wait keeps the action's place in
    ``origin``."""
    out: list[dict[str, Any]] = []
    kept: list[int] = []
    for k, (a, i) in enumerate(zip(actions, origin)):
        out.append(a)
        kept.append(i)
        if a["verb"] in ("Stop", "Observe") and a.get("duration_s"):
            out[-1] = {**a, "duration_s": None}
            out.append({**{key: None for key in a}, "verb": "Keep", "duration_s": a["duration_s"]})
            kept.append(i)
        elif a["verb"] == "Stop" and 0 < k < len(actions) - 1:
            out.append({**{key: None for key in a}, "verb": "Keep"})
            kept.append(i)
    return out, kept


# what names the way into a place, after the place (a306门口, 维视酒店门前, 电梯口) or alone with it
# in `in` (去a306房间门口: 门口 in a306)
ENTRANCE_WORDS = ("大门口", "门口", "门前", "门外", "入口", "大门", "门", "口")
END_WORDS = ("东头", "西头", "南头", "北头")     # the ends of a corridor (planning.world)
NEAR_END, FAR_END = "近头", "远头"     # the language stage's words for a corridor's nearer end and its other end
COMPASS_ENDS = {"east": "东头", "west": "西头", "south": "南头", "north": "北头"}
ROOM_WORDS = ("房间", "屋子", "屋", "屋里", "室", "这间屋")   # "the room", with no name
# 去隔壁房间, 检查对面房间 (preprocess: 隔壁的房间, 对面的房间): beside the room the robot is in (or at);
# 去最近的房间 (preprocess: 近处房间): the room whose door is nearest, other than the one it is in
NEIGHBOUR_WORDS = {"隔壁房间": "next", "对面房间": "across", "近处房间": "nearest"}
# 进入右边第二个房间, 走到第三个门口 (preprocess: 第二近处房间, 第三近处房间门口): counted on that side
COUNTED_ROOM = re.compile(r"^(?:第([二三四五六七八九]|[2-9]))?(近处房间)(门口)?$")
_COUNT = {w: i for i, w in enumerate("一二三四五六七八九", 1)}
NEXT_DOOR_GAP_M = 0.6     # rooms whose walls are this close, along one side, are next door
ACROSS_M = 6.0            # a room across the corridor, its middle at most this far along it, faces one
ENTRANCE_VERBS = ("Move", "MoveIn", "MoveBack", "Observe")   # the verbs whose target place_targets reads


def neighbour_word(name: str) -> tuple[Optional[str], int, bool]:
    """(the NEIGHBOUR_WORDS word, which one counted from the nearest, whether its 门口 is meant) of a
    target name (隔壁房间 → 隔壁房间, 1, False; 第二近处房间门口 → 近处房间, 2, True), else (None, 1, False)."""
    if name in NEIGHBOUR_WORDS:
        return name, 1, False
    m = COUNTED_ROOM.match(name or "")
    if m is None:
        return None, 1, False
    n = m.group(1)
    return m.group(2), _COUNT.get(n) or int(n or 1), bool(m.group(3))


# what joins two places in one target (依次检查a301和a302, 去a301、a302)
PLACE_JOINS = re.compile("以及|还有|和|与|及|跟|、|，|,")


def split_joined_places(actions: list[dict[str, Any]], wv: Any) -> tuple[list[dict[str, Any]], list[int]]:
    """A Move, MoveIn or Observe whose target joins places the world knows (the language stage
    keeps juxtaposed nouns as written: a301和a302) becomes one action per place, in the order
    said. Returns the actions and, for each, the index of the Command action it comes from."""
    out: list[dict[str, Any]] = []
    origin: list[int] = []
    for i, a in enumerate(actions):
        tgt = a.get("target")
        parts: list[Any] = [None]
        if tgt and a["verb"] in ("Move", "MoveIn", "Observe") and wv is not None:
            names = [n for n in PLACE_JOINS.split(tgt["name"]) if n]
            places = [wv.world.place(wv.canonical(n)) for n in names]
            if len(names) > 1 and all(places):
                parts = [{**tgt, "name": wp.name, "kind": wp.kind} for wp in places]
        for part in parts:
            out.append(a if part is None else {**a, "target": part})
            origin.append(i)
    return out, origin


# verbs done once for each of two things joined in their object (the clamp holds one at a time)
PER_THING_VERBS = ("Take", "Cut")
EACH = "各"     # the language stage's mark of every such thing: 所有危险品 is the object 各危险品
ONE_AT_A_TIME_VERBS = ("PickUp", "Clamp", "TakeOut")


def each_thing(actions: list[dict[str, Any]], origin: list[int], wv: Any,
               state: dict[str, Any]) -> tuple[list[dict[str, Any]], list[int]]:
    """把所有危险品放进防爆罐, 剪断所有电线 (the object 各X): a Take or a Cut of each X in turn, the
    nearest first and then the nearest to the one before; the Xs in the place said (把a306的所有
    危险品), else those on the floor the Command has taken the robot to by then (else its own).
    Each keeps the Command action it comes from in ``origin`` and is held to its thing (``thing``:
    its index among the world's objects). The clamp holds one thing: 拿起所有包裹 is refused
    (``one_at_a_time``); any other verb (看看所有危险品) is of the name alone. None there, while
    the world has some elsewhere, is ``object_not_found`` (那里没有X); none anywhere is left to
    planning, which says so."""
    if wv is None or not any((a.get("object") or {}).get("name", "").startswith(EACH) for a in actions):
        return actions, origin
    out: list[dict[str, Any]] = []
    kept: list[int] = []
    floor, start = state.get("floor"), (float(state["pose"]["x"]), float(state["pose"]["y"]))
    objects = wv.objects()
    for a, i in zip(actions, origin):
        obj = a.get("object") or {}
        name = obj.get("name", "")
        if name.startswith(EACH) and len(name) > len(EACH):
            thing = name[len(EACH):]
            at = obj.get("at") or {}
            where = wv.canonical(at["name"]) if at and at.get("kind") != "object" else None
            pool = [k for k, o in enumerate(objects) if names_thing(thing, o) and not o.get("obstacle")
                    and (o.get("floor") == floor if where is None else
                         (o.get("place") and wv.canonical(o["place"]) == where) or where in _around(wv, o))]
            a = {**a, "object": {**obj, "name": thing}}
            if a["verb"] in ONE_AT_A_TIME_VERBS and len(pool) == 1:
                out.append({**a, "thing": pool[0]})     # 把包裹都拿起来 with one there: that one
                kept.append(i)
                continue
            if a["verb"] in ONE_AT_A_TIME_VERBS and pool:
                raise PlanningError("one_at_a_time", f"{a['verb']} (action {i + 1}): the clamp holds one {thing} "
                                    f"at a time: say which, or where to put them one by one (把所有{thing}放进防爆罐)",
                                    i, zh=f"{zh_step(a['verb'], i)}：夹钳一次只能拿一个{thing}，请说拿哪一个，"
                                          f"或说把它们逐个放到哪里（如 把所有{thing}放进防爆罐）")
            if a["verb"] in PER_THING_VERBS and not pool and any(names_thing(thing, o) for o in objects):
                scope = where or f"{floor}楼"
                raise PlanningError("object_not_found", f"{a['verb']} (action {i + 1}): no {thing} at {scope}",
                                    i, zh=f"{zh_step(a['verb'], i)}：{zh_reason('object_not_at', [thing, scope])}")
            if a["verb"] in PER_THING_VERBS and pool:
                x, y = start
                while pool:
                    k = min(pool, key=lambda k: (math.hypot(objects[k]["x"] - x, objects[k]["y"] - y), k))
                    pool.remove(k)
                    out.append({**a, "thing": k})
                    kept.append(i)
                    x, y = objects[k]["x"], objects[k]["y"]
                continue
        tgt = a.get("target") or {}
        if a["verb"] in PLACE_VISITS and tgt.get("kind") != "object" and tgt.get("name"):
            went = wv.world.place(wv.canonical(tgt["name"]))
            if went is not None and len({loc.floor for loc in went.locations}) == 1:
                floor, loc = went.locations[0].floor, went.locations[0]
                start = (loc.x, loc.y)
        out.append(a)
        kept.append(i)
    return out, kept


def split_joined_things(actions: list[dict[str, Any]], origin: list[int], wv: Any) -> tuple[list[dict[str, Any]], list[int]]:
    """A Take or a Cut whose object joins things the world has (把易燃物和危险品都放进防爆罐: the
    language stage keeps juxtaposed nouns as written) is done for each in turn, in the order said;
    each keeps the Command action it comes from in ``origin``. An object with a part the world
    does not have (易燃物和手机) stays one name."""
    if wv is None:
        return actions, origin
    out: list[dict[str, Any]] = []
    kept: list[int] = []
    for a, i in zip(actions, origin):
        obj = a.get("object")
        names = [n for n in PLACE_JOINS.split(obj["name"]) if n] if obj and a["verb"] in PER_THING_VERBS else []
        if len(names) > 1 and all(any(names_thing(n, o) for o in wv.objects()) for n in names):
            out += [{**a, "object": {**obj, "name": n}} for n in names]
            kept += [i] * len(names)
        else:
            out.append(a)
            kept.append(i)
    return out, kept


def along_the_way(actions: list[dict[str, Any]], origin: list[int], wv: Any) -> tuple[list[dict[str, Any]], list[int]]:
    """A walk along a corridor for a distance or a time (沿走廊前进三米, 沿着走廊走十秒) names the
    corridor as its target and the distance with it; a walk to a place goes there, so the
    distance would be lost (and in the corridor already, the walk too). It becomes two: to the
    corridor (nothing when the robot is in it), then the walk itself."""
    if wv is None:
        return actions, origin
    out: list[dict[str, Any]] = []
    org: list[int] = []
    for a, i in zip(actions, origin):
        tgt = a.get("target")
        wp = wv.world.place(wv.canonical(tgt["name"])) if tgt and tgt.get("kind") != "object" else None
        if a["verb"] in ("Move", "MoveBack") and (a.get("distance") or a.get("duration_s")) and \
                wp is not None and wp.entry.category == "corridor" and not tgt.get("dir"):
            out += [{**a, "distance": None, "duration_s": None, "direction": None},
                    {**a, "target": None, "direction": a.get("direction") or "forward"}]
            org += [i, i]
        else:
            out.append(a)
            org.append(i)
    return out, org


NUDGE_AXES = {"forward": (1, 0, 0), "backward": (-1, 0, 0), "left": (0, 1, 0), "right": (0, -1, 0),
              "up": (0, 0, 1), "down": (0, 0, -1)}
NUDGE_M = {"default": 0.05, "little": 0.03}      # a limb moved with no distance said / 一点
LIMB_OF_USE = {"left_limb": "left_limb", "right_limb": "right_limb", "leg_1": "left_limb", "leg_2": "right_limb"}


def limb_nudges(actions: list[dict[str, Any]], scene: Scene) -> list[dict[str, Any]]:
    """右臂往左移一点, 左臂抬高五厘米, 右臂向前伸十厘米: a limb moved a way by a distance moves its
    tool tip so far that way (body frame), from where it is: a Move or MoveBack of a limb (the
    way said, else ahead), a Stretch of a limb for a distance (ahead), a PutUp or PutDown of a
    limb for a distance (up, down). Each becomes a Stretch of that limb to a reach point of its own
    (``scene.nudges``: the offset; realise adds it to where the tip is). 5 cm when no distance is
    said, 3 cm for 一点. A limb that is down is not lowered further: 左臂放低五厘米 then is a PutDown
    (nothing to do), not a lift."""
    out = []
    lifted = {limb for limb, st in scene.state["limbs"].items() if st == "lifted"}
    for i, a in enumerate(actions):
        limb = LIMB_OF_USE.get(a.get("use") or "")
        dist = a.get("distance") or {}
        way = None
        if limb and a["verb"] in ("Move", "MoveBack") and not a.get("target"):
            way = a.get("direction") or ("backward" if a["verb"] == "MoveBack" else "forward")
        elif limb and dist and not a.get("target") and not a.get("object") and \
                (a["verb"] != "PutDown" or limb in lifted):
            way = {"Stretch": a.get("direction") or "forward", "PutUp": "up", "PutDown": "down"}.get(a["verb"])
        if limb and a["verb"] in ("PutUp", "Stretch", "Move", "MoveBack"):
            lifted.add(limb)
        elif limb and a["verb"] == "PutDown" and way is None:
            lifted.discard(limb)
        if way not in NUDGE_AXES:
            out.append(a)
            continue
        metres = dist.get("m") if "m" in dist else NUDGE_M["little" if dist.get("amount") == "little" else "default"]
        name = f"nudge{i}"
        scene.nudges[name] = tuple(float(metres) * c for c in NUDGE_AXES[way])
        out.append({**a, "verb": "Stretch", "use": limb, "direction": None, "distance": None, "nudge": name})
    return out


AWAY_M = 2.0    # 离开火焰 with no distance: walk until this far from the thing (1 m at least)


def away_from_things(actions: list[dict[str, Any]], origin: list[int], wv: Any) -> tuple[list[dict[str, Any]], list[int]]:
    """离开火焰, 远离危险品, 离桌子远一点 (a Leave whose target is a thing): a walk marked
    ``away_from`` (the thing, the side said or pointed at, the distance said) that the realiser
    aims when its turn comes, from where the robot is then (Realiser.walk_away): after places gone
    to, turns, walks and going up to the thing itself (靠近火焰然后离开火焰). Until then it is a walk
    of the distance said, else of ``AWAY_M``, for the solver's estimate. A thing the world has
    nowhere is ``object_not_found`` here. Returns the actions and their origins."""
    if wv is None or not any(a["verb"] == "Leave" and (a.get("target") or {}).get("kind") == "object" for a in actions):
        return actions, origin
    out: list[dict[str, Any]] = []
    for i, a in enumerate(actions):
        tgt = a.get("target") or {}
        if a["verb"] == "Leave" and tgt.get("kind") == "object":
            name = tgt["name"]
            if not any(names_thing(name, o) for o in wv.objects()):
                source = origin[i]
                raise PlanningError("object_not_found", f"Leave (action {source + 1}): object not found: {name}",
                                    source, zh=f"{zh_step('Leave', source)}：{zh_reason('object_not_found', [name])}")
            a = {**a, "verb": "Move", "target": None, "direction": f"away{i}",
                 "distance": a.get("distance") or {"m": AWAY_M}, "away_deg": 0.0,
                 "away_from": {"name": name, "dir": tgt.get("dir"), "distance": bool(a.get("distance"))}}
        out.append(a)
    return out, list(origin)


BEHIND = "后面"      # 走到桌子后面, 躲到箱子后面, 绕过防爆罐: the point place of a thing's far side
SIDE_WORDS = {"backward": BEHIND, "left": "左边", "right": "右边"}   # ... and of its sides (走到箱子旁边的左边)


def behind_things(actions: list[dict[str, Any]], wv: Any) -> tuple[list[dict[str, Any]], dict[str, dict[str, Any]]]:
    """走到桌子后面, 躲到箱子后面, 绕过防爆罐 (a Move up to a thing, backward: the language stage's
    reading of the thing's 后面), and 走到箱子左边 (beside it, on the left: 走到箱子旁边的左边; 从左边
    绕过防爆罐 goes there first): a Move to the point place NAME后面 (NAME左边, NAME右边), that side of
    the thing as the robot comes up to it, which the realiser finds when its turn comes
    (realise.behind_route), and the pose track follows (marked ``behind``: the target said, and
    ``side``). A Move up to a thing the world has nowhere stays as it is (it is not found); 向左走到
    箱子 (up to it, leftward) stays an approach. 沿着墙走 (a Move forward beside a wall) is a Move
    to the point place 沿墙 (沿左边墙, 沿右边墙), side ``along`` (realise.along_wall_route). Returns
    the actions and, by place name, the target said and its side."""
    if wv is None:
        return actions, {}
    out: list[dict[str, Any]] = []
    behinds: dict[str, dict[str, Any]] = {}
    for a in actions:
        tgt = a.get("target") or {}
        side = a.get("direction")
        if a["verb"] == "Move" and tgt.get("name") in WALL_WORDS and tgt.get("relation") == "beside" \
                and side == "forward" and not a.get("distance") and not wv.world.objects_named(tgt["name"]):
            # 沿着墙走 (往前走到墙旁边): along the wall said (left, right) or the nearer one, as far as
            # the way is free (realise.along_wall_route)
            name = f"沿{SIDE_WORDS.get(tgt.get('dir'), '')}墙"
            behinds[name] = {**tgt, "side": "along"}
            out.append({**a, "direction": None, "behind": behinds[name],
                        "target": {**tgt, "name": name, "kind": "indoor", "relation": "to", "in": [], "dir": None}})
            continue
        if a["verb"] == "Move" and tgt.get("kind") == "object" and not a.get("distance") \
                and (side == "backward" and tgt.get("relation") in ("to", "beside")
                     or side in ("left", "right") and tgt.get("relation") == "beside") \
                and any(names_thing(tgt["name"], o) for o in wv.objects()):
            name = f"{tgt['name']}{SIDE_WORDS[side]}"
            behinds[name] = {**tgt, "side": side}
            a = {**a, "direction": None, "behind": behinds[name],
                 "target": {**tgt, "name": name, "kind": "indoor", "relation": "to", "in": []}}
        out.append(a)
    return out, behinds


EVERY_ROOM = "各房间"     # the language stage's word for 所有房间, 每个房间, 全部房间
# and for 其他房间, 剩下的房间: every room but the one the robot is in when the tour begins, those
# the Command went to before it, and those the robot has lately been in (the state's "visited_rooms",
# kept by the host from the routes it has walked)
OTHER_ROOMS = "其他各房间"
TOURS = (EVERY_ROOM, OTHER_ROOMS)


def every_room(actions: list[dict[str, Any]], origin: list[int], wv: Any,
               state: dict[str, Any]) -> tuple[list[dict[str, Any]], list[int]]:
    """检查所有房间, 检查五楼的每个房间有没有危险品, 去每个房间看看: one action per room of the floor
    said, else of the floor the Command has taken the robot to by then (去五楼检查所有房间), else
    of the robot's; nearest door first from where the robot is (or from the elevator, on another
    floor), each keeping the Command action it comes from in ``origin``. A Move to every room
    followed by a bare Observe looks in each room in turn. A floor with no rooms is a
    PlanningError ``unknown_place``. Runs before ``place_targets``, which then knows the room the
    robot ends in (检查所有房间然后退出房间). 其他房间 (OTHER_ROOMS) leaves out the rooms the robot
    has been in (``visited_rooms``), went to before in the Command, or is in; none left is a
    PlanningError ``unknown_place`` that names them."""
    if wv is None or not any((a.get("target") or {}).get("name") in TOURS for a in actions):
        return actions, origin
    out: list[dict[str, Any]] = []
    kept: list[int] = []
    skip = -1
    went_floor = state.get("floor")       # the floor and the point the actions so far end on
    went_at: Optional[tuple[float, float]] = (state["pose"]["x"], state["pose"]["y"])
    been = [r for r in state.get("visited_rooms") or [] if wv.world.place(r) is not None]
    been += [n for n in wv.places_at(went_at[0], went_at[1], went_floor)
             if wv.world.place(n).entry.category == "room"] if went_floor is not None else []
    for k, (a, i) in enumerate(zip(actions, origin)):
        tgt = a.get("target") or {}
        if k == skip:
            continue
        if tgt.get("name") not in TOURS or a["verb"] not in ("Move", "MoveIn", "Observe"):
            out.append(a)
            kept.append(i)
            went = wv.world.place(wv.canonical(tgt["name"])) if tgt and tgt.get("kind") != "object" \
                and a["verb"] in PLACE_VISITS else None
            if went is not None and went.entry.category == "room":
                been.append(went.name)
            if went is not None and len({loc.floor for loc in went.locations}) == 1:
                went_floor, went_at = went.locations[0].floor, (went.locations[0].x, went.locations[0].y)
            elif _floor_step(a):        # 上楼 / 下楼: the next floor the elevator serves (place_targets)
                up_down = next_floor(lift_floors(wv), went_floor, a["direction"])
                if up_down is not None:
                    went_floor, went_at = up_down, None
            continue
        floor = went_floor
        for n in tgt.get("in") or []:
            wp = wv.world.place(wv.canonical(n))
            if wp is not None and wp.entry.category == "floor" and wp.locations:
                floor = wp.locations[0].floor
        rooms = _rooms_in_visit_order(wv, floor, went_at if floor == went_floor else None)
        if not rooms:
            raise PlanningError("unknown_place", f"{a['verb']} (action {i + 1}): floor {floor} has no rooms", i,
                                zh=f"{zh_step(a['verb'], i)}：{floor}楼没有房间")
        if tgt["name"] == OTHER_ROOMS:
            left = [r for r in rooms if r not in been]
            if not left:
                done = list(dict.fromkeys(r for r in been if r in rooms))
                raise PlanningError("unknown_place", f"{a['verb']} (action {i + 1}): no other rooms on floor {floor}: "
                                                     f"the robot has been in {', '.join(done)}", i,
                                    zh=f"{zh_step(a['verb'], i)}：{floor}楼没有其他房间了（已去过 {'、'.join(done)}）")
            rooms = left
        then = actions[k + 1] if k + 1 < len(actions) else None
        look = then if (a["verb"] != "Observe" and then is not None and then["verb"] == "Observe"
                        and not then.get("target")) else None
        if look is not None:
            skip = k + 1
        for name in rooms:
            out.append({**a, "target": {**tgt, "name": name, "in": []}})
            kept.append(i)
            if look is not None:
                out.append(look)
                kept.append(origin[k + 1])
    return out, kept


def _rooms_in_visit_order(wv: Any, floor: Optional[int], start: Optional[tuple[float, float]]) -> list[str]:
    """The rooms of ``floor``, each next the one whose door is nearest the last, the first nearest
    ``start`` (None: the elevator there, where the robot comes out on that floor)."""
    doors = {}
    for name, wp in wv.world.places.items():
        loc = wp.location_on(floor) if wp.entry.category == "room" else None
        if loc is not None:
            doors[name] = loc.doors[0][:2] if loc.doors else (loc.x, loc.y)
    here = start
    if here is None:
        lift = wv.location("电梯", floor)
        here = (lift.x, lift.y) if lift is not None else (0.0, 0.0)
    order = []
    while doors:
        name = min(doors, key=lambda n: (math.hypot(doors[n][0] - here[0], doors[n][1] - here[1]), n))
        here = doors.pop(name)
        order.append(name)
    return order


# where the thing a Take puts back was taken from: 放回原处, 放回去 (a lexicon place of category
# "origin"); the planner makes it the spot of the thing itself (world_facts: home/1)
ORIGIN_PLACE = "原处"


def put_back(actions: list[dict[str, Any]], wv: Any) -> list[dict[str, Any]]:
    """放回原处, 把包裹放回去: a Take to 原处 puts the thing where it was, a spot of its own, not a
    place of the map: its target becomes that spot, an object target (``world_facts`` places one
    where each thing the Command names was, ``command.lp`` picks the one of the thing put back)."""
    if wv is None:
        return actions
    out = []
    for a in actions:
        tgt = a.get("target")
        if a["verb"] == "Take" and tgt and tgt.get("kind") != "object" and wv.canonical(tgt["name"]) == ORIGIN_PLACE:
            a = {**a, "target": {**tgt, "name": ORIGIN_PLACE, "kind": "object", "relation": "to", "in": []}}
        out.append(a)
    return out


def carry_to_places(actions: list[dict[str, Any]], origin: list[int], wv: Any,
                    holding: Optional[str] = None) -> tuple[list[dict[str, Any]], list[int]]:
    """A Take of an object to a place the world knows or to a way in (把包裹搬到a301, 把包裹带回起点,
    把危险品拿到门口), not into or onto a thing, is done as said: pick it up, go there, put it down.
    One to a side and no place (把包裹放到左边, 放到那边 + 1Left) picks it up, turns to that side and
    puts it down. With nothing named, what the clamp holds is carried (放到a301). Each keeps the
    Command action it comes from in ``origin``. The walk there is marked ``carry_leg``: what is
    named after it is not looked for where it ends (把包裹和危险品搬到a301)."""
    out: list[dict[str, Any]] = []
    kept: list[int] = []
    for j, (a, i) in enumerate(zip(actions, origin)):
        tgt = a.get("target")
        if a["verb"] == "Take" and not a.get("object") and tgt and tgt.get("kind") != "object" and wv is not None \
                and wv.world.place(wv.canonical(tgt["name"])) is not None:
            # 放到a301 with a thing held (拿起包裹然后放到a301 names it; held since an earlier
            # command it is not named): carry what the clamp holds there, set it down (it did
            # nothing: every goal held); with nothing held or taken before, it is refused
            if not holding and not any(b["verb"] in ("PickUp", "TakeOut", "Clamp", "Take") and b.get("object")
                                       for b in actions[:j]):
                raise PlanningError("not_holding", f"Take (action {i + 1}): not holding anything to put at "
                                                   f"{tgt['name']}", i,
                                    zh=f"{zh_step('Take', i)}：没有夹着东西，放不到{tgt['name']}")
            bare = {k: None for k in a}
            out += [{**bare, "verb": "Move", "target": {**tgt, "relation": "to"}, "speed": a.get("speed"),
                     "gait": a.get("gait"), "carry_leg": True},
                    {**bare, "verb": "PutDown", "use": a.get("use")}]
            kept += [i, i]
        elif a["verb"] == "Take" and a.get("object") and tgt and wv is not None and (
                (tgt.get("kind") != "object" and wv.world.place(wv.canonical(tgt["name"])) is not None)
                or (tgt["name"] in ENTRANCE_WORDS and not wv.world.objects_named(tgt["name"]))):
            # 把危险品拿到门口 (a306的门口): a way in, as a Move to it names it (place_targets: a bare
            # 门口 is the door of the room the thing lay in)
            bare = {k: None for k in a}
            out += [{**a, "verb": "PickUp", "target": None},
                    {**bare, "verb": "Move", "target": {**tgt, "relation": "to"}, "speed": a.get("speed"),
                     "gait": a.get("gait"), "carry_leg": True},
                    {**bare, "verb": "PutDown", "object": a["object"], "use": a.get("use")}]
            kept += [i, i, i]
        elif a["verb"] == "Take" and a.get("object") and not tgt and a.get("direction") in SIDE_TURNS:
            # 把包裹放到左边 (or 放到那边 + 1Left): taken up if not held, set down on that side
            bare = {k: None for k in a}
            out.append({**a, "verb": "PickUp", "direction": None})
            kept.append(i)
            if SIDE_TURNS[a["direction"]]:
                out.append({**bare, "verb": "Turn", "direction": SIDE_TURNS[a["direction"]]})
                kept.append(i)
            out.append({**bare, "verb": "PutDown", "object": a["object"], "use": a.get("use")})
            kept.append(i)
        else:
            out.append(a)
            kept.append(i)
    return out, kept


# the turn that faces a side before setting a thing down there (forward: none)
SIDE_TURNS = {"forward": None, "left": "left", "right": "right", "backward": "backward"}


# verbs whose place the robot goes to (an Observe of a room looks in it from inside): the room
# and the floor the Command has taken it to, for the actions after
PLACE_VISITS = ("Move", "MoveIn", "MoveBack", "Observe")


def place_targets(actions: list[dict[str, Any]], wv: Any, state: dict[str, Any],
                  origin: Optional[list[int]] = None) -> list[dict[str, Any]]:
    """Targets as the world names them.

    - The way into a place: a Move, MoveIn, MoveBack or Observe whose target is the entrance of
      a place the world knows (a306门口, 去a306房间门口: 门口 in a306, 维视酒店门前) goes to that
      place's 门口 (planning.world: just outside its door), or, for a place without a door (an
      outdoor spot), to the place itself; a MoveIn goes through it into the place (从a306门口进去).
      A bare 门口 or 门 (靠近门口) is the door of the room the Command went to last, else of the
      room the robot is in; one pointed at (去那边的门口 + 1Right: ``dir``) is the nearest door on
      that side of the robot. 大门口 (大门) alone is the building's.
    - The end: 尽头 (走廊尽头, 沿着走廊走到尽头) is the end of the corridor named, else of the one
      the robot is in, that lies ahead of the robot; 去走廊西头 (the corridor, west) is its west end.
    - The room: a Leave or an Observe of 房间 (退出房间, 检查这个房间) is of the room the Command went
      to last, else of the room the robot is in. A room on a side, said or pointed at (检查左边的房间,
      进入那个房间 + 1Right: ``dir``), is the one whose door is nearest on that side of the robot.
    - Out: a Leave of no place, no way and no distance (出去, 离开) in a room is of that room (the
      room the Command went to last, else the one the robot is in); elsewhere it is unchanged.
    - Up or down: a Move up or down with no place and no distance (上楼, 下楼) goes to the next
      floor the elevator comes out on above or below the one the robot is on by then; past the top
      or the bottom floor, a PlanningError ``no_route`` names the floors there are (its source:
      ``origin[i]``, the Command action the i-th comes from, when given).

    Sides and "ahead" are the robot's as it will stand when the action comes (PoseTrack):
    掉头然后走到走廊尽头 is the end ahead after turning round. Any other action is unchanged, and so
    is an entrance of a place the world does not know, or a bare one with no room to take it from
    (planning reports those)."""
    if wv is None:
        return actions
    from planning.world.world import ENTRANCE

    def entrance_of(name: str, enter: bool = False):
        wp = wv.world.place(wv.canonical(name))
        if wp is None or not wp.locations:
            return None
        return wp if enter else wv.world.place(wp.name + ENTRANCE) or wp

    pose, floor = state["pose"], state.get("floor")
    # pointing and "ahead" are seen from where the robot will stand when the action comes
    # (PoseTrack: after the places gone to and the turns before it), else from where it stands now
    now = SideView(float(pose["x"]), float(pose["y"]), float(pose["yaw"]), floor, None)

    def room_ahead(i: int, a: dict[str, Any]) -> bool:
        """左转进入房间: a room said with no name, no side and no place, right after a turn: the
        one whose door is then ahead."""
        tgt = a.get("target")
        return i > 0 and bool(tgt) and tgt["name"] in ROOM_WORDS and not tgt.get("dir") and not tgt.get("in") \
            and a["verb"] in ("Move", "MoveIn") and actions[i - 1]["verb"] in ("Turn", "TurnAround")

    track = PoseTrack(state, wv, floor) if any(
        i > 0 and a.get("target") and (a["target"].get("dir") or "尽头" in a["target"]["name"] or room_ahead(i, a)
                                       or a["target"]["name"].endswith((NEAR_END, FAR_END))
                                       or a["target"]["name"] in WALL_WORDS or neighbour_word(a["target"]["name"])[0])
        or i > 0 and a.get("distance") and not a.get("target") and a["verb"] in ("Move", "MoveBack")
        for i, a in enumerate(actions)) else None

    def doors_seen(at: SideView):
        """(the 门口 place, distance, bearing) of each room door on the floor of ``at``, seen from it."""
        for wp in wv.world.places.values():
            room = wv.world.place(wp.name.removesuffix(ENTRANCE)) if wp.entry.category == "entrance" else None
            loc = room.location_on(at.floor) if room is not None else None
            if loc is not None and loc.doors:
                yield (wp, *at.bearing(loc.doors[0][0], loc.doors[0][1]))

    def door_at(at: SideView) -> Optional[str]:
        """The room whose door the robot at ``at`` stands at (within AT_DOOR_M of it), else None."""
        near = min(((d, wp.name.removesuffix(ENTRANCE)) for wp, d, _ in doors_seen(at)
                    if wv.world.place(wp.name.removesuffix(ENTRANCE)).entry.category == "room"), default=None)
        return near[1] if near is not None and near[0] <= AT_DOOR_M else None

    def door_towards(side: str, at: SideView):
        """The 门口 of the nearest door on ``side`` of the robot at ``at`` (left, right, forward,
        backward), on its floor; the side is that of the door itself, in the wall. Left or right,
        a door ahead comes before one behind (in a corridor every door is nearly ahead or behind)."""
        best = None
        for wp, d, b in doors_seen(at):
            sides = _sides(b)
            rank = (side in ("left", "right") and "forward" not in sides, d)
            if side in sides and (best is None or rank < best[0]):
                best = (rank, wp)
        return best[1] if best else None

    def door_ahead(at: SideView):
        """The 门口 of the nearest door in front of the robot at ``at``, at most DOOR_ASIDE_M to the
        side of its heading (turned to face a corridor wall, the door in that wall near it)."""
        best = None
        for wp, d, b in doors_seen(at):
            ahead, aside = d * math.cos(math.radians(b)), d * math.sin(math.radians(b))
            if ahead > 0 and abs(aside) <= DOOR_ASIDE_M and (best is None or d < best[0]):
                best = (d, wp)
        return best[1] if best else None

    def corridor_ends(corridor: Optional[str], at: SideView) -> list:
        """The ends of ``corridor`` (None: the one the robot is in) on the robot's floor, with
        their locations there."""
        if corridor is None:
            corridor = next((p for p in wv.places_at(at.x, at.y, at.floor)
                             if wv.world.place(p).entry.category == "corridor"), None)
        wp = wv.world.place(wv.canonical(corridor)) if corridor else None
        if wp is None:
            return []
        ends = [(e, e.location_on(at.floor)) for e in (wv.world.place(wp.name + w) for w in END_WORDS)
                if e is not None]
        return [(e, loc) for e, loc in ends if loc is not None]

    def end_ahead(corridor: Optional[str], at: SideView):
        """The end of ``corridor`` (None: the one the robot is in) that lies ahead of the robot."""
        ends, yaw = corridor_ends(corridor, at), math.radians(at.yaw)
        if not ends:
            return None
        return max(ends, key=lambda el: (el[1].x - at.x) * math.cos(yaw) + (el[1].y - at.y) * math.sin(yaw))[0]

    def end_by_distance(corridor: Optional[str], at: SideView, far: bool):
        """The end of ``corridor`` (None: the one the robot is in) nearest the robot, or with
        ``far`` the farthest (走廊远头: the other end)."""
        ends = corridor_ends(corridor, at)
        if not ends:
            return None
        return (max if far else min)(ends, key=lambda el: math.hypot(el[1].x - at.x, el[1].y - at.y))[0]

    def room_beside(word: str, room: Optional[str], at: SideView, side: Optional[str] = None,
                    nth: int = 1) -> Optional[str]:
        """The room next door to ``room`` (隔壁: their walls touch along one side; of two, the one
        whose door is nearer the robot) or across the corridor from it (对面: its door in the other
        wall, its middle nearest along the corridor); with no room, the one whose door the robot
        stands at. 近处 (最近的房间) is the room whose door is nearest the robot, other than
        ``room``, on ``side`` of it when one is said (下一个房间: the nearest ahead); ``nth`` counts
        on from it (右边第二个房间), and on the left or the right the doors ahead (or beside the robot)
        come first, as in ``door_towards``. Rooms only, not the elevator or the stairs."""
        rooms, bearings = {}, {}
        for wp, d, b in doors_seen(at):
            name = wp.name.removesuffix(ENTRANCE)
            room_place = wv.world.place(name)
            loc = room_place.location_on(at.floor)
            if loc is not None and loc.rect is not None and room_place.entry.category == "room":
                rooms[name] = (loc, d)      # rooms only: the elevator and the stairs have doors too
                bearings[name] = b
        if NEIGHBOUR_WORDS[word] == "nearest":
            # (a door beside the robot, up to a metre behind its centre, is not behind it)
            ranked = sorted(((side in ("left", "right") and d * math.cos(math.radians(bearings[name])) < -1.0, d),
                             name) for name, (_, d) in rooms.items() if name != room
                            and (side is None or side in _sides(bearings[name])))
            return ranked[nth - 1][1] if len(ranked) >= nth else None
        if room not in rooms:
            near = min(rooms.items(), key=lambda r: r[1][1], default=None)
            room = near[0] if near is not None and near[1][1] <= DOOR_ASIDE_M else None
        if room is None:
            return None
        (x0, y0, x1, y1), (_, _, wall) = rooms[room][0].rect, rooms[room][0].doors[0]
        best = None
        for name, (loc, d) in rooms.items():
            a0, b0, a1, b1 = loc.rect
            owall = loc.doors[0][2]
            if name == room:
                continue
            if NEIGHBOUR_WORDS[word] == "next":
                touch_x = min(abs(a0 - x1), abs(x0 - a1)) <= NEXT_DOOR_GAP_M and min(b1, y1) - max(b0, y0) > 1.0
                touch_y = min(abs(b0 - y1), abs(y0 - b1)) <= NEXT_DOOR_GAP_M and min(a1, x1) - max(a0, x0) > 1.0
                rank = d if (touch_x or touch_y) else None
            else:
                # the room facing it: centres along the corridor nearest (a303 faces a308, though
                # a309's door is nearer a303's)
                along = abs((a0 + a1) - (x0 + x1)) / 2 if wall in ("north", "south") else abs((b0 + b1) - (y0 + y1)) / 2
                rank = along if owall != wall and along <= ACROSS_M else None
            if rank is not None and (best is None or rank < best[0]):
                best = (rank, name)
        return best[1] if best else None

    here = next((p for p in wv.places_at(pose["x"], pose["y"], floor) if wv.world.place(p + ENTRANCE)), None)
    floors = lift_floors(wv)
    out = []
    for i, a in enumerate(actions):
        tgt = a.get("target")
        at = (track.view if track is not None else None) or now
        if a["verb"] in ("PickUp", "TakeOut", "Clamp", "Cut", "Take") and (a.get("object") or {}).get("name") \
                and not a["object"].get("at"):
            # 拿起易燃物然后离开 (把易燃物搬出去), 把危险品拿到门口: the room the thing lies in. The
            # planner takes the one in the room the robot is in by then, else the nearest to where
            # it stands now
            near = sorted((math.hypot(o["x"] - now.x, o["y"] - now.y), wv.canonical(o["place"]))
                          for o in wv.objects() if o.get("floor") == floor and o.get("place")
                          and not o.get("inside") and names_thing(a["object"]["name"], o))
            rooms = [room for _, room in near]
            if here not in rooms and rooms and wv.world.place(rooms[0] + ENTRANCE):
                here = rooms[0]
        if _bare_leave(a) and here:
            # 出去, 离开, 撤离 in a room (or after going into one): out of it (it walked a metre back)
            a = {**a, "target": {"name": here, "kind": "indoor", "relation": "from", "in": [], "dir": None}}
            tgt = a["target"]
        if tgt and a["verb"] in ("Move", "MoveBack") and tgt["name"] in WALL_WORDS and not tgt.get("in") \
                and not wv.world.objects_named(tgt["name"]) and at.floor in wv.world.floors:
            # 往前走到墙边, 向左走到墙边: walk that way until the wall (the free way on the grid)
            way = a.get("direction") if a.get("direction") in CRAB_HEADING else \
                "backward" if a["verb"] == "MoveBack" else "forward"
            free = free_ahead_m(wv.world.floors[at.floor], at.x, at.y, at.yaw + CRAB_HEADING[way]) - WALL_GAP_M
            source = origin[i] if origin else i
            if free < robot_data()["distance_m"]["little"] / 3:
                raise PlanningError("no_route", f"{a['verb']} (action {source + 1}): the wall is right there "
                                                f"({way}): no way to walk to it", source,
                                    zh=f"{zh_step(a['verb'], source)}：{zh_word(way)}已经是墙了")
            a = {**a, "target": None, "direction": way, "distance": {"m": round(free, 2)}}
            tgt = None
        if a["verb"] in ("Move", "MoveBack") and not tgt and a.get("direction") in CRAB_HEADING \
                and a.get("distance") and not (track is not None and track.lost) and at.floor in wv.world.floors \
                and state.get("floor_reported", True):
            # 向前走十米 with a wall three metres ahead: refused before the robot walks into it
            way, metres = a["direction"], walk_metres(a)
            free = free_walk_m(wv.world.floors[at.floor], at.x, at.y, at.yaw + CRAB_HEADING[way])
            if metres > free + WALK_SLACK_M:
                source = origin[i] if origin else i
                to_wall = f"往{zh_word(way).removesuffix('方').removesuffix('边')}走到墙边"
                raise PlanningError("no_route", f"{a['verb']} (action {source + 1}): a wall or an obstacle is "
                                                f"{max(free, 0):.1f} m {way}; no way to walk {metres:g} m", source,
                                    zh=f"{zh_step(a['verb'], source)}：{zh_word(way)}约 {max(free, 0):.1f} 米就是墙或"
                                       f"障碍物，走不了 {metres:g} 米（可以说“{to_wall}”）")
        counted = _counted_floors(a)
        if counted is not None:
            a = _floor_counted(a, counted, floor, floors, origin[i] if origin else i)
            tgt = a["target"]
        if tgt and tgt.get("kind") == "object" and a["verb"] in ENTRANCE_VERBS:
            wp = wv.world.place(tgt["name"]) if not wv.world.objects_named(tgt["name"]) else None
            if wp is not None and wp.locations:
                # 去走廊东头然后进入左边的房间: a place of the world that the parser took for a thing
                a = {**a, "target": {**tgt, "kind": wp.kind}}
                tgt = a["target"]
        pointed = door_towards(tgt["dir"], at) if tgt and tgt["name"] in ROOM_WORDS and tgt.get("dir") \
            and not tgt.get("in") and at.floor is not None and a["verb"] in ("Move", "MoveIn", "Observe", "Leave") \
            else door_ahead(at) if room_ahead(i, a) and not here and at.floor is not None else None
        if pointed is not None:
            # 进入那个房间 + 1Right, 检查左边的房间: the room whose door is nearest on that side
            a = {**a, "target": {**tgt, "name": pointed.name.removesuffix(ENTRANCE), "kind": "indoor", "in": [],
                                 "dir": None}}
            tgt = a["target"]
        word, nth, door = neighbour_word(tgt["name"]) if tgt else (None, 1, False)
        if word and not tgt.get("in") and at.floor is not None:
            nearest = NEIGHBOUR_WORDS[word] == "nearest"
            beside = room_beside(word, here, at, tgt.get("dir") if nearest else None, nth)
            if beside is None:
                source = origin[i] if origin else i
                said = word if not nearest else "房间" if nth == 1 else \
                    f"{zh_word(tgt.get('dir') or 'forward')}第{nth}个房间"
                raise PlanningError("unknown_place", f"{a['verb']} (action {source + 1}): no room is {tgt['name']} "
                                                     f"here; say which (去a306)", source,
                                    zh=f"{zh_step(a['verb'], source)}：这里没有{said}，请说是哪个房间（如 去a306）")
            a = {**a, "target": {**tgt, "name": beside + (ENTRANCE if door else ""), "kind": "indoor", "in": [],
                                 "dir": None}}
            tgt = a["target"]
        if tgt and a["verb"] in ("Leave", "Observe", "Move", "MoveIn") and tgt["name"] in ROOM_WORDS and here \
                and not tgt.get("dir") and not tgt.get("in"):
            # 走到房间中央 (preprocess: 房间) in a306: a306's own point
            a = {**a, "target": {**tgt, "name": here, "kind": "indoor", "in": []}}
        elif tgt and a["verb"] in ("Move", "MoveIn") and tgt["name"] in ROOM_WORDS and not tgt.get("in") \
                and not tgt.get("dir") and not here and not wv.world.place(tgt["name"]) and door_at(at):
            # 进入房间 (进去) at a room's door (去a306门口 before): into that room
            a = {**a, "target": {**tgt, "name": door_at(at), "kind": "indoor", "relation": "into", "in": []}}
            tgt = a["target"]
        elif tgt and a["verb"] in ("Move", "MoveIn") and tgt["name"] in ROOM_WORDS and not tgt.get("in") \
                and not tgt.get("dir") and not here and not wv.world.place(tgt["name"]):
            # 进入房间 in the corridor (or 左转进入房间 with no door ahead): which room is not said
            source = origin[i] if origin else i
            raise PlanningError("unknown_place", f"{a['verb']} (action {source + 1}): {tgt['name']} names no room "
                                                 f"here; say which (进入a306) or point at it (进入那个房间)", source,
                                zh=f"{zh_step(a['verb'], source)}：请说是哪个房间（如 进入a306），或指向它（进入那个房间）")
        elif tgt and a["verb"] in ("Leave", "Observe") and tgt["name"] in ROOM_WORDS and not tgt.get("in"):
            # 走出房间 in the corridor: no room to take it from (not an unknown place 房间)
            source = origin[i] if origin else i
            example = f"{'离开' if a['verb'] == 'Leave' else '检查'}a306"
            raise PlanningError("unknown_place", f"{a['verb']} (action {source + 1}): the robot is in no room, "
                                                 f"so {tgt['name']} names none; say which ({example})", source,
                                zh=f"{zh_step(a['verb'], source)}：机器人不在房间里，请说是哪个房间（如 {example}）")
        elif tgt and a["verb"] in ENTRANCE_VERBS:
            name, inside = tgt["name"], list(tgt.get("in") or [])
            wp = None
            enter = a["verb"] == "MoveIn"      # 从a306门口进去: through the door, into the room
            if inside and inside[-1] in ROOM_WORDS:
                inside.pop()                    # 那个房间的门口: a door, the pointing says which
            named = wv.world.place(wv.canonical(name))
            if name == "尽头" or (name.endswith("尽头") and named is None):
                wp = end_ahead(inside.pop() if inside else name[:-2] or None, at)
            elif name.endswith((NEAR_END, FAR_END)) and named is None:
                wp = end_by_distance(inside.pop() if inside else name[:-2] or None, at, name.endswith(FAR_END))
            elif named is not None and named.entry.category == "corridor" and a.get("direction") in COMPASS_ENDS:
                wp = wv.world.place(named.name + COMPASS_ENDS[a["direction"]])     # 去走廊西头: its west end
                if wp is not None:
                    a = {**a, "direction": None}
            elif name in ENTRANCE_WORDS and not inside and tgt.get("dir") and at.floor is not None:
                wp = door_towards(tgt["dir"], at)
            elif name in ("大门口", "大门") and not inside:
                wp = entrance_of(wv.world.building, enter)      # 去大门口: the building's, not a room's
            elif name in ENTRANCE_WORDS and inside:
                wp = entrance_of(inside.pop(), enter)
            elif name in ("门口", "门") and not wv.world.objects_named(name):
                wp = entrance_of(here, enter) if here else None
            elif named is None:     # not a place of its own (东门, 电梯口)
                word = next((w for w in ENTRANCE_WORDS if name.endswith(w) and len(name) > len(w)), None)
                wp = entrance_of(name[:-len(word)], enter) if word else None
            if wp is not None:
                relation = tgt.get("relation") if a["verb"] == "Observe" else "into" if enter else "to"
                a = {**a, "target": {**tgt, "name": wp.name, "kind": wp.kind, "relation": relation, "in": inside}}
        elif _floor_step(a) and floor in floors:
            to = next_floor(floors, floor, a["direction"])
            if to is None:
                source = origin[i] if origin else i
                side = "above" if a["direction"] == "up" else "below"
                raise PlanningError("no_route", f"{a['verb']} (action {source + 1}): no floor {side} floor {floor}: "
                                    f"the elevator serves floors {', '.join(map(str, floors))}", source,
                                    zh=f"{zh_step(a['verb'], source)}：{floor}楼{'以上' if side == 'above' else '以下'}"
                                       f"没有楼层，电梯只到 {'、'.join(map(str, floors))} 楼")
            a = {**a, "direction": None,
                 "target": {"name": f"{to}楼", "kind": "indoor", "relation": "to", "in": [], "dir": None}}
        at_door = (a.get("object") or {}).get("at") or {}
        if at_door.get("name") in ("门口", "门") and not wv.world.objects_named(at_door["name"]):
            # 把a306门口的东西拿起来, 去a306把门口的东西拿起来: the door of the room said, or gone to
            room = (at_door.get("in") or [None])[-1] or here
            door = wv.world.place(wv.canonical(room) + ENTRANCE) if room else None
            if door is not None:
                a = {**a, "object": {**a["object"], "at": {**at_door, "name": door.name, "kind": "indoor", "in": []}}}
        tgt = a.get("target")
        if tgt and a["verb"] in PLACE_VISITS and tgt.get("kind") != "object":
            went = wv.world.place(wv.canonical(tgt["name"]))
            if went is not None and wv.world.place(went.name + ENTRANCE):
                here = went.name
            if went is not None and len({loc.floor for loc in went.locations}) == 1:
                floor = went.locations[0].floor
        if track is not None:
            track.advance(a)
        out.append(a)
    return out


MANIPULATION_VERBS = ("PutUp", "PutDown", "Take", "TakeOut", "TakeBack", "Clamp", "Cut", "Loosen",
                      "Stretch", "PickUp")


def concerns(actions: list[dict[str, Any]], state: dict[str, Any]) -> tuple[str, ...]:
    """The program parts besides base this Command needs: ``places`` (objects and places of the
    world) and ``manipulation`` (limbs and tools). Fewer parts, less grounding."""
    out = []
    if needs_world(actions, state):
        out.append("places")
    rest = {"clamp": "closed", "scissors": "closed", "speculum": "retracted"}
    if (any(a["verb"] in MANIPULATION_VERBS or a.get("use") == "speculum" for a in actions)
            or state.get("holding") or any(state["tools"].get(t) != s for t, s in rest.items())):
        out.append("manipulation")
    return tuple(out)


def horizon_hint(actions: list[dict[str, Any]]) -> int:
    """A guess at the plan length, so that one ground call usually covers the whole plan."""
    hint = robot_data()["plan_length_hint"]
    return sum(hint.get(a["verb"], 1) for a in actions)


def needs_world(actions: list[dict[str, Any]], state: dict[str, Any]) -> bool:
    """Whether planning needs the world: objects and places, 上楼/下楼 (the next floor), 出去
    (the room the robot is in), and a walk by a distance on a floor of the map (its walls)."""
    return bool(state.get("holding")) or any(
        a.get("object") or a.get("target") or _floor_step(a) or _bare_leave(a)
        or (state.get("floor") and a["verb"] in ("Move", "MoveBack") and a.get("distance")) for a in actions)


def _bare_leave(a: dict[str, Any]) -> bool:
    """离开, 出去, 撤离: a Leave of no place, no way, no distance and no time."""
    return a["verb"] == "Leave" and not a.get("target") and not a.get("direction") \
        and not a.get("distance") and not a.get("duration_s")


def lift_floors(wv: Any) -> list[int]:
    """The floors the elevator serves (those with an N楼 place), bottom first."""
    return sorted(n for n in wv.world.floors if wv.world.place(f"{n}楼") is not None)


def next_floor(floors: list[int], floor: Optional[int], direction: str) -> Optional[int]:
    """The floor 上楼 (``up``) or 下楼 (``down``) goes to from ``floor``; None past the end."""
    if floor not in floors:
        return None
    k = floors.index(floor) + (1 if direction == "up" else -1)
    return floors[k] if 0 <= k < len(floors) else None


_FLOOR_COUNT = re.compile(r"([一二两三四五六七八九]|\d{1,2})层(?:楼)?")
_CN_DIGITS = {c: k for k, c in enumerate("零一二三四五六七八九")} | {"两": 2}


WALK_SLACK_M = 0.15      # a walk by a distance this much longer than the free way is still walked


def walk_metres(a: dict[str, Any]) -> float:
    """How far a walk by a distance goes (两步: two steps of the gait; 一点: a little), metres."""
    dist, m = a.get("distance") or {}, robot_data()["distance_m"]
    return float(dist["m"] if "m" in dist else m["step"] * dist["steps"] if "steps" in dist
                 else m["little"] if dist.get("amount") == "little" else m["default_move"])


def free_walk_m(floor: Any, x: float, y: float, heading_deg: float, limit_m: float = 60.0) -> float:
    """How far the robot at (x, y) can walk along ``heading_deg`` before its body meets a wall or
    an obstacle: on the grid grown by its radius (``free_ahead_m``). Standing inside the grown
    grid already (next to furniture it went up to), on the occupancy grid up to the first blocked
    cell, less its radius: a walk away from the furniture is free."""
    row, col = floor.to_cell(x, y)
    if not (floor.in_bounds(row, col) and floor.inflated[row, col]):
        return free_ahead_m(floor, x, y, heading_deg, limit_m)
    step = floor.resolution_m
    c, s = math.cos(math.radians(heading_deg)), math.sin(math.radians(heading_deg))
    d = 0.0
    while d < limit_m:
        row, col = floor.to_cell(x + (d + step) * c, y + (d + step) * s)
        if not floor.in_bounds(row, col) or floor.grid[row, col]:
            break
        d += step
    return d - floor.clearance_m


def free_ahead_m(floor: Any, x: float, y: float, heading_deg: float, limit_m: float = 60.0) -> float:
    """How far the robot at (x, y) can walk along ``heading_deg`` (map frame) before the floor's
    grown grid (obstacles widened by the robot's radius) is blocked or ends, in steps of a cell."""
    step = floor.resolution_m
    c, s = math.cos(math.radians(heading_deg)), math.sin(math.radians(heading_deg))
    grid = floor.inflated
    d = 0.0
    while d < limit_m:
        row, col = floor.to_cell(x + (d + step) * c, y + (d + step) * s)
        if not floor.in_bounds(row, col) or grid[row, col]:
            break
        d += step
    return d


def _counted_floors(a: dict[str, Any]) -> Optional[int]:
    """How many floors a Move up or down to N层 goes (上两层楼, 下楼一层: the language stage's Move
    down, target 两层); None for any other action (去三层 is floor 3, by its number)."""
    tgt = a.get("target")
    m = _FLOOR_COUNT.fullmatch(tgt["name"]) if a["verb"] == "Move" and tgt and a.get("direction") in ("up", "down") \
        else None
    if m is None:
        return None
    n = int(m.group(1)) if m.group(1).isdigit() else _CN_DIGITS[m.group(1)]
    return n if n > 0 else None


def _floor_counted(a: dict[str, Any], n: int, floor: Optional[int], floors: list[int], source: int) -> dict[str, Any]:
    """The Move to the floor ``n`` floors above or below ``floor`` (by number: 3楼 down two is 1楼),
    or a PlanningError ``no_route`` when the robot is on no floor or the elevator serves none there."""
    up = a["direction"] == "up"
    way_zh, way = ("往上", "above") if up else ("往下", "below")
    count_zh = "两" if n == 2 else "一二三四五六七八九"[n - 1] if n < 10 else str(n)
    if floor is None or floor == OUTDOOR:
        raise PlanningError("no_route", f"{a['verb']} (action {source + 1}): the robot is on no floor of the "
                                        f"building, so {n} floors {way} names none; say which floor (去3楼)", source,
                            zh=f"{zh_step(a['verb'], source)}：机器人不在楼里，数不出{way_zh}{count_zh}层；请说去几楼（如 去3楼）")
    to = floor + n if up else floor - n
    if to not in floors:
        served = "、".join(map(str, floors))
        raise PlanningError("no_route", f"{a['verb']} (action {source + 1}): {n} floor{'s' if n > 1 else ''} {way} floor {floor} is "
                                        f"floor {to}, which the elevator does not serve (floors "
                                        f"{', '.join(map(str, floors))})", source,
                            zh=f"{zh_step(a['verb'], source)}：{floor}楼{way_zh}{count_zh}层是{to}楼，"
                               f"电梯只到 {served} 楼")
    return {**a, "direction": None, "target": {"name": f"{to}楼", "kind": "indoor", "relation": "to", "in": [],
                                                "dir": None}}


def _floor_step(a: dict[str, Any]) -> bool:
    """A Move up or down with no place and no distance: 上楼, 下楼 (to the next floor)."""
    return a["verb"] == "Move" and not a.get("target") and a.get("direction") in ("up", "down") \
        and not a.get("distance")


def robot_facts() -> list[Symbol]:
    """The robot's limits, speeds and durations as facts (a fresh list; the same every call)."""
    return list(_robot_facts())


@lru_cache(maxsize=1)
def _robot_facts() -> tuple[Symbol, ...]:
    r = robot_data()
    out = [fact("preferred_gait", r["preferred_gait"]), fact("lifted_gait", r["lifted_gait"]),
           fact("speed_max", r["speed_mm_s"]["max"]),
           fact("little_mm", mm(r["distance_m"]["little"])), fact("step_mm", mm(r["distance_m"]["step"])),
           fact("default_move_mm", mm(r["distance_m"]["default_move"])),
           fact("default_turn", ddeg(r["default_turn_deg"])), fact("little_turn", ddeg(r["little_turn_deg"])),
           fact("default_keep", int(r["default_keep_s"] * 1000)),
           fact("body_rotate_max", ddeg(r["body_rotate"]["max_deg"])),
           fact("body_rotate_rate", int(r["body_rotate"]["rate_deg_s"])),
           # the highest the clamp sets a thing down: the body standing, the limb as high as it goes
           fact("reach_top_cm", int(round((r["body_height_m"]["stand"] + r["reach"]["z_m"][1]) * 100)))]
    for level in ("fast", "slow"):
        out.append(fact("speed_level", level, int(r["speed_mm_s"][level])))
    out += [fact("level", int(s)) for s in r["speed_mm_s"]["levels"]]
    out += [fact("speed_cap", int(n), int(v)) for n, v in r["speed_mm_s"]["max_by_lifted_limbs"].items()]
    out += [fact("turn_rate", g, int(v)) for g, v in r["turn_rate_deg_s"].items()]
    out += [fact("dur", Function(k), int(round(v * 1000))) for k, v in r["duration_s"].items()]
    return tuple(out)


def state_facts(state: dict[str, Any]) -> list[Symbol]:
    out = [fact("init", fact("gait", state["gait"])),
           fact("init", fact("speed", int(round(state["speed_mm_s"])))),
           fact("init", fact("height", state["body"].get("height", "stand")))]
    out += [fact("init", fact("limb", limb, st)) for limb, st in state["limbs"].items()]
    out += [fact("init", fact("tool", tool, st)) for tool, st in state["tools"].items()]
    yaw = state["pose"]["yaw"]
    out += [fact("compass", d, ddeg(norm_deg(a - yaw))) for d, a in COMPASS_DEG.items()]
    return out


def _distance_facts(i: int, dist: Optional[dict]) -> list[Symbol]:
    if not dist:
        return []
    if "m" in dist:
        return [fact("cmd_dist_mm", i, mm(dist["m"]))]
    if "steps" in dist:
        return [fact("cmd_dist_steps", i, int(dist["steps"]))]
    if dist.get("amount") == "little":
        return [fact("cmd_dist_little", i)]
    raise PlanningError("bad_value", f"distance {dist!r} is not one of m/steps/amount", i)


def command_facts(actions: list[dict[str, Any]], scene: Scene) -> list[Symbol]:
    out: list[Symbol] = []
    canon = (lambda n: n) if scene.world is None else scene.world.canonical
    for i, a in enumerate(actions):
        out.append(fact("cmd", i, a["verb"]))
        for key, name in (("use", "cmd_use"), ("direction", "cmd_dir"), ("gait", "cmd_gait")):
            if a.get(key):
                out.append(fact(name, i, a[key]))
        out += _distance_facts(i, a.get("distance"))
        if a.get("carry_leg"):                 # carry_to_places: a walk with the thing, not a place to look in
            out.append(fact("carry_leg", i))
        if a.get("thing") is not None:         # each_thing: this one of every such thing
            out.append(fact("cmd_thing", i, Function("o", [Number(a["thing"])])))
        if a.get("nudge"):                     # limb_nudges: a reach point of its own
            out += [fact("cmd_nudge", i, a["nudge"]), fact("reach_point", a["nudge"])]
        if a.get("away_deg") is not None:      # away_from_things: the heading away from a thing
            out.append(fact("compass", a["direction"], ddeg(a["away_deg"])))
        try:
            if a.get("angle_deg") is not None:
                out.append(fact("cmd_angle", i, ddeg(abs(float(a["angle_deg"])))))
            if a.get("duration_s") is not None:
                out.append(fact("cmd_duration", i, int(round(float(a["duration_s"]) * 1000))))
            speed = a.get("speed") or {}
            if "mm_s" in speed:
                out.append(fact("cmd_speed_mm", i, int(round(float(speed["mm_s"])))))
            elif speed.get("level"):
                out.append(fact("cmd_speed_level", i, speed["level"]))
        except (TypeError, ValueError) as exc:
            raise PlanningError("bad_value", f"action {i}: {exc}", i) from exc
        obj = a.get("object")
        if obj:
            out.append(fact("cmd_object", i, obj["name"]))
            # a later name for a thing said before (拿起可疑包裹…放下包裹): the same name, one in the
            # other, or a word for any thing
            for b in actions[:i]:
                m = (b.get("object") or {}).get("name")
                n = obj["name"]
                if m and (m in n or n in m or n in ANY_THING or m in ANY_THING):
                    out.append(fact("names_same", n, m))
            if obj.get("dir"):
                out.append(fact("cmd_object_dir", i, obj["dir"]))
            if obj.get("at"):
                out.append(fact("cmd_object_at", i, canon(obj["at"]["name"])))
        tgt = a.get("target")
        if tgt:
            name = tgt["name"] if tgt.get("kind") == "object" else canon(tgt["name"])
            out.append(fact("cmd_target", i, name, tgt.get("kind") or "indoor", tgt.get("relation") or "to"))
            if name == ORIGIN_PLACE and tgt.get("kind") == "object":
                out.append(fact("origin_word", name))
    return out


def _bearing(state: dict[str, Any], x: float, y: float) -> tuple[float, float]:
    p = state["pose"]
    dx, dy = x - p["x"], y - p["y"]
    return math.hypot(dx, dy), norm_deg(math.degrees(math.atan2(dy, dx)) - p["yaw"])


def _sides(b: float) -> list[str]:
    out = []
    if abs(b) < 90:
        out.append("forward")
    if abs(b) > 90:
        out.append("backward")
    if 0 < b < 180:
        out.append("left")
    if -180 < b < 0:
        out.append("right")
    return out


def end_legs(x: float, y: float, waypoints: list[list[float]]) -> list[tuple[float, float]]:
    """The legs (dx, dy) of a route walked from (x, y), zero-length ones left out: robotsim ends a
    follow_path facing along the last of them."""
    pts = [(x, y)] + [(w[0], w[1]) for w in waypoints]
    return [(b[0] - a[0], b[1] - a[1]) for a, b in zip(pts, pts[1:]) if (a[0], a[1]) != (b[0], b[1])]


TURN_SENSE = {"left": 1, "counterclockwise": 1, "right": -1, "clockwise": -1}
CRAB_HEADING = {"forward": 0.0, "left": 90.0, "right": -90.0, "backward": 180.0}


@dataclass
class SideView:
    """Where the robot will stand when an action's turn comes, to judge the side of a thing from
    (去a306拿起左边的东西: the left as the robot stands in a306)."""

    x: float
    y: float
    yaw: float
    floor: Optional[int]
    place: Optional[str]      # the last place gone to before it, for the refusal's words
    beside: Optional[tuple[str, float, float]] = None   # the thing just gone up to: name, x, y

    def bearing(self, x: float, y: float) -> tuple[float, float]:
        """Distance and bearing (degrees, 0 ahead, counterclockwise) of a map point from here."""
        return math.hypot(x - self.x, y - self.y), norm_deg(math.degrees(math.atan2(y - self.y, x - self.x)) - self.yaw)


class PoseTrack:
    """The robot's pose as a Command's actions go by, before any is planned: a place gone to ends
    on its route's last leg, facing along it (as the realiser leaves it), a turn turns it, and a
    walk by a distance shifts it (the gaits walk sideways without turning). Going up to a thing
    (走到桌子旁边) ends facing it, within reach, as the realiser's approach does, when the floor the
    robot is on by then has one thing of that name (with more, which one the planner takes is
    not known yet, and it is not followed). Leaving a place is not followed. ``view`` is None
    while nothing has moved the robot yet, and once a route cannot be found (planning reports it)."""

    def __init__(self, state: dict[str, Any], wv: Any, floor: Optional[int]):
        p = state["pose"]
        self.state, self.wv = state, wv
        self.x, self.y, self.yaw, self.floor = float(p["x"]), float(p["y"]), float(p["yaw"]), floor
        self.place: Optional[str] = None
        self.beside: Optional[tuple[str, float, float]] = None
        self.moved = self.lost = False

    @property
    def view(self) -> Optional[SideView]:
        if self.lost or not self.moved:
            return None
        return SideView(self.x, self.y, self.yaw, self.floor, self.place, self.beside)

    def advance(self, a: dict[str, Any]) -> None:
        """Move the pose past action ``a`` (its target as place_targets names it)."""
        wv, verb, tgt = self.wv, a["verb"], a.get("target")
        self.beside = None
        if self.lost:
            return
        if a.get("behind"):
            self._behind(a["behind"], tgt["name"])
        elif verb in ("Move", "MoveIn", "MoveBack", "Observe") and tgt and tgt.get("kind") != "object":
            name = wv.canonical(tgt["name"])
            spot = spot_of(name, self.state)
            if spot is None and (wv.world.place(name) is None or name in wv.generic_places()):
                return
            if spot is None and name in wv.places_at(self.x, self.y, self.floor):
                self.place = name                 # already there: no route
                return
            goal: Any = name if spot is None else (spot[0], spot[1], spot[2] if spot[2] is not None else self.floor)
            try:
                r = wv.route((self.x, self.y, self.floor), goal, name)
            except PlanningError:
                self.lost = True
                return
            legs = end_legs(self.x, self.y, r.waypoints)
            if legs:
                self.yaw = math.degrees(math.atan2(legs[-1][1], legs[-1][0]))
            x1, y1, *f = r.waypoints[-1]
            self.x, self.y, self.place, self.moved = float(x1), float(y1), name, True
            self.floor = int(f[0]) if f else self.floor
        elif verb in ("Move", "MoveIn") and tgt and tgt.get("kind") == "object" and not tgt.get("in") \
                and not tgt.get("dir"):
            self._approach(tgt["name"])
        elif verb == "Turn" and a.get("direction") in TURN_SENSE:
            dist = a.get("distance") or {}
            angle = a.get("angle_deg") or (robot_data()["little_turn_deg"] if dist.get("amount") == "little"
                                           else robot_data()["default_turn_deg"])
            self.yaw, self.moved = norm_deg(self.yaw + TURN_SENSE[a["direction"]] * abs(float(angle))), True
        elif verb == "TurnAround" or (verb == "Turn" and a.get("direction") == "backward"):
            self.yaw, self.moved = norm_deg(self.yaw + 180.0), True
        elif verb in ("Move", "MoveBack") and not tgt and a.get("direction") in CRAB_HEADING:
            dist, m = a.get("distance") or {}, robot_data()["distance_m"]
            d = dist["m"] if "m" in dist else m["step"] * dist["steps"] if "steps" in dist \
                else m["little"] if dist.get("amount") == "little" else m["default_move"]
            b = math.radians(self.yaw + CRAB_HEADING[a["direction"]])
            self.x, self.y, self.moved = self.x + float(d) * math.cos(b), self.y + float(d) * math.sin(b), True


    def _behind(self, tgt: dict[str, Any], place: str) -> None:
        """To a thing's far side (or the side said), as the realiser goes (realise.behind_route)."""
        from .realise import Pose, behind_route

        try:
            r, onward = behind_route(self.wv, tgt, place, Pose(self.x, self.y, self.yaw, self.floor),
                                     self.state.get("holding"), 0)
        except PlanningError:
            self.lost = True
            return
        x1, y1, *f = r.waypoints[-1]
        self.x, self.y, self.yaw, self.place, self.moved = float(x1), float(y1), norm_deg(onward), None, True
        self.floor = int(f[0]) if f else self.floor

    def _approach(self, name: str) -> None:
        """Up to the one thing called ``name`` on the robot's floor by then, as Realiser.approach
        goes: a route cut short within reach, then face the thing and step up to it."""
        from .realise import FACE_TOLERANCE_DEG, MIN_WALK_M, approach_route

        things = [o for o in self.wv.objects() if o.get("floor") == self.floor and not o.get("inside")
                  and names_thing(name, o)]
        if len(things) != 1:
            return
        o = things[0]
        try:
            r = approach_route(self.wv, o, self.x, self.y, self.floor)
        except PlanningError:
            self.lost = True
            return
        if r is not None:
            legs = end_legs(self.x, self.y, r.waypoints)
            if legs:
                self.yaw = math.degrees(math.atan2(legs[-1][1], legs[-1][0]))
            self.x, self.y = float(r.waypoints[-1][0]), float(r.waypoints[-1][1])
        qx, qy = footprint_point(o, self.x, self.y)
        d, bearing = math.hypot(qx - self.x, qy - self.y), math.degrees(math.atan2(qy - self.y, qx - self.x))
        if abs(norm_deg(bearing - self.yaw)) > FACE_TOLERANCE_DEG:
            self.yaw = bearing
        step = d - robot_data()["reach"]["standoff_m"]
        if step > MIN_WALK_M:
            self.x += step * math.cos(math.radians(self.yaw))
            self.y += step * math.sin(math.radians(self.yaw))
        self.place, self.moved, self.beside = None, True, (o["name"], o["x"], o["y"])


def side_views(actions: list[dict[str, Any]], scene: Scene) -> dict[int, SideView]:
    """For each action whose object has a side (said or pointed at) and comes after the robot has
    been sent somewhere or turned (PoseTrack): the pose it will have then. Actions judged from
    where the robot stands now are left out."""
    wv = scene.world
    wanted = {i for i, a in enumerate(actions) if i > 0 and (a.get("object") or {}).get("dir") in CRAB_HEADING}
    if wv is None or not wanted:
        return {}
    track = PoseTrack(scene.state, wv, scene.floor if scene.floor is not None else wv.world.start.get("floor"))
    out: dict[int, SideView] = {}
    for i, a in enumerate(actions[:max(wanted)]):
        track.advance(a)
        if i + 1 in wanted and track.view is not None:
            out[i + 1] = track.view
    return out


def footprint_point(o: dict[str, Any], x: float, y: float) -> tuple[float, float]:
    """The point of an object's (axis-aligned) footprint nearest to (x, y): where a limb works on it."""
    size = o.get("size") or [0.1, 0.1, 0.1]
    hx, hy = size[0] / 2, size[1] / 2
    return (min(max(x, o["x"] - hx), o["x"] + hx), min(max(y, o["y"] - hy), o["y"] + hy))


def body_frame(x: float, y: float, yaw_deg: float, px: float, py: float) -> tuple[float, float]:
    """Map point (px, py) in the body frame of a robot at (x, y) facing ``yaw_deg``."""
    c, s = math.cos(math.radians(yaw_deg)), math.sin(math.radians(yaw_deg))
    dx, dy = px - x, py - y
    return dx * c + dy * s, -dx * s + dy * c


def limbs_reaching(state: dict[str, Any], o: dict[str, Any]) -> list[str]:
    """The integrated limbs whose workspace (body frame, data/robot.json) holds the nearest
    point of the object's footprint."""
    p = state["pose"]
    bx, by = body_frame(p["x"], p["y"], p["yaw"], *footprint_point(o, p["x"], p["y"]))
    return [limb for limb, box in robot_data()["reach"]["workspace_m"].items()
            if box["x"][0] <= bx <= box["x"][1] and box["y"][0] <= by <= box["y"][1]]


def _around(wv: Any, o: dict[str, Any]) -> list[str]:
    """The places an object is in besides its own: its floor (五楼的电线, 去五楼剪断电线), the
    places that hold its room (新主楼), and the doors it lies at (a306门口)."""
    out = []
    floor = o.get("floor")
    if floor is not None and floor != OUTDOOR and wv.world.place(f"{floor}楼") is not None:
        out.append(f"{floor}楼")
    room = wv.world.place(wv.canonical(o["place"])) if o.get("place") and not o.get("inside") else None
    if room is not None:
        out += [p for p in room.entry.in_ if wv.world.place(p) is not None]
    if floor is not None and floor != OUTDOOR and not o.get("inside") and "x" in o:
        # set down at a room's door (把包裹放到a306门口): it lies there, as well as in the corridor
        out += [p for p in wv.places_at(o["x"], o["y"], floor)
                if p != o.get("place") and wv.world.place(p).entry.category == "entrance"]
    return out


def _places_holding(wv: Any, name: str, floor: Optional[int]) -> list[str]:
    """The places that hold the place ``name`` on ``floor``: the floor (3楼) and those its entry
    lists it in (新主楼), as ``_around`` gives them for a thing in it."""
    out = []
    if floor is not None and floor != OUTDOOR and wv.world.place(f"{floor}楼") is not None \
            and name != f"{floor}楼":
        out.append(f"{floor}楼")
    wp = wv.world.place(name)
    if wp is not None:
        out += [q for q in wp.entry.in_ if q not in out and q != name and wv.world.place(q) is not None]
    return out


def _taken_from(state: dict[str, Any]) -> Optional[dict[str, Any]]:
    """Where the thing the robot holds lay before it took it (telemetry ``holding_from``), as an
    object of the world: a spot to put it back on."""
    at = state.get("holding_from")
    if not at:
        return None
    return {"name": ORIGIN_PLACE, "x": at["x"], "y": at["y"], "z": at.get("z") or 0.0, "yaw": 0.0,
            "size": [0.1, 0.1, 0.1], "floor": at.get("floor"), "place": None}


def world_facts(actions: list[dict[str, Any]], scene: Scene) -> list[Symbol]:
    """Facts for the places and the objects the Command names, seen from the robot's pose."""
    state, wv = scene.state, scene.world
    if wv is None:
        return []
    standoff = robot_data()["reach"]["standoff_m"]
    floor = scene.floor if scene.floor is not None else wv.world.start.get("floor")
    pose = state["pose"]
    out: list[Symbol] = []
    out += [fact("place", p) for p in wv.located_places()]
    out += [fact("generic_place", p) for p in wv.generic_places()]
    out += [fact("init", fact("at", p)) for p in wv.places_at(pose["x"], pose["y"], floor)]
    if any((a.get("target") or {}).get("name") == RETURN_PLACE for a in actions):
        out += [fact("place", RETURN_PLACE), fact("point_place", RETURN_PLACE), fact("init", fact("at", RETURN_PLACE))]
    out += [f for p in scene.behinds for f in (fact("place", p), fact("point_place", p))]
    prev = spot_of(PREVIOUS_PLACE, state)
    if prev is not None:
        out += [fact("place", PREVIOUS_PLACE), fact("point_place", PREVIOUS_PLACE)]
        if prev[2] == floor and math.hypot(prev[0] - pose["x"], prev[1] - pose["y"]) < AT_SPOT_M:
            out.append(fact("init", fact("at", PREVIOUS_PLACE)))
    building = wv.world.building
    if floor != OUTDOOR and any(a["verb"] == "Leave" and a.get("target") and a["target"].get("kind") != "object"
                                and wv.canonical(a["target"]["name"]) == building for a in actions):
        out.append(fact("init", fact("at", building)))     # 离开新主楼 said indoors: the robot is in it

    def est_m(x: float, y: float, f: Optional[int]) -> float:
        return math.hypot(x - pose["x"], y - pose["y"]) + (OTHER_FLOOR_M if f != floor else 0.0)

    names = set()
    containers = set()
    puts_back = False
    for a in actions:
        if a.get("object"):
            names.add(a["object"]["name"])
        if a.get("away_from"):                  # away_from_things: the realiser walks away from it
            names.add(a["away_from"]["name"])
        tgt = a.get("target")
        if tgt and tgt.get("kind") == "object" and tgt["name"] == ORIGIN_PLACE:
            puts_back = True
        elif tgt and tgt.get("kind") == "object":
            names.add(tgt["name"])
            if a["verb"] == "Take":
                containers.add(tgt["name"])
        elif tgt:
            loc = wv.location(wv.canonical(tgt["name"]), floor)
            if loc is not None:
                p = wv.canonical(tgt["name"])
                out.append(fact("route_len", p, mm(est_m(loc.x, loc.y, loc.floor))))
                # a302门口: what lies in a302 is what 去a302门口拿起包裹 finds there
                word = next((w for w in ENTRANCE_WORDS if p.endswith(w) and len(p) > len(w)), None)
                if word and wv.world.place(p[:-len(word)]) is not None:
                    out.append(fact("entrance_of", p, p[:-len(word)]))
                # what the clamp carries there lies in the place's floor and building too (in_at/3)
                out += [fact("place_within", p, q) for q in _places_holding(wv, p, loc.floor)]
                corridor = wv.location("走廊", loc.floor)
                if corridor is not None:
                    out.append(fact("leave_len", p, mm(est_m(corridor.x, corridor.y, corridor.floor))))
    found: list[tuple[Symbol, dict[str, Any]]] = []
    objects = wv.objects()
    # a thing an object is said to be at or on (桌子上的包裹) that the world has: not an unknown place
    things = {o["name"] for o in objects}
    said_at = {a["object"]["at"]["name"] for a in actions if (a.get("object") or {}).get("at")}
    out += [fact("known_thing", n) for n in sorted(said_at & things)]
    exact = {o["name"] for o in objects} & names
    scene.seen = side_views(actions, scene)
    out += [fact("side_seen", i) for i in scene.seen]
    aliases: list[tuple[Symbol, str]] = []
    for k, o in enumerate(objects):
        oid = Function("o", [Number(k)])
        if o["name"] in names:
            found.append((oid, o))
        # a word the world does not know by itself names the objects it is part of (包裹: 可疑包裹);
        # 东西 (那个东西 + 1Right) names any thing that is not furniture
        words = [w for w in names - exact if names_thing(w, o)]
        if words:
            if o["name"] not in names:
                found.append((oid, o))
            aliases += [(oid, w) for w in words]
    # TakeOut from a container (从箱子里取出钥匙), or a thing said to be in one (把箱子里的钥匙搬到a301):
    # what is inside is not on the map, it is where the container is.
    for i, a in enumerate(actions):
        tgt, at = a.get("target"), (a.get("object") or {}).get("at")
        container = tgt["name"] if a["verb"] == "TakeOut" and a.get("object") and tgt and tgt.get("kind") == "object" \
            else at["name"] if at and at.get("kind") == "object" and at.get("relation") in ("in", "into") else None
        if container is not None:
            for k, o in enumerate(wv.objects()):
                if o["name"] == container:
                    # reached over the container's rim, just under its top
                    sx, sy, sz = o["size"]
                    inner = dict(o, name=a["object"]["name"], place=container, inside=o["name"],
                                 size=[sx, sy, 0.1], z=o["z"] + max(sz - 0.15, 0.0),
                                 room=wv.canonical(o["place"]) if o.get("place") else None)
                    found.append((Function("inside", [Number(i), Number(k)]), inner))
    if state.get("holding"):
        held = Function("held")
        found.append((held, {"name": state["holding"], "held": True}))
        out.append(fact("init", fact("holding", held)))
        # 把包裹放下 (the 可疑包裹 held), 把手里的东西放下: words that name the thing held
        aliases += [(held, w) for w in names if w != state["holding"] and (w in state["holding"] or w in ANY_THING)]
    if puts_back:
        # 放回原处: a spot where each thing named was (the held one: where the robot took it, the
        # state's holding_from), reached low as the thing lay
        for oid, o in list(found):
            spot = dict(o, name=ORIGIN_PLACE, obstacle=False) if not o.get("held") else _taken_from(state)
            if spot is not None:
                found.append((Function("home", [oid]), spot))
                out.append(fact("home_of", oid, Function("home", [oid])))
    for oid, o in found:
        if "room" not in o:
            o = dict(o, room=wv.canonical(o["place"]) if o.get("place") else None)
        scene.objects[str(oid)] = o
        out.append(fact("object", oid, o["name"]))
        if o.get("held"):
            out.append(fact("object_rank", oid, 0))
            continue
        if o.get("place"):
            out.append(fact("object_in", oid, o["place"] if o.get("inside") else wv.canonical(o["place"])))
        if o.get("obstacle") and not o.get("inside"):
            out.append(fact("obstacle", oid))
        if o.get("look_only"):
            out.append(fact("look_only", oid))
        if o.get("obstacle"):
            # how high its top is: a thing is set down on it only where the clamp gets (放到桌子上)
            out.append(fact("top_cm", oid, int(round((o.get("z", 0.0) + (o.get("size") or [0, 0, 0.1])[2]) * 100))))
        out += [fact("object_in", oid, p) for p in _around(wv, o)]
        qx, qy = footprint_point(o, pose["x"], pose["y"])
        _, side = _bearing(state, o["x"], o["y"])
        out.append(fact("object_rank", oid, mm(est_m(o["x"], o["y"], o["floor"]))))
        out.append(fact("approach_dist", oid, mm(max(est_m(qx, qy, o["floor"]) - standoff, 0.0))))
        if o["floor"] == floor:
            out += [fact("object_side", oid, s) for s in _sides(side)]
            out += [fact("init", fact("in_reach", limb, oid)) for limb in limbs_reaching(state, o)]
        for i, v in scene.seen.items():
            if v.beside == (o["name"], o["x"], o["y"]) and actions[i]["object"]["name"] != o["name"]:
                continue    # 走到危险品旁边然后拿起右边的东西: another thing than the 危险品 (16° right)
            if o["floor"] == v.floor:
                out += [fact("side_from", i, oid, s) for s in _sides(v.bearing(o["x"], o["y"])[1])]
    out += [fact("object", oid, w) for oid, w in aliases]
    scene.containers = containers
    return out
