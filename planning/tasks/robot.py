"""The robot's constants (data/robot.json) and its state as the planner reads it."""
from __future__ import annotations

import copy
import json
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


def default_state() -> dict[str, Any]:
    """The standing state: gait 3+3, 60 mm/s, limbs down, clamp and scissors closed, speculum in."""
    return copy.deepcopy(robot_data()["default_state"])


def normalise_state(state: Optional[dict[str, Any]]) -> dict[str, Any]:
    """The telemetry dict with every field the planner reads filled from the default state.

    Raises PlanningError on values outside spec/robot.md (an unknown gait, limb or tool state)."""
    out = default_state()
    if not state:
        return out
    for key in ("pose", "limbs", "tools", "body"):
        if isinstance(state.get(key), dict):
            out[key].update({k: v for k, v in state[key].items() if v is not None})
    for key in ("gait", "speed_mm_s", "holding", "floor"):
        if key in state and (state[key] is not None or key == "holding"):
            out[key] = state[key]
    # the four-leg crawl is the plan's "1+5" (spec/robot.md); telemetry may name it
    out["gait"] = robot_data()["gait_aliases"].get(out["gait"], out["gait"])
    if out["gait"] not in GAITS:
        raise PlanningError("bad_value", f"unknown gait {out['gait']!r} in the robot state")
    for limb in LIMBS:
        if out["limbs"].get(limb) not in ("down", "lifted"):
            raise PlanningError("bad_value", f"{limb} is {out['limbs'].get(limb)!r}, not down/lifted")
    for tool, values in TOOL_STATES.items():
        if out["tools"].get(tool) not in values:
            raise PlanningError("bad_value", f"{tool} is {out['tools'].get(tool)!r}, not one of {values}")
    try:
        out["speed_mm_s"] = float(out["speed_mm_s"])
        for k in ("x", "y", "z", "yaw"):
            out["pose"][k] = float(out["pose"].get(k) or 0.0)
    except (TypeError, ValueError) as exc:
        raise PlanningError("bad_value", f"robot state has a non-numeric pose or speed: {exc}") from exc
    return out
