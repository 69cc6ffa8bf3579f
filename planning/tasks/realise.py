"""Turn the solver's ``act/3`` atoms into the executable actions of spec/robot.md.

The encodings decide which actions, in which order, with which gait, speed, limb and tool;
this module only fills in geometry that answer-set programs are poor at: the turn and walk
that bring an object within reach, limb targets in the body frame, and routes from
planning.paths. It dead-reckons the robot's pose through the plan to do so."""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Optional

from clingo import Symbol

from .errors import PlanningError
from .facts import Scene, norm_deg, stop_distance
from .robot import robot_data

FACE_TOLERANCE_DEG = 3.0
MIN_WALK_M = 0.02


@dataclass
class Pose:
    x: float
    y: float
    yaw: float           # degrees, counterclockwise from +x
    floor: Optional[int]


def _str(s: Symbol) -> str:
    return s.string if s.type.name == "String" else str(s)


def estimate_s(kind: str, p: dict[str, Any]) -> float:
    """Estimated duration of one executable action, from data/robot.json."""
    r = robot_data()
    if kind in ("walk", "follow_path"):
        length = p["distance_m"] if kind == "walk" else p["length_m"]
        v = min(float(p["speed_mm_s"]), r["gait_max_speed_mm_s"][p["gait"]]) / 1000.0
        return length / v if v > 0 else 0.0
    if kind == "turn":
        return abs(p["angle_deg"]) / r["turn_rate_deg_s"][p["gait"]]
    if kind == "body_rotate":
        return abs(p["angle_deg"]) / r["body_rotate"]["rate_deg_s"]
    if kind == "wait":
        return float(p["duration_s"])
    if kind == "limb_reach":
        return r["duration_s"]["limb_reach"]
    return float(r["duration_s"].get(kind, 0.0))


