"""不对，是a307: the operator correcting the command said before.

A correction names only what was wrong: a place (不对，是a307), a thing (错了，是电线), a way
(不对，往左), a measure (不对，是五米 / 不对，是5), a tool or limb (不对，用右臂), a gait. Or it says
a command of its own (不对，右转), which keeps what the command before said that it does not
(不对，往左走 after 往右走三米 walks three metres to the left).

``correction`` finds the words after 不对/错了/我说的是; ``corrected`` writes them into the
command before. Both are pure: the host decides what becomes of the command being corrected
(hexweb.dispatch.correct cuts it short when it is still running).
"""
from __future__ import annotations

import dataclasses
import math
import re
import unicodedata
from typing import Optional

from interaction.command import Action, Command, Entity, Place

from .anaphora import _OPPOSITE
from .numbers import parse_number
from .preprocess import _PUNCT_MAP, normalise

# 不对，是a307 | 错了，往左 | 说错了，应该是五米 | 不是这个，是那根 | 我说的是a307 | 应该是左转
CORRECTION = re.compile(
    r"^(?:(?:(?:不对|错了|说错了|搞错了|弄错了|不是这个|不是那个|不是这样|不是这里)(?:了|啦|的)?,*)+"
    r"(?!劲|称|付|准)"          # 不对劲, 不对称, 对付, 对准: no correction
    r"|(?=我说的是|我是说|我的意思是|应该是))"
    r",*(?:(?:我说的|我是说|我的意思|应该|要)?是|我是说|应该|要)?,*(.*?)[,!]*$")
# 才对, 吧, 啊: the end of 不对，是a307才对 says nothing more
_TAIL = re.compile(r"(?:才对|才是|啊|呀|吧|呢|哦|吗)+$")

# the slots a correction can name, as the lexicon classes them
_PLACE = ("dis_s", "dis_g")
_SPEED_TO = ("IncreaseSpeedTo", "ReduceSpeedTo")
# 向前走两米, then 不对，后退: two metres back
_WALKS = ("Move", "MoveBack")


def correction(text: str) -> Optional[str]:
    """What ``text`` says instead, when it corrects the command before (不对，是a307 → ``a307``);
    ``""`` for a bare 不对 or 错了, which says nothing of what is right; None when it is no
    correction (不是左转是右转 is a command of its own: preprocess reads it)."""
    # not normalise: it reads 不是这个，是那根 as 那根 (preprocess.NOT_BUT)
    t = re.sub(r"\s+", "", unicodedata.normalize("NFKC", text or "").lower().translate(_PUNCT_MAP))
    m = CORRECTION.match(t)
    if m is None:
        return None
    return _TAIL.sub("", m.group(1)).strip(", ")


def corrected(last: Command, said: str) -> Optional[Command]:
    """``last`` with what ``said`` names written in its place (``correction``'s words), or
    ``said``'s own command when it says a verb that ``last`` has not; None when ``said``
    names nothing ``last`` has a place for, or ``last`` still asks for a slot (or ``said`` asks
    which way, 不对，是那边: a pointing word is for a new command)."""
    from .pipeline import default_lexicon, parse

    text = normalise(said or "")
    if not text or not last.actions:
        return None
    words = default_lexicon().match(text)
    classes = [w.cls for w in words]
    own = parse(text)
    if own.error is None and own.actions:
        if "dem" in classes or own.needs:
            return None if own.needs else dataclasses.replace(own, text=said)
        if len(own.actions) == 1 and any(c in ("v1", "v2") for c in classes):
            return _merged(last, own.actions[0], said) or dataclasses.replace(own, text=said)
        if any(c in ("v1", "v2") for c in classes):
            return dataclasses.replace(own, text=said)
    if "dem" in classes or last.needs:
        return None         # a command still asking for a slot is said again whole, not put right
    actions = list(last.actions)
    changed = False
    for w in words:
        if w.cls == "dir" and "obj" not in classes:
            actions = _with_way(actions, w.value)
        elif w.cls in _PLACE and "obj" not in classes:
            place = _said_place(text)
            actions = _with_place(actions, place) if place else None
        elif w.cls == "obj":
            thing = _said_thing(text)
            actions = _with_thing(actions, thing) if thing else None
        elif w.cls == "dis":
            actions = _with_slot(actions, "distance", w.value, ("Move", "MoveBack", "Stretch"))
        elif w.cls == "ang":
            actions = _with_slot(actions, "angle_deg", w.value, ("Turn",))
        elif w.cls == "t":
            actions = _with_slot(actions, "duration_s", w.value, ("Keep",))
        elif w.cls == "ve":
            actions = _with_slot(actions, "speed", w.value, ())
        elif w.cls == "fb":
            actions = _with_slot(actions, "gait", w.value, ("Change",))
        elif w.cls == "use":
            actions = _with_use(actions, w.value)
        else:
            continue
        if actions is None:
            return None
        changed = True
        if w.cls in ("obj",) + _PLACE:
            break           # the thing or place is read whole (a301的包裹, 左边的电线)
    if not changed:
        number = parse_number(text)
        actions = _with_number(list(last.actions), number) if number is not None and number > 0 else None
        if actions is None:
            return None
    return Command(text=said, actions=actions, deixis=last.deixis, needs=[])


