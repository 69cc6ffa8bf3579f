"""Check a Command before any fact is made: its structure against the Command schema
(data/commands.schema.json, a copy of shared/spec/commands.schema.json) and every number
against the schema (> 0, finite) and the robot's limits (data/robot.json ``limits``).

A Command that fails raises PlanningError: ``unknown_verb`` for a verb outside the 24,
``bad_command`` for a wrong structure or a word outside a vocabulary, ``bad_value`` for a
number out of range, ``speed_over_limit`` for a speed over the controller's maximum."""
from __future__ import annotations

import json
import math
from functools import lru_cache
from typing import Any

from jsonschema import Draft202012Validator

from .errors import PlanningError, zh_reason, zh_step, zh_word
from .robot import DATA_DIR, robot_data

SLOTS = ("verb", "use", "object", "target", "direction", "distance", "angle_deg", "duration_s",
         "speed", "gait")
# absent keys of the whole Command read as their empty value (callers often leave them out)
TOP_DEFAULTS = {"text": "", "deixis": None, "needs": [], "error": None}
# what each slot may hold, in the words of commands.md, for the detail sentence
FORMS = {
    "verb": "one of the 24 verb types",
    "use": "null or one of left_limb, right_limb, leg_1..leg_6, body, clamp, scissors, speculum, camera",
    "object": 'null or an Entity {"name", "dir", "at"}',
    "target": 'null or a Place {"name", "kind" (indoor/outdoor/object), "relation", "in", "dir"}',
    "direction": "null or a direction word (forward, left, clockwise, north ...)",
    "distance": 'null, {{"m": 0 < number <= {walk_m:g}}}, {{"steps": integer 1..{steps}}} '
                'or {{"amount": "little"}}',
    "angle_deg": "null or a number, 0 < angle_deg <= {turn_deg:g} (the direction gives the sign)",
    "duration_s": "null or a number, 0 < duration_s <= {wait_s:g}",
    "speed": 'null, {{"level": "fast" | "slow"}} or {{"mm_s": 0 < number <= {speed_mm_s:g}}}',
    "gait": "null, 3+3, 2+4 or 1+5",
    "actions": "a list of Action objects",
    "needs": "a list of slot names",
    "text": "a string",
    "deixis": 'null or {"word", "pos"}',
    "error": "null, no_action or empty",
}
NUMERIC_SLOTS = ("distance", "angle_deg", "duration_s", "speed")


@lru_cache(maxsize=1)
def _validator() -> Draft202012Validator:
    schema = json.loads((DATA_DIR / "commands.schema.json").read_text(encoding="utf-8"))
    return Draft202012Validator(schema)


def limits() -> dict[str, float]:
    """The largest single walk (m), wait (s), turn (deg), step count and speed (mm/s) planned."""
    r = robot_data()
    lim = dict(r["limits"])
    lim["steps"] = int(lim["walk_m"] / r["distance_m"]["step"])
    lim["speed_mm_s"] = float(r["speed_mm_s"]["max"])
    return lim


def _show(v: Any) -> str:
    try:
        return json.dumps(v, ensure_ascii=False, default=repr)
    except (TypeError, ValueError):     # keys JSON cannot write (tuples ...), circular values
        return repr(v)


def _num(v: float) -> str:
    return f"{v:g}" if isinstance(v, float) else str(v)


SLOT_ZH = {"distance": "距离", "angle_deg": "角度", "duration_s": "时间", "speed": "速度"}


def _structure_error(command: dict[str, Any]) -> PlanningError | None:
    errors = list(_validator().iter_errors(command))
    if not errors:
        return None
    err = min(errors, key=lambda e: [str(p) for p in e.absolute_path])
    path = list(err.absolute_path)
    if len(path) >= 3 and path[0] == "actions" and isinstance(path[1], int):
        i, slot = path[1], path[2]
        value = command["actions"][i].get(slot)
        if slot == "verb":
            return PlanningError("unknown_verb", f"unknown verb {value!r}", i)
        reason = "bad_value" if slot in NUMERIC_SLOTS else "bad_command"
        form = FORMS.get(slot, "what the schema allows")
        form = form.format(**limits()) if slot in NUMERIC_SLOTS else form
        # the deepest sub-error names the inner field at fault (target.kind, distance.m ...)
        inner = max(err.context, key=lambda e: len(e.relative_path)) if err.context else None
        where = ""
        if inner is not None and inner.relative_path:
            where = f" ({slot}.{'.'.join(str(p) for p in inner.relative_path)}: {inner.message})"
        zh = None
        if reason == "bad_value":       # the operator's sentence (a Command written by hand: the API, the CLI)
            verb = command["actions"][i].get("verb")
            zh = f"{zh_step(verb, i)}：" + zh_reason("bad_value", [f"{SLOT_ZH.get(slot, slot)} {_show(value)} 无效"])
        return PlanningError(reason, f"action {i + 1}: {slot} {_show(value)} "
                                     f"is not valid{where}; expected {form}", i, zh=zh)
    if len(path) >= 2 and path[0] == "actions":
        i = path[1]
        value = command["actions"][i]
        return PlanningError("bad_command", f"action {i + 1} is {_show(value)}, "
                                            "not an Action object", i)
    if path:
        key = path[0]
        return PlanningError("bad_command", f"Command field {key!r} is "
                                            f"{_show(command.get(key))}; "
                                            f"expected {FORMS.get(key, 'what the schema allows')}")
    return PlanningError("bad_command", f"the Command does not match its schema: {err.message}")


