"""The robot's constants (data/robot.json) and its state as the planner reads it."""
from __future__ import annotations

import copy
import json
import math
from functools import lru_cache
from pathlib import Path
from typing import Any, Optional

from .errors import PlanningError

DATA_DIR = Path(__file__).resolve().parent / "data"
GAITS = ("3+3", "2+4", "1+5")
LIMBS = ("left_limb", "right_limb")
TOOL_STATES = {"clamp": ("open", "closed"), "scissors": ("open", "closed"),
               "speculum": ("extended", "retracted")}


@lru_cache(maxsize=1)
def robot_data() -> dict[str, Any]:
    """Limits, default speeds, durations and reach geometry of the robot."""
    return json.loads((DATA_DIR / "robot.json").read_text(encoding="utf-8"))


MAX_MOVED = 1000     # things moved that a robot state may report


def default_state() -> dict[str, Any]:
    """The standing state: gait 3+3, 60 mm/s, limbs down, clamp and scissors closed, speculum in."""
    return copy.deepcopy(robot_data()["default_state"])


def normalise_state(state: Any) -> dict[str, Any]:
    """The telemetry dict with every field the planner reads filled from the default state.

    Raises PlanningError ``bad_state`` on a state that is not a JSON object or holds values
    outside spec/robot.md (an unknown gait, limb or tool state, a speed outside 0..max, a pose
    that is not a finite number)."""
    out = default_state()
    if state is None:
        return out
    if not isinstance(state, dict):
        raise PlanningError("bad_state", f"the robot state is a JSON object (telemetry), not {type(state).__name__}")
    if not state:
        return out
    for key in ("pose", "limbs", "tools", "body"):
        if state.get(key) is not None and not isinstance(state[key], dict):
            raise PlanningError("bad_state", f"robot state field {key!r} is {state[key]!r}, not an object")
        if isinstance(state.get(key), dict):
            out[key].update({k: v for k, v in state[key].items() if v is not None})
    for key in ("gait", "speed_mm_s", "holding", "floor"):
        if key in state and (state[key] is not None or key == "holding"):
            out[key] = state[key]
    # the four-leg crawl is the plan's "1+5" (spec/robot.md); telemetry may name it
    if not isinstance(out["gait"], str):
        raise PlanningError("bad_state", f"unknown gait {out['gait']!r} in the robot state")
    out["gait"] = robot_data()["gait_aliases"].get(out["gait"], out["gait"])
    if out["gait"] not in GAITS:
        raise PlanningError("bad_state", f"unknown gait {out['gait']!r} in the robot state; one of {', '.join(GAITS)}")
    for limb in LIMBS:
        if out["limbs"].get(limb) not in ("down", "lifted"):
            raise PlanningError("bad_state", f"{limb} is {out['limbs'].get(limb)!r}, not down/lifted")
    for tool, values in TOOL_STATES.items():
        if out["tools"].get(tool) not in values:
            raise PlanningError("bad_state", f"{tool} is {out['tools'].get(tool)!r}, not one of {values}")
    if out["body"].get("height", "stand") not in robot_data()["body_height_m"]:
        raise PlanningError("bad_state", f"body height {out['body'].get('height')!r} is not stand/hunker")
    if out["holding"] is not None and not (isinstance(out["holding"], str) and out["holding"]):
        raise PlanningError("bad_state", f"holding is {out['holding']!r}, not an object name or null")
    if out["floor"] is not None:
        f = out["floor"]
        if isinstance(f, bool) or not isinstance(f, (int, float)) or not math.isfinite(f) or f != int(f):
            raise PlanningError("bad_state", f"floor is {f!r}, not an integer")
        out["floor"] = int(f)
    try:
        out["speed_mm_s"] = _finite(out["speed_mm_s"])
        for k in ("x", "y", "z", "yaw"):
            out["pose"][k] = _finite(out["pose"].get(k) or 0.0)
    except (TypeError, ValueError) as exc:
        raise PlanningError("bad_state", f"robot state has a non-numeric pose or speed: {exc}") from exc
    reach = state.get("reach")
    if reach is not None:
        # where each lifted limb's tool tip is (body frame): a nudge (右臂往左移一点) starts there
        if not isinstance(reach, dict):
            raise PlanningError("bad_state", f"robot state field 'reach' is {reach!r}, not an object")
        out["reach"] = {}
        for limb, tip in reach.items():
            if tip is None:
                continue
            if limb not in LIMBS or not isinstance(tip, (list, tuple)) or len(tip) != 3:
                raise PlanningError("bad_state", f"robot state reach {limb!r}: {tip!r} is not a limb's [x, y, z]")
            try:
                out["reach"][limb] = tuple(_finite(v) for v in tip)
            except (TypeError, ValueError) as exc:
                raise PlanningError("bad_state", f"robot state reach {limb!r} is not a position: {exc}") from exc
    prev = state.get("previous")
    if prev is not None:
        # where the robot was before its last command (the host keeps it): 回到刚才的位置
        if not isinstance(prev, dict):
            raise PlanningError("bad_state", f"robot state field 'previous' is {prev!r}, not an object")
        try:
            out["previous"] = {"x": _finite(prev.get("x")), "y": _finite(prev.get("y")),
                               "floor": None if prev.get("floor") is None else int(_finite(prev["floor"]))}
        except (TypeError, ValueError) as exc:
            raise PlanningError("bad_state", f"robot state 'previous' is not a position: {exc}") from exc
    room = state.get("previous_room")
    if room is not None:
        # the room the robot was in before (the host keeps it): 回到上一个房间
        if not isinstance(room, str):
            raise PlanningError("bad_state", f"robot state field 'previous_room' is {room!r}, not a room's name")
        out["previous_room"] = room
    rooms = state.get("visited_rooms")
    if rooms is not None:
        # the rooms the robot has lately been in (the host keeps them): 检查其他房间 leaves them out
        if not isinstance(rooms, list) or not all(isinstance(r, str) for r in rooms):
            raise PlanningError("bad_state", f"robot state field 'visited_rooms' is {rooms!r}, not a list of room names")
        out["visited_rooms"] = list(rooms)
    taken = state.get("holding_from")
    if taken is not None and out["holding"] is not None:
        # where the held thing lay before the clamp took it (the agent reports it): 放回原处
        if not isinstance(taken, dict):
            raise PlanningError("bad_state", f"robot state field 'holding_from' is {taken!r}, not an object")
        try:
            out["holding_from"] = {"x": _finite(taken.get("x")), "y": _finite(taken.get("y")),
                                   "z": _finite(taken.get("z") or 0.0),
                                   "floor": None if taken.get("floor") is None else int(_finite(taken["floor"]))}
        except (TypeError, ValueError) as exc:
            raise PlanningError("bad_state", f"robot state 'holding_from' is not a position: {exc}") from exc
    moved = state.get("moved")
    if moved:
        # the world's things the robot has set down elsewhere (the agent reports them)
        if not isinstance(moved, list) or len(moved) > MAX_MOVED:
            raise PlanningError("bad_state", f"robot state field 'moved' is not a list of at most {MAX_MOVED} things")
        out["moved"] = []
        for m in moved:
            try:
                out["moved"].append({"name": str(m["name"]),
                                     "from": {"x": _finite(m["from"]["x"]), "y": _finite(m["from"]["y"]),
                                              "floor": m["from"].get("floor")},
                                     "to": {"x": _finite(m["to"]["x"]), "y": _finite(m["to"]["y"]),
                                            "z": _finite(m["to"].get("z") or 0.0), "floor": m["to"].get("floor")}})
            except (TypeError, ValueError, KeyError, AttributeError) as exc:
                raise PlanningError("bad_state", f"robot state 'moved' holds {m!r}, not a thing's name, from "
                                                 f"and to: {exc}") from exc
    top = float(robot_data()["speed_mm_s"]["max"])
    if not 0 < out["speed_mm_s"] <= top:
        raise PlanningError("bad_state", f"speed_mm_s {out['speed_mm_s']:g} is outside the set speeds "
                                         f"0 < speed_mm_s <= {top:g} mm/s")
    # the map is a few hundred metres across; farther poses are corrupt (and would overflow the
    # solver's 32-bit millimetre arithmetic)
    far = float(robot_data()["limits"]["pose_m"])
    for k in ("x", "y"):
        for name, where in (("pose", out["pose"]), ("previous", out.get("previous")),
                            ("holding_from", out.get("holding_from"))):
            if where is not None and abs(where[k]) > far:
                raise PlanningError("bad_state", f"{name}.{k} = {where[k]:g} m is off the map "
                                                 f"(|{k}| <= {far:g} m)")
    return out


def _finite(v: Any) -> float:
    if isinstance(v, (bool, str)):
        raise TypeError(f"{v!r} is not a number")
    f = float(v)
    if not math.isfinite(f):
        raise ValueError(f"{v!r} is not finite")
    return f