def _merged(last: Command, new: Action, said: str) -> Optional[Command]:
    """``last`` with its last action of ``new``'s verb taking every slot ``new`` says (往左走
    after 往右走三米: left, three metres; 后退 after 向前走两米: two metres back); None when
    ``last`` has no action of that verb."""
    for i in range(len(last.actions) - 1, -1, -1):
        old = last.actions[i]
        if old.verb == new.verb or (old.verb in _WALKS and new.verb in _WALKS and old.target is None):
            slots = {f.name: getattr(new, f.name) for f in dataclasses.fields(new)
                     if getattr(new, f.name) is not None}
            if new.target is not None:          # 不对，去电梯 after 往左走三米: to the lift, not left 3 m
                slots.update(direction=new.direction, distance=new.distance, angle_deg=new.angle_deg)
            elif new.direction is not None and old.target is not None:
                slots.update(target=None)       # 不对，往左走 after 去a306: that way, not to a306
            actions = list(last.actions)
            actions[i] = dataclasses.replace(old, **slots)
            return Command(text=said, actions=actions, deixis=last.deixis, needs=[])
    return None


def _with_way(actions: list[Action], way: str) -> Optional[list[Action]]:
    """The last action that has a way (or that points at its thing or place) going ``way``: 后退
    corrected to 往前 is a walk forward."""
    for i in range(len(actions) - 1, -1, -1):
        a = actions[i]
        if a.direction is not None and a.direction != way:
            if a.verb == "MoveBack" and way != "backward":
                a = dataclasses.replace(a, verb="Move")
            elif a.verb == "Move" and way == "backward":
                a = dataclasses.replace(a, verb="MoveBack")
            actions[i] = dataclasses.replace(a, direction=way)
            return actions
        if a.object is not None and a.object.dir is not None:
            actions[i] = dataclasses.replace(a, object=dataclasses.replace(a.object, dir=way))
            return actions
        if a.target is not None and a.target.dir is not None:
            actions[i] = dataclasses.replace(a, target=dataclasses.replace(a.target, dir=way))
            return actions
    return None


def _said_place(text: str) -> Optional[Place]:
    from .pipeline import parse

    for a in parse("去" + text).actions:
        if a.target is not None:
            return a.target
    return None


def _said_thing(text: str) -> Optional[Entity]:
    from .pipeline import parse

    for a in parse("拿起" + text).actions:
        if a.object is not None:
            return a.object
    return None


def _with_place(actions: list[Action], place: Place) -> Optional[list[Action]]:
    """Every target of the last place named (a301 in 去a301检查), ``place`` in its stead, keeping
    how each action relates to it (into, in, from)."""
    named = [a.target for a in actions if a.target is not None]
    old = next((t for t in reversed(named) if t.kind != "object"), None) or (named[-1] if named else None)
    if old is None:
        return None
    return [dataclasses.replace(a, target=dataclasses.replace(place, relation=a.target.relation))
            if a.target is not None and a.target.name == old.name else a for a in actions]


