"""Where the robot will be once the plans sent before a command have run.

A command sent while others are queued or running is carried out after them. The robot agent
runs plans in order, so the new plan must start from where those plans leave the robot, not from
the latest telemetry. Otherwise a route starts where the robot stood when the command was said,
a turn to face a thing is measured from the way it faced then, and a walk is checked against the
walls from the wrong spot, and 放下包裹 right after 拿起包裹 was refused as holding nothing.
``after`` plays the actions still to run over the telemetry state: the pose and floor, the gait,
the limbs, where their tool tips are, the tools, the body height and what the clamp holds (and
where it lay: 放回原处 behind a pick-up still queued).
"""
from __future__ import annotations

import copy
import math
from typing import Any, Iterable, Optional

from .facts import end_legs, norm_deg
from .robot import robot_data

TIP_OVER_THING_M = 0.05     # a clamp closing on a thing: its tip this far over where the thing stands

# a tool's op and the state it leaves the tool in (robot.TOOL_STATES)
_TOOL_AFTER = {"open": "open", "close": "closed", "extend": "extended", "retract": "retracted"}


def _tip_on_the_map(state: dict[str, Any], x: float, y: float, yaw: float) -> Optional[dict[str, Any]]:
    """Where the clamp's tip (the left limb's, body frame: the state's ``reach``) is on the map,
    as a spot a thing taken there lay on (its height: the tip's, less TIP_OVER_THING_M, over the
    floor); None when the tip is not known."""
    tip = (state.get("reach") or {}).get("left_limb") if isinstance(state.get("reach"), dict) else None
    if not tip:
        return None
    tx, ty, tz = (float(v) for v in tip)
    level = (state.get("body") or {}).get("height", "stand")
    body_z = robot_data()["body_height_m"].get(level, robot_data()["body_height_m"]["stand"])
    c, s = math.cos(math.radians(yaw)), math.sin(math.radians(yaw))
    return {"x": round(x + tx * c - ty * s, 4), "y": round(y + tx * s + ty * c, 4),
            "z": round(max(body_z + tz - TIP_OVER_THING_M, 0.0), 4), "floor": state.get("floor")}


def after(state: Optional[dict[str, Any]], pending: Iterable[tuple],
          start: Optional[dict[str, Any]] = None) -> Optional[dict[str, Any]]:
    """``state`` (telemetry) as the executable actions ``pending`` leave it. Each is given as
    ``(action, share)`` or ``(action, share, thing)``: the share of it still to run (1.0 for an
    action not begun, 1 - its progress for the running one, whose pose the telemetry is part-way
    through), and the name of the thing its Command action is about (what a closing clamp takes
    hold of). A state with no pose (no telemetry yet) starts at ``start`` (the world's start, where
    the planner would put the robot: x, y, yaw, floor), or is returned as it is without one. The
    state given is not changed."""
    if state is not None and not isinstance(state, dict):
        return state        # the planner refuses it (robot.normalise_state)
    if not isinstance((state or {}).get("pose"), dict):
        if not start:
            return state
        state = {**(state or {}), "pose": {"x": start["x"], "y": start["y"], "z": 0.0, "yaw": start.get("yaw", 0.0)},
                 "floor": (state or {}).get("floor", start.get("floor"))}
    out = copy.deepcopy(state)
    pose = out["pose"]
    try:
        x, y, yaw = float(pose.get("x") or 0.0), float(pose.get("y") or 0.0), float(pose.get("yaw") or 0.0)
    except (TypeError, ValueError):
        return state        # the planner refuses a bad pose itself (robot.normalise_state)
    for action, share, *about in pending:
        kind = action.get("type")
        share = min(max(float(share), 0.0), 1.0)
        try:
            if kind == "walk":
                b = math.radians(yaw + float(action.get("heading_deg") or 0.0))
                d = float(action.get("distance_m") or 0.0) * share
                x, y = x + d * math.cos(b), y + d * math.sin(b)
            elif kind == "turn":
                yaw = norm_deg(yaw + float(action.get("angle_deg") or 0.0) * share)
            elif kind == "follow_path":
                wps = [w for w in action.get("waypoints") or [] if isinstance(w, (list, tuple)) and len(w) >= 2]
                if not wps:
                    continue
                legs = end_legs(x, y, wps)
                if legs:
                    yaw = math.degrees(math.atan2(legs[-1][1], legs[-1][0]))
                x, y = float(wps[-1][0]), float(wps[-1][1])
                if len(wps[-1]) > 2 and wps[-1][2] is not None:
                    out["floor"] = int(wps[-1][2])
            elif kind == "set_gait" and action.get("gait"):
                out["gait"] = action["gait"]
            elif kind in ("limb_lift", "limb_lower") and action.get("limb"):
                out.setdefault("limbs", {})[action["limb"]] = "lifted" if kind == "limb_lift" else "down"
                if isinstance(out.get("reach"), dict):
                    out["reach"][action["limb"]] = None        # where the lifted tip is: not known yet
            elif kind == "limb_reach" and action.get("limb"):
                if not isinstance(out.get("reach"), dict):
                    out["reach"] = {}
                out["reach"][action["limb"]] = [float(action["x"]), float(action["y"]), float(action["z"])]
            elif kind == "tool" and action.get("tool") and action.get("op") in _TOOL_AFTER:
                out.setdefault("tools", {})[action["tool"]] = _TOOL_AFTER[action["op"]]
                if action["tool"] == "clamp" and action["op"] == "open" and out.get("holding"):
                    out["holding"], out["holding_from"] = None, None     # let go
                elif action["tool"] == "clamp" and action["op"] == "close" and about and about[0] and not out.get("holding"):
                    out["holding"] = about[0]
                    # where it lay: where the clamp's tip closes (the agent says exactly once it has it)
                    out["holding_from"] = _tip_on_the_map(out, x, y, yaw)
            elif kind == "body_height" and action.get("level"):
                out.setdefault("body", {})["height"] = action["level"]
        except (TypeError, ValueError, KeyError):
            continue        # an action the agent will refuse moves nothing
    pose.update({"x": round(x, 4), "y": round(y, 4), "yaw": round(norm_deg(yaw), 2)})
    return out