class Realiser:
    """Walks through the acts in time order, keeping the pose, and emits typed actions."""

    def __init__(self, scene: Scene):
        self.scene = scene
        st = scene.state
        floor = scene.floor
        if floor is None and scene.world is not None:
            floor = scene.world.world.start.get("floor")
        self.pose = Pose(st["pose"]["x"], st["pose"]["y"], st["pose"]["yaw"], floor)
        self.height = st["body"].get("height", "stand")
        self.out: list[tuple[str, dict[str, Any], int, float]] = []

    # -- emitting ------------------------------------------------------------------------
    def emit(self, kind: str, params: dict[str, Any], source: int, est: Optional[float] = None) -> None:
        self.out.append((kind, params, source, estimate_s(kind, params) if est is None else est))

    def walk(self, heading: float, dist_m: float, speed: int, gait: str, source: int) -> None:
        self.emit("walk", {"heading_deg": round(heading, 1), "distance_m": round(dist_m, 3),
                           "speed_mm_s": speed, "gait": gait}, source)
        b = math.radians(self.pose.yaw + heading)
        self.pose.x += dist_m * math.cos(b)
        self.pose.y += dist_m * math.sin(b)

    def turn(self, angle: float, gait: str, source: int) -> None:
        self.emit("turn", {"angle_deg": round(angle, 1), "gait": gait}, source)
        self.pose.yaw = norm_deg(self.pose.yaw + angle)

    def follow(self, route, speed: int, gait: str, source: int) -> None:
        params = {"waypoints": route.waypoints, "speed_mm_s": speed, "gait": gait}
        self.emit("follow_path", params, source, estimate_s("follow_path", dict(params, length_m=route.length_m)))
        last = route.waypoints[-1]
        if len(route.waypoints) >= 2:
            prev = route.waypoints[-2]
            if (last[0], last[1]) != (prev[0], prev[1]):
                self.pose.yaw = math.degrees(math.atan2(last[1] - prev[1], last[0] - prev[0]))
        self.pose.x, self.pose.y = float(last[0]), float(last[1])
        if len(last) > 2:
            self.pose.floor = int(last[2])

    # -- geometry ------------------------------------------------------------------------
    def _bearing(self, x: float, y: float) -> tuple[float, float]:
        dx, dy = x - self.pose.x, y - self.pose.y
        return math.hypot(dx, dy), norm_deg(math.degrees(math.atan2(dy, dx)) - self.pose.yaw)

    def _route_to(self, name: str, x: float, y: float, floor: int):
        wv = self.scene.world
        return wv.route((self.pose.x, self.pose.y, self.pose.floor), (x, y, floor), name)

    def approach(self, oid: str, speed: int, gait: str, source: int) -> None:
        o = self.scene.objects[oid]
        wv = self.scene.world
        reach = robot_data()["reach"]
        d, _ = self._bearing(o["x"], o["y"])
        here = wv.places_at(self.pose.x, self.pose.y, self.pose.floor) if self.pose.floor is not None else []
        far = o["floor"] != self.pose.floor or (d > reach["walk_limit_m"] and o.get("place") not in here)
        if far:
            room = o.get("inside_place") or o.get("place")
            loc = wv.location(room, o["floor"]) if room else None
            gx, gy = (loc.x, loc.y) if loc is not None else (o["x"], o["y"])
            self.follow(self._route_to(room or o["name"], gx, gy, o["floor"]), speed, gait, source)
        d, b = self._bearing(o["x"], o["y"])
        if abs(b) > FACE_TOLERANCE_DEG:
            self.turn(b, gait, source)
        step = d - stop_distance(o)
        if step > MIN_WALK_M:
            self.walk(0.0, step, speed, gait, source)

    def goto(self, place: str, speed: int, gait: str, source: int, leave: bool = False) -> None:
        wv = self.scene.world
        floor = self.pose.floor
        if leave:
            loc = wv.location("走廊", floor)
            if loc is None:
                raise PlanningError("no_route", f"no route out of {place}: no corridor on floor {floor}",
                                    source)
        else:
            loc = wv.location(place, floor)
            if loc is None:
                raise PlanningError("unknown_place", f"unknown place {place}", source)
        self.follow(self._route_to(place, loc.x, loc.y, loc.floor), speed, gait, source)

    def reach(self, limb: str, target: str, source: int) -> None:
        r = robot_data()
        if target in r["reach_points"]:
            x, y, z = r["reach_points"][target]
        else:
            o = self.scene.objects[target]
            d, b = self._bearing(o["x"], o["y"])
            size = o.get("size") or [0.1, 0.1, 0.1]
            near = max(d - min(size[0], size[1]) / 2, 0.0)
            x, y = near * math.cos(math.radians(b)), near * math.sin(math.radians(b))
            top = o["z"] + size[2]
            into = o["name"] in self.scene.containers
            z = (top + 0.05 if into else o["z"] + size[2] / 2) - r["body_height_m"][self.height]
        self.emit("limb_reach", {"limb": limb, "x": round(x, 3), "y": round(y, 3), "z": round(z, 3)},
                  source)

    # -- one atom ------------------------------------------------------------------------
    def act(self, prim: Symbol, source: int) -> None:
        name, args = prim.name, prim.arguments
        if name == "walk":
            h, d, s, g = args
            self.walk(h.number / 10, d.number / 1000, s.number, _str(g), source)
        elif name == "turn":
            self.turn(args[0].number / 10, _str(args[1]), source)
        elif name == "body_rotate":
            self.emit("body_rotate", {"angle_deg": args[0].number / 10}, source)
        elif name == "wait":
            self.emit("wait", {"duration_s": args[0].number / 1000}, source)
        elif name == "observe":
            what = _str(args[0])
            self.emit("observe", {"object": what or None}, source)
        elif name == "stop":
            self.emit("stop", {}, source)
        elif name == "set_speed":
            self.emit("set_speed", {"speed_mm_s": args[0].number}, source)
        elif name == "set_gait":
            self.emit("set_gait", {"gait": _str(args[0])}, source)
        elif name in ("limb_lift", "limb_lower"):
            self.emit(name, {"limb": _str(args[0])}, source)
        elif name == "tool":
            self.emit("tool", {"tool": _str(args[0]), "op": _str(args[1])}, source)
        elif name == "body_height":
            self.height = _str(args[0])
            self.emit("body_height", {"level": self.height}, source)
        elif name == "reach":
            self.reach(_str(args[0]), _str(args[1]), source)
        elif name == "approach":
            self.approach(str(args[0]), args[1].number, _str(args[2]), source)
        elif name in ("goto", "leave"):
            self.goto(_str(args[0]), args[1].number, _str(args[2]), source, leave=name == "leave")
        else:
            raise PlanningError("bad_value", f"the encodings produced an unknown action {prim}", source)