def _with_thing(actions: list[Action], thing: Entity) -> Optional[list[Action]]:
    """Every object of the last thing acted on, ``thing`` in its stead (its pointing kept when
    ``thing`` says none); with no thing acted on, the last thing gone to (走到门口 → 走到桌子)."""
    old = next((a.object for a in reversed(actions) if a.object is not None), None)
    if old is not None:
        new = thing if thing.dir is not None else dataclasses.replace(thing, dir=old.dir)
        return [dataclasses.replace(a, object=new) if a.object is not None and a.object.name == old.name else a
                for a in actions]
    spot = next((a.target for a in reversed(actions) if a.target is not None), None)
    if spot is None:
        return None
    place = Place(name=thing.name, kind="object", relation=spot.relation, dir=thing.dir or spot.dir)
    return [dataclasses.replace(a, target=place) if a.target is not None and a.target.name == spot.name else a
            for a in actions]


def _with_slot(actions: list[Action], slot: str, value, verbs: tuple) -> Optional[list[Action]]:
    """The last action that has ``slot`` with ``value`` there; with none, the last one of
    ``verbs`` that has no place to go to (往左走 → 不对，是三米). A speed said to a speed change
    sets it (加速到每秒200毫米 → 不对，是每秒100毫米: whichever way that is)."""
    for i in range(len(actions) - 1, -1, -1):
        if getattr(actions[i], slot) is not None:
            a = dataclasses.replace(actions[i], **{slot: value})
            if slot == "speed" and a.verb in _SPEED_TO + ("IncreaseSpeed", "ReduceSpeed"):
                a = dataclasses.replace(a, verb="Change")
            actions[i] = a
            return actions
    for i in range(len(actions) - 1, -1, -1):
        if actions[i].verb in verbs and actions[i].target is None:
            actions[i] = dataclasses.replace(actions[i], **{slot: value})
            return actions
    return None


_TOOLS = ("clamp", "scissors", "speculum", "camera")


def _with_use(actions: list[Action], use: str) -> Optional[list[Action]]:
    """The last action done with a part of the same kind (a limb or a leg for a limb or a leg, a
    tool for a tool) done with ``use`` instead: 不对，用右臂 after 抬起左臂, 不对，用剪刀 after 用夹钳…."""
    for i in range(len(actions) - 1, -1, -1):
        if actions[i].use is not None and (actions[i].use in _TOOLS) == (use in _TOOLS):
            actions[i] = dataclasses.replace(actions[i], use=use)
            return actions
    return None


def _with_number(actions: list[Action], number: float) -> Optional[list[Action]]:
    """不对，是5: the last measure said, the number in its unit (metres, steps, degrees, seconds,
    mm/s)."""
    n = int(number) if float(number).is_integer() else number
    for i in range(len(actions) - 1, -1, -1):
        a = actions[i]
        if a.distance and ("m" in a.distance or "steps" in a.distance):
            unit = "m" if "m" in a.distance else "steps"
            if unit == "steps" and not isinstance(n, int):
                return None
            actions[i] = dataclasses.replace(a, distance={unit: n})
        elif a.angle_deg is not None:
            actions[i] = dataclasses.replace(a, angle_deg=n)
        elif a.duration_s is not None:
            actions[i] = dataclasses.replace(a, duration_s=n)
        elif a.speed and "mm_s" in a.speed:
            actions[i] = dataclasses.replace(a, speed={"mm_s": n},
                                             verb="Change" if a.verb in _SPEED_TO else a.verb)
        else:
            continue
        return actions
    return None


_TURN_SIGN = {"left": 1, "counterclockwise": 1, "right": -1, "clockwise": -1}