def _check_numbers(i: int, a: dict[str, Any]) -> None:
    lim = limits()

    # the operator's sentence: what was said, and how far one action may go
    said = {"distance.m": lambda v: f"距离 {_num(v)} 米超出范围（一次行走最多 {_num(lim['walk_m'])} 米）",
            "distance.steps": lambda v: f"步数 {_num(v)} 超出范围（1 到 {lim['steps']} 步）",
            "angle_deg": lambda v: f"角度 {_num(v)}° 超出范围（一次最多转 {_num(lim['turn_deg'])}°）",
            "duration_s": lambda v: f"时间 {_num(v)} 秒超出范围（最长 {_num(lim['wait_s'])} 秒）",
            "speed.mm_s": lambda v: f"速度 {_num(v)} mm/s 无效（应大于 0）"}

    def bad(field: str, v: Any, allowed: str) -> PlanningError:
        return PlanningError("bad_value", f"action {i + 1} ({a['verb']}): {field} = {_num(v)} is out of "
                                          f"range; allowed {allowed}", i,
                             zh=f"{zh_step(a['verb'], i)}：{said[field](v)}")

    dist = a.get("distance") or {}
    if "m" in dist:
        v = dist["m"]
        if not (math.isfinite(v) and 0 < v <= lim["walk_m"]):
            raise bad("distance.m", v, f"0 < m <= {_num(lim['walk_m'])} (one walk)")
    if "steps" in dist:
        v = dist["steps"]
        if not (math.isfinite(v) and 1 <= v <= lim["steps"]):
            raise bad("distance.steps", v, f"1 <= steps <= {lim['steps']}")
    v = a.get("angle_deg")
    if v is not None and not (math.isfinite(v) and 0 < v <= lim["turn_deg"]):
        raise bad("angle_deg", v, f"0 < angle_deg <= {_num(lim['turn_deg'])} (the sign is the direction)")
    v = a.get("duration_s")
    if v is not None and not (math.isfinite(v) and 0 < v <= lim["wait_s"]):
        raise bad("duration_s", v, f"0 < duration_s <= {_num(lim['wait_s'])}")
    speed = a.get("speed") or {}
    if "mm_s" in speed:
        v = speed["mm_s"]
        if not math.isfinite(v) or v <= 0:
            raise bad("speed.mm_s", v, f"0 < mm_s <= {_num(lim['speed_mm_s'])}")
        if v > lim["speed_mm_s"]:
            raise PlanningError("speed_over_limit", f"{a['verb']} (action {i + 1}): speed {_num(v)} mm/s "
                                                    f"is over the limit of {_num(lim['speed_mm_s'])} mm/s", i,
                                zh=f"{zh_step(a['verb'], i)}：" + zh_reason("speed_over_limit",
                                                                           [_num(v), _num(lim["speed_mm_s"])]))


def check_command(command: Any) -> tuple[dict[str, Any], list[dict[str, Any]]]:
    """The Command JSON dict (absent keys filled with their empty value) and its actions.

    Raises PlanningError (``bad_command``, ``bad_value``, ``unknown_verb``, ``speed_over_limit``,
    ``needs``, ``no_action``) for what cannot be planned at all."""
    if hasattr(command, "to_json"):
        command = command.to_json()
    if not isinstance(command, dict):
        raise PlanningError("bad_command", f"a Command is a JSON object, not {type(command).__name__}")
    command = {**TOP_DEFAULTS, **command}
    if isinstance(command.get("actions"), list):
        command["actions"] = [{**dict.fromkeys(SLOTS), **a} if isinstance(a, dict) else a
                              for a in command["actions"]]
    err = _structure_error(command)
    if err is not None:
        raise err
    if command["needs"]:
        raise PlanningError("needs", f"the command is incomplete: {', '.join(command['needs'])} still unfilled",
                            zh=zh_reason("needs", ["、".join(zh_word(n) for n in command["needs"])]))
    actions = command["actions"]
    if not actions:
        raise PlanningError("no_action", "the command holds no executable action", zh=zh_reason("no_action", []))
    for i, a in enumerate(actions):
        _check_numbers(i, a)
    return command, actions
