"""它 and 它们 said of a thing named in an earlier command (拿起包裹 … 把它放进防爆罐), a turn or a
walk again the same way (左转三十度 … 再转一点), and a turn back (左转三十度 … 转回来).

Inside one command the frames carry a thing on to the actions after it (拿起包裹然后放进防爆罐),
and a 它 there needs nothing more. A command that says 它 before naming any thing means the
last thing the operator spoke of: ``antecedent`` finds it in the command sent before, and
``refer_back`` writes it in the pronoun's place, for the parser to read as if it were said.
"""
from __future__ import annotations

import dataclasses
import re
from typing import Optional

from interaction.command import Command

from .preprocess import FACING_BACK, normalise

# 它, 它们; 其它 is "other"
PRONOUN = re.compile(r"(?<!其)它们?")
# ways in and spots are no things to pick up or cut (走到a301门口 … 拿起它)
_NOT_THINGS = ("门口", "门前", "入口", "门外", "门", "大门", "墙边", "尽头")


def antecedent(command: Command) -> Optional[str]:
    """The thing a later 它 stands for: the object of the Command's last action that has one,
    else the last thing it went up to (a target of kind ``object``); None when it names none."""
    for a in reversed(command.actions):
        if a.object is not None and a.object.name:
            return a.object.name
    for a in reversed(command.actions):
        t = a.target
        if t is not None and t.kind == "object" and t.name and t.name not in _NOT_THINGS:
            return t.name
    return None


def refer_back(text: str, thing: Optional[str]) -> Optional[str]:
    """``text`` (normalised) with its 它/它们 written as ``thing``, or None: when it says no
    pronoun, no thing is known, or it names a thing itself before the pronoun (its own)."""
    if not thing:
        return None
    t = normalise(text or "")
    m = PRONOUN.search(t)
    if m is None:
        return None
    from .pipeline import default_lexicon

    if any(w.cls == "obj" and w.end <= m.start() for w in default_lexicon().match(t)):
        return None         # 拿起包裹然后把它放进防爆罐: 它 is the 包裹 of this command
    return PRONOUN.sub(thing, t)


# 再转一点, 多转十度, 继续转: more of the last turn (or walk), the same way; 别停，继续走 too
AGAIN = re.compile(r"^(?:请)?(?:(?:别|不要|不用|先别)停(?:下来|下)?(?:了)?,?)?(?:再|多|继续|还|接着)")
_WAYS = ("left", "right", "clockwise", "counterclockwise", "forward", "backward")


def same_way(command: Command, last: Optional[Command]) -> Optional[Command]:
    """``command`` with the way of ``last`` written in, when it says 再/多/继续 and asks only for a
    way for its turns or walks (再转一点 after 左转三十度 turns left); None otherwise. A pointing word
    (再往那边走) is the pointing's, not this."""
    if last is None or command.needs != ["direction"] or command.deixis is not None \
            or not AGAIN.match(normalise(command.text or "")):
        return None
    missing = [a for a in command.actions if a.direction is None and a.verb in ("Turn", "Move")]
    if not missing:
        return None
    ways = {a.verb: a.direction for a in last.actions if a.verb in ("Turn", "Move") and a.direction in _WAYS}
    if any(a.verb not in ways for a in missing):
        return None
    actions = [dataclasses.replace(a, direction=ways[a.verb]) if a in missing else a for a in command.actions]
    return dataclasses.replace(command, actions=actions, needs=[])


# 转回来, 转回去, 转回原来的方向 (preprocess.TURN_BACK_AGAIN reads it as a turn with no way)
# (and 回到原来的方向, 恢复之前的朝向: preprocess.FACING_BACK)
TURNED_BACK = re.compile(r"转回(?:到)?(?:来|去|原)|" + FACING_BACK.pattern)
_OPPOSITE = {"left": "right", "right": "left", "clockwise": "counterclockwise", "counterclockwise": "clockwise"}


def turn_back(command: Command, last: Optional[Command]) -> Optional[Command]:
    """``command`` as the turn that undoes the last turn of ``last``, when it says 转回来 and asks
    only for the way of its turn (转回来 after 左转三十度 turns right thirty degrees); None otherwise."""
    if last is None or command.needs != ["direction"] or command.deixis is not None \
            or not TURNED_BACK.search(command.text or ""):
        return None
    missing = [a for a in command.actions if a.direction is None and a.verb == "Turn"]
    turns = [a for a in last.actions if a.verb == "Turn" and a.direction in _OPPOSITE]
    if len(missing) != 1 or not turns or any(a.direction is None and a.verb != "Turn" for a in command.actions):
        return None
    undo = dataclasses.replace(missing[0], direction=_OPPOSITE[turns[-1].direction],
                               angle_deg=missing[0].angle_deg if missing[0].angle_deg is not None
                               else turns[-1].angle_deg)
    return dataclasses.replace(command, actions=[undo if a is missing[0] else a for a in command.actions], needs=[])