def still_to_do(before: Command, fixed: Command, done: dict) -> Optional[Command]:
    """What of ``fixed`` (``corrected`` from ``before``) the robot has still to do, given how much
    of each action of ``before`` it did (``done``: action index → share, 1.0 for done): from the
    first action that changed or that it had not done (向前走两米然后左转, done, then 不对，右转:
    the right turn alone, not the walk again). A turn it had begun is undone as it turns the
    corrected way (左转九十度 done, 不对，右转: 180° to the right, ending where 右转 would have), and
    a walk of its own measure as it walks the corrected way (向前走三米 done, 不对，是五米: two
    metres more; 往右走三米 done, 不对，往左走: six metres to the left); the turns and walks done
    after it are taken back first. A place or a thing is gone to from where the robot is. None
    when nothing is left to do."""
    k = 0
    while k < len(fixed.actions) and k < len(before.actions) and fixed.actions[k] == before.actions[k] \
            and done.get(k, 0.0) >= 1.0:
        k += 1
    actions = list(fixed.actions[k:])
    if not actions:
        return None
    old, new = (before.actions[k] if k < len(before.actions) else None), actions[0]
    share = done.get(k, 0.0)
    # what the robot did after it: undone first, the last first, when it is turns and walks of their
    # own measure (向前走两米然后左转, done, then 不对，是三米: back right, a metre on, then left);
    # after a place or a thing, the first changed action is done as said, from where the robot is
    later = [j for j in range(k + 1, len(before.actions)) if done.get(j, 0.0) > 0]
    undo: list[Action] = []
    if later and all(_turned(before.actions[j]) or _walk(before.actions[j]) for j in later):
        for j in reversed(later):
            undo += _undone(before.actions[j], done[j])
    elif later:
        share = 0.0
    if old is not None and share > 0 and old.verb == new.verb == "Turn" \
            and old.direction in _TURN_SIGN and new.direction in _TURN_SIGN:
        from planning.tasks.robot import robot_data

        default = float(robot_data()["default_turn_deg"])
        turned = _TURN_SIGN[old.direction] * (old.angle_deg or default) * share
        need = _TURN_SIGN[new.direction] * (new.angle_deg or default) - turned
        if abs(need) > 360.0:       # no more than one whole turn (the planner turns at most that)
            need = math.copysign(abs(need) % 360.0, need)
        if abs(need) < 1.0:
            actions = actions[1:]
        else:
            way = ("left" if need > 0 else "right") if new.direction in ("left", "right") else \
                ("counterclockwise" if need > 0 else "clockwise")
            actions[0] = dataclasses.replace(new, direction=way, angle_deg=round(abs(need), 1))
    elif old is not None and share > 0 and _walk(old) and _walk(new):
        actions[:1] = _walks_to(_metres(new) - _metres(old) * share, new)
    actions = undo + actions
    if not actions:
        return None
    return dataclasses.replace(fixed, actions=actions)


def _turned(a: Action) -> bool:
    return a.verb == "Turn" and a.direction in _TURN_SIGN and a.target is None


def _undone(a: Action, share: float) -> list[Action]:
    """The turn or walk that takes back ``share`` of ``a`` (a turn or a walk of its own measure)."""
    if _walk(a):
        return _walks_to(-_metres(a) * share, a)
    from planning.tasks.robot import robot_data

    angle = (a.angle_deg or float(robot_data()["default_turn_deg"])) * share
    return [dataclasses.replace(a, direction=_OPPOSITE[a.direction], angle_deg=round(angle, 1))] if angle >= 1.0 else []


_WAYS = {"forward": 1, "backward": -1, "left": 1j, "right": -1j}      # in the body frame, as x + y·i


def _walk(a: Action) -> bool:
    return a.verb in ("Move", "MoveBack") and a.target is None and a.direction in _WAYS


def _metres(a: Action) -> complex:
    """A walk of its own measure as a vector in the body frame (x ahead, y to the left), metres."""
    from planning.tasks.robot import robot_data

    lengths = robot_data()["distance_m"]
    d = a.distance or {}
    m = d["m"] if "m" in d else d["steps"] * lengths["step"] if "steps" in d else \
        lengths["little"] if d.get("amount") == "little" else lengths["default_move"]
    return _WAYS[a.direction] * float(m)


def _walks_to(v: complex, like: Action) -> list[Action]:
    """The walks (ahead or back, then to a side) that go ``v`` from where the robot is, at the
    pace of ``like``; none for less than 2 cm."""
    walks = []
    for m, ways in ((v.real, ("forward", "backward")), (v.imag, ("left", "right"))):
        if abs(m) >= 0.02:
            way = ways[0] if m > 0 else ways[1]
            walks.append(dataclasses.replace(like, verb="MoveBack" if way == "backward" else "Move", direction=way,
                                             distance={"m": round(abs(m), 2)}, duration_s=None))
    return walks
