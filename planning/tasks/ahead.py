"""Where the robot will be once the plans sent before a command have run.

A command sent while others are queued or running is carried out after them. The robot agent
runs plans in order, so the new plan must start from where those plans leave the robot, not from
the latest telemetry. Otherwise a route starts where the robot stood when the command was said,
a turn to face a thing is measured from the way it faced then, and a walk is checked against the
walls from the wrong spot. ``after`` plays the actions still to run over the telemetry state:
the pose and floor, the gait, the limbs, where their tool tips are, the tools and the body
height. It does not know what the clamp will hold.
"""
from __future__ import annotations

import copy
import math
from typing import Any, Iterable, Optional

from .facts import end_legs, norm_deg

# a tool's op and the state it leaves the tool in (robot.TOOL_STATES)
_TOOL_AFTER = {"open": "open", "close": "closed", "extend": "extended", "retract": "retracted"}


def after(state: Optional[dict[str, Any]], pending: Iterable[tuple[dict[str, Any], float]]) -> Optional[dict[str, Any]]:
    """``state`` (telemetry) as the executable actions ``pending`` leave it. Each is given with
    the share of it still to run: 1.0 for an action not begun, 1 - its progress for the running
    one (the telemetry pose is part-way through it). A state with no pose is returned as it is
    (the planner puts such a robot at the world's start). The state given is not changed."""
    if not isinstance(state, dict) or not isinstance(state.get("pose"), dict):
        return state
    out = copy.deepcopy(state)
    pose = out["pose"]
    try:
        x, y, yaw = float(pose.get("x") or 0.0), float(pose.get("y") or 0.0), float(pose.get("yaw") or 0.0)
    except (TypeError, ValueError):
        return state        # the planner refuses a bad pose itself (robot.normalise_state)
    for action, share in pending:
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
            elif kind == "body_height" and action.get("level"):
                out.setdefault("body", {})["height"] = action["level"]
        except (TypeError, ValueError, KeyError):
            continue        # an action the agent will refuse moves nothing
    pose.update({"x": round(x, 4), "y": round(y, 4), "yaw": round(norm_deg(yaw), 2)})
    return out
