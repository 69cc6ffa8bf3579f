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

from planning.world.world import OUTDOOR

from .errors import PlanningError, zh_reason, zh_step
from .facts import (AWAY_M, WALL_GAP_M, Scene, _sides, body_frame, end_legs, footprint_point, free_walk_m, names_thing,
                    norm_deg, spot_of)
from .robot import robot_data
from .worldview import RouteView

FACE_TOLERANCE_DEG = 3.0
MIN_WALK_M = 0.05    # shorter steps are within the limb's reach anyway
SHORT_LEG_M = 0.5    # a route's last leg shorter than this is walked before the body turns into it
LEAVE_SPOT_M = 10.0  # leaving an outdoor spot: this far along a road (a spot is the 5 m around it)
SPREAD_M = 0.6       # a thing carried to a place is set down this far from one set down there before
BEHIND_CLEAR_M = 0.2  # a thing's far side (走到桌子后面): the robot's centre this much beyond its radius off it
LOOK_RANGE_M = 8.0        # a thing this near, in sight, is turned to before a look for it (the camera's range)
LOOK_HALF_FOV_DEG = 25.0   # ... when it is farther off the heading than this (the camera sees ±37°)
NEAR_AHEAD_DEG = 120.0   # a thing near the robot within this of its heading is one it is going past
SIDE_DEG = {"backward": 0.0, "left": 90.0, "right": -90.0}   # a thing's side, off the way up to it
BEHIND_VIEW_M = 2.0   # ... beyond it as seen from this far back along the way up to it
ONWARD_FREE_M = 1.0   # ... facing on the way it went there when this much is free ahead, else away from it
ALONG_GAP_M = 0.15    # 沿着墙走: the robot's body this far off the wall
ALONG_NEAR_M = 5.0    # ... a wall at most this far from its body to walk along (a room's side wall from its middle)
ALONG_MIN_M = 0.3     # ... and at least this much free ahead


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
        v = float(p["speed_mm_s"]) / 1000.0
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


def _cut_short(route, o: dict[str, Any], standoff: float):
    """The route up to the first point (on the object's floor, every 5 cm along it) from which
    the object lies within ``standoff``; the rest of the way is a short straight step."""
    from .worldview import RouteView

    wps = route.waypoints
    size = o.get("size") or [0.1, 0.1, 0.1]
    for k in range(1, len(wps)):
        a, b = wps[k - 1], wps[k]
        if len(b) > 2 and (int(b[2]) != o["floor"] or int(a[2]) != int(b[2])):
            continue
        # no point of a segment is nearer the footprint than the segment's bounding box is
        gap_x = max(0.0, min(a[0], b[0]) - (o["x"] + size[0] / 2), (o["x"] - size[0] / 2) - max(a[0], b[0]))
        gap_y = max(0.0, min(a[1], b[1]) - (o["y"] + size[1] / 2), (o["y"] - size[1] / 2) - max(a[1], b[1]))
        if math.hypot(gap_x, gap_y) > standoff:
            continue
        seg = math.hypot(b[0] - a[0], b[1] - a[1])
        n = max(int(seg / 0.05), 1)
        j = 0
        while j <= n:
            x, y = a[0] + (b[0] - a[0]) * j / n, a[1] + (b[1] - a[1]) * j / n
            qx, qy = footprint_point(o, x, y)
            d = math.hypot(qx - x, qy - y)
            if d <= standoff:
                kept = [list(w) for w in wps[:k]] + [[round(x, 3), round(y, 3)] + list(b[2:])]
                length = sum(math.hypot(q[0] - p[0], q[1] - p[1]) for p, q in zip(kept, kept[1:]))
                return RouteView(kept, length)
            # the distance falls by at most one spacing (seg / n) per sample: skip the samples that
            # cannot be within the standoff yet
            j += max(1, int((d - standoff) * n / seg)) if seg > 0 else n + 1
    return route


def approach_route(wv: Any, o: dict[str, Any], x: float, y: float, floor: Optional[int]):
    """The route an approach to ``o`` from (x, y) on ``floor`` follows first, cut short where the
    thing comes within reach; None when it is near on the same floor (a turn and a step do)."""
    reach = robot_data()["reach"]
    qx, qy = footprint_point(o, x, y)
    if o["floor"] == floor and math.hypot(qx - x, qy - y) <= reach["walk_limit_m"]:
        return None
    # an obstacle's centre is blocked: the router finds a free cell beside it by name
    goal = (o.get("inside") or o["name"]) if o.get("obstacle") else (o["x"], o["y"], o["floor"])
    return _cut_short(wv.route((x, y, floor), goal, o["name"]), o, reach["standoff_m"])


def along_wall_route(wv: Any, tgt: dict[str, Any], place: str, pose: Pose, source: int):
    """沿着墙走 (facts.behind_things, side ``along``): the route beside a wall, ALONG_GAP_M off it,
    as far ahead as the way is free, and the heading along it. The way is the map axis nearest the
    robot's heading (the building's walls run along its axes); the wall is the one said (left,
    right: ``tgt["dir"]``) or the nearer one on either side, within ALONG_NEAR_M of the robot's
    body. The robot steps sideways to it, then walks on. No map here, no wall near or no way ahead
    is refused, saying which."""
    said = f"{zh_step('Move', source)}："
    floor = wv.world.floors.get(pose.floor) if pose.floor is not None else None
    if floor is None:
        raise PlanningError("no_route", f"Move (action {source + 1}): no map here to find a wall on", source,
                            zh=said + "这里没有地图，不知道墙在哪里")
    axis = round(pose.yaw / 90.0) * 90.0
    sides = {"left": free_walk_m(floor, pose.x, pose.y, axis + 90.0),
             "right": free_walk_m(floor, pose.x, pose.y, axis - 90.0)}
    side = tgt.get("dir") if tgt.get("dir") in sides else min(sides, key=sides.get)
    if sides[side] > ALONG_NEAR_M:
        where = {"left": "左边", "right": "右边"}[side] if tgt.get("dir") in sides else "附近"
        raise PlanningError("no_route", f"Move (action {source + 1}): no wall within {ALONG_NEAR_M:g} m "
                                        f"{side if tgt.get('dir') in sides else 'on either side'}", source,
                            zh=said + f"{where} {ALONG_NEAR_M:g} 米内没有墙可以沿着走")
    shift = max(0.0, sides[side] - ALONG_GAP_M)
    lat = math.radians(axis + (90.0 if side == "left" else -90.0))
    x1, y1 = pose.x + shift * math.cos(lat), pose.y + shift * math.sin(lat)
    ahead = free_walk_m(floor, x1, y1, axis) - WALL_GAP_M
    if ahead < ALONG_MIN_M:
        raise PlanningError("no_route", f"Move (action {source + 1}): no way ahead along the wall", source,
                            zh=said + "沿着墙往前已经没有路了")
    a = math.radians(axis)
    x2, y2 = x1 + ahead * math.cos(a), y1 + ahead * math.sin(a)
    points = [[pose.x, pose.y], [x1, y1]] if shift > 0.02 else [[pose.x, pose.y]]
    points.append([x2, y2])
    waypoints = [[round(x, 3), round(y, 3), pose.floor] for x, y in points]
    return RouteView(waypoints, shift + ahead), norm_deg(axis)


def behind_route(wv: Any, tgt: dict[str, Any], place: str, pose: Pose, held: Optional[str], source: int):
    """The route from ``pose`` to a thing's far side (facts.behind_things: 走到桌子后面, 绕过防爆罐,
    the Command's ``tgt``, the point place ``place``) and the heading on past the thing, which the
    robot turns to there (绕过防爆罐然后前进两米 goes on the way it was going).

    The point is BEHIND_CLEAR_M beyond the robot's radius off the thing's footprint, on the line
    through its centre from BEHIND_VIEW_M back along the way up to it (when near, back along the
    way the robot faces if the thing is ahead or beside, else from where it stands), turned up to 75° either way where that point is blocked; for a side
    (``tgt["side"]``: left, right), square to that line on that side, turned up to 45°. A thing that is
    not furniture is on no map: it is gone round by its side, never nearer than the robot's
    radius. A last leg shorter than SHORT_LEG_M (the snap onto the point) is not walked. The
    thing is the nearest of that name that the clamp does not hold, on the robot's floor before
    others (and in the place said, if one is); none, or no free point beyond it, is refused.
    Along a wall (side ``along``, 沿着墙走) is ``along_wall_route``."""
    if tgt.get("side") == "along":
        return along_wall_route(wv, tgt, place, pose, source)
    rooms = {wv.canonical(p) for p in tgt.get("in") or ()}
    things = [o for o in wv.objects() if names_thing(tgt["name"], o) and o["name"] != held
              and not o.get("inside") and (not rooms or wv.canonical(o.get("place") or "") in rooms)]

    def far(o: dict[str, Any]) -> float:
        d = math.hypot(o["x"] - pose.x, o["y"] - pose.y)
        return d + (0.0 if o.get("floor") == pose.floor else 1e6)

    said = f"{zh_step('Move', source)}："
    if not things:
        raise PlanningError("object_not_found", f"Move (action {source + 1}): object not found: {tgt['name']}",
                            source, zh=said + zh_reason("object_not_found", [tgt["name"]]))
    o = min(things, key=far)
    floor = wv.world.floors.get(o["floor"])
    if floor is None:
        raise PlanningError("no_route", f"no route to {place}: {tgt['name']} is on no floor with a map",
                            source, zh=said + zh_reason("no_route", [place]))
    r = approach_route(wv, o, pose.x, pose.y, pose.floor)
    hc, hs = math.cos(math.radians(pose.yaw)), math.sin(math.radians(pose.yaw))
    if r is not None:
        vx, vy = _came_from(r.waypoints, o["floor"])
    elif abs(norm_deg(math.degrees(math.atan2(o["y"] - pose.y, o["x"] - pose.x)) - pose.yaw)) <= NEAR_AHEAD_DEG:
        # near, ahead or beside: as the way the robot is going comes up to it (从右侧绕过: beside it already)
        vx, vy = pose.x - BEHIND_VIEW_M * hc, pose.y - BEHIND_VIEW_M * hs
    else:
        vx, vy = pose.x, pose.y
    if math.hypot(o["x"] - vx, o["y"] - vy) < 1e-3:
        vx, vy = vx - hc, vy - hs
    base = math.atan2(o["y"] - vy, o["x"] - vx)
    side = SIDE_DEG[tgt.get("side") or "backward"]
    hx, hy = (o.get("size") or [0.1, 0.1])[0] / 2, (o.get("size") or [0.1, 0.1])[1] / 2
    radius = wv.world.robot_radius_m
    clear = radius + BEHIND_CLEAR_M
    grown = floor.inflated

    def free(x: float, y: float) -> bool:
        row, col = floor.to_cell(x, y)
        return floor.in_bounds(row, col) and not grown[row, col]

    def route(a: tuple[float, float, Optional[int]], x: float, y: float):
        try:
            return wv.route(a, (x, y, o["floor"]), place)
        except PlanningError:
            return None

    here = (pose.x, pose.y, pose.floor)
    for turn in (0, 15, -15, 30, -30, 45, -45, 60, -60, 75, -75)[:11 if not side else 7]:
        ux, uy = math.cos(base + math.radians(side + turn)), math.sin(base + math.radians(side + turn))
        edge = min(hx / abs(ux) if abs(ux) > 1e-9 else math.inf, hy / abs(uy) if abs(uy) > 1e-9 else math.inf)
        bx, by = o["x"] + ux * (edge + clear), o["y"] + uy * (edge + clear)
        way = route(here, bx, by) if free(bx, by) else None
        if way is None:
            continue
        # on the way it was going where that is free (along a corridor), else away from the thing
        onward = math.degrees(base)
        if free_walk_m(floor, bx, by, onward) < ONWARD_FREE_M:
            onward += side + turn
        if o.get("obstacle") or not _crosses(way, o, radius):
            return _unsnapped(way), onward
        for side in (1, -1):
            sx, sy = o["x"] - side * uy * (max(hx, hy) + clear), o["y"] + side * ux * (max(hx, hy) + clear)
            first = route(here, sx, sy) if free(sx, sy) else None
            then = route((sx, sy, o["floor"]), bx, by) if first is not None else None
            if then is not None:
                joined = RouteView(first.waypoints + then.waypoints[1:], first.length_m + then.length_m)
                if not _crosses(joined, o, radius):
                    return _unsnapped(joined), onward
    raise PlanningError("no_route", f"no route to {place}: no free spot on that side of the {tgt['name']}", source,
                        zh=said + f"{place}没有能站的地方")


def _came_from(waypoints, floor: int) -> tuple[float, float]:
    """The point BEHIND_VIEW_M back along a route from its end, on the end's floor (where it
    leaves the floor's lift or stairs, if that is nearer): the way the robot comes up to a thing."""
    wps = [w for w in waypoints if len(w) < 3 or int(w[2]) == floor]
    left = BEHIND_VIEW_M
    for b, a in zip(wps[::-1], wps[-2::-1]):
        seg = math.hypot(b[0] - a[0], b[1] - a[1])
        if seg >= left:
            return b[0] + (a[0] - b[0]) * left / seg, b[1] + (a[1] - b[1]) * left / seg
        left -= seg
    return wps[0][0], wps[0][1]


def _unsnapped(route):
    """A route without its last leg when that is shorter than SHORT_LEG_M (and another is left)."""
    wps = route.waypoints
    if len(wps) < 3 or wps[-1][2:] != wps[-2][2:]:
        return route
    last = math.hypot(wps[-1][0] - wps[-2][0], wps[-1][1] - wps[-2][1])
    return RouteView(wps[:-1], route.length_m - last) if last < SHORT_LEG_M else route


def _crosses(route, o: dict[str, Any], r: float) -> bool:
    """Whether a route comes nearer a thing's footprint than ``r`` (the robot's radius) on its floor."""
    wps = [w for w in route.waypoints if len(w) < 3 or int(w[2]) == o["floor"]]
    for a, b in zip(wps, wps[1:]):
        n = max(int(math.hypot(b[0] - a[0], b[1] - a[1]) / 0.05), 1)
        for j in range(n + 1):
            x, y = a[0] + (b[0] - a[0]) * j / n, a[1] + (b[1] - a[1]) * j / n
            qx, qy = footprint_point(o, x, y)
            if math.hypot(qx - x, qy - y) < r:
                return True
    return False


def _in_sight(floor: Any, x: float, y: float, o: dict[str, Any]) -> bool:
    """Whether nothing on the floor's map (walls, furniture) stands between (x, y) and the
    nearest point of a thing's footprint (its own cells, and the robot's, are no hindrance)."""
    qx, qy = footprint_point(o, x, y)
    d = math.hypot(qx - x, qy - y)
    n = int(d / (floor.resolution_m / 2))
    for k in range(1, n):
        px, py = x + (qx - x) * k / n, y + (qy - y) * k / n
        if math.hypot(px - x, py - y) < 0.3 or math.hypot(px - qx, py - qy) < 0.1:
            continue
        row, col = floor.to_cell(px, py)
        if floor.in_bounds(row, col) and floor.grid[row, col]:
            return False
    return True


def _in_workspace(limb: str, x: float, y: float, z: float) -> tuple[float, float, float]:
    """A limb target kept inside the limb's workspace (robot.json: reach.workspace_m, reach.z_m)."""
    r = robot_data()["reach"]
    box, zr = r["workspace_m"][limb], r["z_m"]
    return (min(max(x, box["x"][0]), box["x"][1]), min(max(y, box["y"][0]), box["y"][1]),
            min(max(z, zr[0]), zr[1]))


class Realiser:
    """Walks through the acts in time order, keeping the pose, and emits typed actions."""

    def __init__(self, scene: Scene):
        self.scene = scene
        st = scene.state
        floor = scene.floor
        if floor is None and scene.world is not None:
            floor = scene.world.world.start.get("floor")
        self.pose = Pose(st["pose"]["x"], st["pose"]["y"], st["pose"]["yaw"], floor)
        self.start_floor = floor
        # the body's height over the floor: the telemetry's, else the nominal one of its level
        z = st["pose"].get("z") or 0.0
        self.body_z = z if z > 0.05 else robot_data()["body_height_m"][st["body"].get("height", "stand")]
        self.out: list[tuple[str, dict[str, Any], int, float]] = []
        self.aims: dict[int, list[float]] = {}      # index in ``out`` → the map point a reach goes to
        # where each limb's tool tip is (body frame), for a nudge: the telemetry's, then each reach's
        self.tips: dict[str, tuple[float, float, float]] = dict(st.get("reach") or {})
        # what each limb last reached, and the object the clamp holds: a thing let go lies where
        # the clamp let it go (the one held at the start has no place of its own till then)
        self.reached: dict[str, str] = {}
        self.held: Optional[str] = "held" if "held" in scene.objects else None
        self.gait: str = st.get("gait") or robot_data()["preferred_gait"]

    # -- emitting ------------------------------------------------------------------------
    def emit(self, kind: str, params: dict[str, Any], source: int, est: Optional[float] = None) -> None:
        self.out.append((kind, params, source, estimate_s(kind, params) if est is None else est))
        if params.get("gait"):
            self.gait = params["gait"]      # the gait the robot walks in from here on

    def face_to_look(self, what: str, source: int) -> None:
        """Before a look for a thing (检查a308的爆炸物, 看看电线): turn to face the nearest one the
        world has in sight (on this floor, within the camera's range, nothing on the map between)
        when it lies outside the camera's view; none in sight, the look is as the robot stands."""
        wv, p = self.scene.world, self.pose
        floor = wv.world.floors.get(p.floor) if p.floor is not None else None
        if floor is None:
            return
        held = self.scene.objects.get(self.held, {}).get("name") if self.held else None
        seen = []
        for o in wv.objects():
            if o.get("floor") != p.floor or o.get("inside") or o["name"] == held or not names_thing(what, o):
                continue
            d, b = self._bearing(o["x"], o["y"])
            if d <= LOOK_RANGE_M and _in_sight(floor, p.x, p.y, o):
                seen.append((d, b))
        if seen:
            _, b = min(seen)
            if abs(b) > LOOK_HALF_FOV_DEG:
                self.turn(b, self.gait, source)

    def walk(self, heading: float, dist_m: float, speed: int, gait: str, source: int) -> None:
        self.emit("walk", {"heading_deg": round(heading, 1), "distance_m": round(dist_m, 3),
                           "speed_mm_s": speed, "gait": gait}, source)
        b = math.radians(self.pose.yaw + heading)
        self.pose.x += dist_m * math.cos(b)
        self.pose.y += dist_m * math.sin(b)

    def walk_away(self, away: dict[str, Any], said_m: float, speed: int, gait: str, source: int) -> None:
        """离开火焰 (facts.away_from_things): straight away from the nearest such thing on the floor
        the robot is on now (on the side said, if one is), ``said_m`` when a distance was said, else
        until ``AWAY_M`` from it (1 m at least). Nothing when it is that far already, or when the
        things of that name lie on other floors only; none on this floor for a side or a distance
        said is ``object_not_found``. The thing in the clamp goes with the robot: no thing to leave."""
        name, side = away["name"], away.get("dir")
        things = [o for oid, o in self.scene.objects.items()
                  if oid != self.held and not o.get("held") and not o.get("inside") and names_thing(name, o)]
        near = [o for o in things if o.get("floor") == self.pose.floor
                and (not side or side in _sides(self._bearing(o["x"], o["y"])[1]))]
        if not near:
            if things and not side and not away.get("distance"):
                return
            raise PlanningError("object_not_found", f"Leave (action {source + 1}): object not found: {name}",
                                source, zh=f"{zh_step('Leave', source)}：{zh_reason('object_not_found', [name])}")
        o = min(near, key=lambda o: self._bearing(o["x"], o["y"])[0])
        d = self._bearing(o["x"], o["y"])[0]
        if d >= AWAY_M and not away.get("distance"):
            return
        off = math.degrees(math.atan2(self.pose.y - o["y"], self.pose.x - o["x"])) if d > 1e-3 else self.pose.yaw + 180
        metres = said_m if away.get("distance") else round(max(1.0, AWAY_M - d), 2)
        self.walk(norm_deg(off - self.pose.yaw), metres, speed, gait, source)

    def turn(self, angle: float, gait: str, source: int) -> None:
        if round(angle, 1) == 0:
            return      # 面向东边 facing east already: no turn of 0°
        self.emit("turn", {"angle_deg": round(angle, 1), "gait": gait}, source)
        self.pose.yaw = norm_deg(self.pose.yaw + angle)

    def follow(self, route, speed: int, gait: str, source: int) -> None:
        params = {"waypoints": route.waypoints, "speed_mm_s": speed, "gait": gait}
        est = estimate_s("follow_path", dict(params, length_m=route.length_m))
        # the robot ends facing along the last leg (robotsim turns on the spot into it), the
        # first leg starting where it stands; a leg too short to have turned into while walking
        # costs that turn
        legs = end_legs(self.pose.x, self.pose.y, route.waypoints)
        if legs:
            yaw = math.degrees(math.atan2(legs[-1][1], legs[-1][0]))
            if math.hypot(*legs[-1]) < SHORT_LEG_M:
                before = math.degrees(math.atan2(legs[-2][1], legs[-2][0])) if len(legs) > 1 else self.pose.yaw
                est += abs(norm_deg(yaw - before)) / robot_data()["turn_rate_deg_s"][gait]
        self.emit("follow_path", params, source, est)
        last = route.waypoints[-1]
        if legs:
            self.pose.yaw = yaw
        self.pose.x, self.pose.y = float(last[0]), float(last[1])
        if len(last) > 2:
            self.pose.floor = int(last[2])

    # -- geometry ------------------------------------------------------------------------
    def _bearing(self, x: float, y: float) -> tuple[float, float]:
        dx, dy = x - self.pose.x, y - self.pose.y
        return math.hypot(dx, dy), norm_deg(math.degrees(math.atan2(dy, dx)) - self.pose.yaw)

    def _route_to(self, goal, name: str):
        return self.scene.world.route((self.pose.x, self.pose.y, self.pose.floor), goal, name)

    def approach(self, oid: str, speed: int, gait: str, source: int) -> None:
        """Bring an object within reach of the front limbs: a route when it is far or on another
        floor (cut short where the object comes within reach), then face it and step up to it."""
        o = self.scene.objects[oid]
        standoff = robot_data()["reach"]["standoff_m"]
        r = approach_route(self.scene.world, o, self.pose.x, self.pose.y, self.pose.floor)
        if r is not None:
            self.follow(r, speed, gait, source)
        qx, qy = footprint_point(o, self.pose.x, self.pose.y)
        d, b = self._bearing(qx, qy)
        if abs(b) > FACE_TOLERANCE_DEG:
            self.turn(b, gait, source)
        if d - standoff > MIN_WALK_M:
            self.walk(0.0, d - standoff, speed, gait, source)

    def goto(self, place: str, speed: int, gait: str, source: int, leave: bool = False) -> None:
        if place in self.scene.behinds:
            route, onward = self.behind(place, source)
            self.follow(route, speed, gait, source)
            if abs(norm_deg(onward - self.pose.yaw)) > FACE_TOLERANCE_DEG:
                self.turn(norm_deg(onward - self.pose.yaw), gait, source)
            return
        goal: Any = place
        spot = spot_of(place, self.scene.state)
        if spot is not None:
            # back where the Command found the robot (facts.come_back), or where it was before its
            # last command (回到刚才的位置)
            goal = (spot[0], spot[1], spot[2] if spot[2] is not None else self.start_floor)
            if not self.scene.state.get("unmapped"):
                self.follow(self._route_to(goal, place), speed, gait, source)
            else:
                # the robot said where it stands but no floor (the flat test floor): the shipped world's
                # walls are not there, so straight back (it came that way), with no floor to the points
                self.follow(RouteView([[self.pose.x, self.pose.y], [goal[0], goal[1]]],
                                      math.hypot(goal[0] - self.pose.x, goal[1] - self.pose.y)), speed, gait, source)
            return
        if leave and (self.pose.floor == OUTDOOR or place == self.scene.world.world.building):
            # an outdoor spot, or the building (from inside too): off along a road
            self.follow(self._route_to(self._off_spot(place, source), f"{place}外"), speed, gait, source)
            return
        if leave:
            # leaving a room ends on the corridor's centre line, at the point nearest the robot
            loc = self.scene.world.location("走廊", self.pose.floor)
            if loc is None or loc.rect is None:
                raise PlanningError("no_route", f"no route out of {place}: no corridor on this floor", source,
                                    zh=f"无法离开{place}：这一层没有走廊")
            x0, y0, x1, y1 = loc.rect
            if x1 - x0 >= y1 - y0:
                goal = (min(max(self.pose.x, x0 + 0.5), x1 - 0.5), (y0 + y1) / 2, loc.floor)
            else:
                goal = ((x0 + x1) / 2, min(max(self.pose.y, y0 + 0.5), y1 - 0.5), loc.floor)
        route = self._route_to(goal, "走廊" if leave else place)
        if self.held is not None and not leave:
            route = self._beside_what_lies_there(route, place)
        self.follow(route, speed, gait, source)

    def behind(self, place: str, source: int):
        """The route to a thing's far side and the heading on past it (behind_route), from here."""
        held = self.scene.objects.get(self.held, {}).get("name") if self.held else None
        return behind_route(self.scene.world, self.scene.behinds[place], place, self.pose, held, source)

    def _beside_what_lies_there(self, route, place: str):
        """A thing carried to a place where another lies already (set down by the plan, 把所有易燃物搬
        到a301, or before it): a route that ends a step aside, so that the one carried is set down
        beside it, not on it. Where no such end lies in the place, the route as it was."""
        reach = robot_data()["reach_points"]["ground"][0]

        def end_yaw(r) -> float:
            legs = end_legs(self.pose.x, self.pose.y, r.waypoints)
            return math.atan2(legs[-1][1], legs[-1][0]) if legs else math.radians(self.pose.yaw)

        def drop_at(r) -> tuple[float, float, Optional[int]]:
            yaw, end = end_yaw(r), r.waypoints[-1]
            floor = int(end[2]) if len(end) > 2 else self.pose.floor
            return end[0] + reach * math.cos(yaw), end[1] + reach * math.sin(yaw), floor

        # the things the plan knows of where it has them, and the world's others (set down by an
        # earlier command too: telemetry ``moved``)
        named = {o.get("name") for o in self.scene.objects.values()}
        lying = [o for oid, o in self.scene.objects.items()
                 if oid != self.held and "x" in o and not o.get("held") and not o.get("inside")]
        lying += [o for o in self.scene.world.objects() if o["name"] not in named]

        def taken(x: float, y: float, floor: Optional[int]) -> bool:
            return any(o.get("floor") == floor and math.hypot(o["x"] - x, o["y"] - y) < SPREAD_M for o in lying)

        x, y, floor = drop_at(route)
        if not taken(x, y, floor):
            return route
        end, yaw = route.waypoints[-1], end_yaw(route)
        for k in (1, -1, 2, -2):
            sx, sy = end[0] - k * SPREAD_M * math.sin(yaw), end[1] + k * SPREAD_M * math.cos(yaw)
            if place not in self.scene.world.places_at(sx, sy, floor):
                continue
            try:
                r = self._route_to((sx, sy, floor), place)
            except PlanningError:
                continue
            if not taken(*drop_at(r)):
                return r
        return route

    def _off_spot(self, place: str, source: int) -> tuple[float, float, int]:
        """Where leaving an outdoor spot ends: LEAVE_SPOT_M along the road from it that heads
        most nearly where the robot faces (the whole road when it is shorter)."""
        world = self.scene.world.world
        wp = world.place(place)
        loc = next((loc for loc in wp.locations if loc.floor == OUTDOOR), None) if wp is not None else None
        roads = world.roads.neighbours().get(loc.node, []) if loc is not None and loc.node else []
        if not roads:
            raise PlanningError("no_route", f"no route out of {place}: no road leads from it", source,
                                zh=f"无法离开{place}：没有道路通向那里")
        yaw = math.radians(self.pose.yaw)

        def ahead(item: tuple[str, float]) -> float:
            nx, ny = world.roads.nodes[item[0]]
            return -((nx - loc.x) * math.cos(yaw) + (ny - loc.y) * math.sin(yaw)) / max(math.hypot(nx - loc.x, ny - loc.y), 1e-6)

        nx, ny = world.roads.nodes[min(roads, key=ahead)[0]]
        f = min(1.0, LEAVE_SPOT_M / max(math.hypot(nx - loc.x, ny - loc.y), 1e-6))
        return (loc.x + f * (nx - loc.x), loc.y + f * (ny - loc.y), OUTDOOR)

    def reach(self, limb: str, target: str, source: int) -> None:
        r = robot_data()
        on_thing = False
        if target in self.scene.nudges:
            # a nudge (右臂往左移一点): from where the tip is (else from the front point), kept
            # inside the limb's workspace
            base = self.tips.get(limb) or r["reach_points"]["front"]
            x, y, z = _in_workspace(limb, *(b + d for b, d in zip(base, self.scene.nudges[target])))
        elif target in r["reach_points"]:
            x, y, z = r["reach_points"][target]
        else:
            # the nearest point of the object's surface, kept inside the limb's workspace (a
            # target over it, such as a tall tank's rim, is reached as high as the limb goes)
            o = self.scene.objects[target]
            x, y = body_frame(self.pose.x, self.pose.y, self.pose.yaw,
                              *footprint_point(o, self.pose.x, self.pose.y))
            size = o.get("size") or [0.1, 0.1, 0.1]
            if any(names_thing(c, o) for c in self.scene.containers):     # put into: over the top
                z_world = o["z"] + size[2] + 0.05
            else:                                      # work low on it, where a limb gets
                z_world = o["z"] + min(size[2] / 2, 0.15)
            x, y, z = _in_workspace(limb, x, y, z_world - self.body_z)
            on_thing = True
        if on_thing:
            # the same point on the map, for the robot to reach from where it stands (a walk ends a
            # few centimetres off where it was planned to; robotsim.link ``aims``)
            c, s = math.cos(math.radians(self.pose.yaw)), math.sin(math.radians(self.pose.yaw))
            self.aims[len(self.out)] = [round(self.pose.x + x * c - y * s, 3), round(self.pose.y + x * s + y * c, 3)]
        self.emit("limb_reach", {"limb": limb, "x": round(x, 3), "y": round(y, 3), "z": round(z, 3)}, source)
        self.tips[limb] = (x, y, z)
        self.reached[limb] = target

    def clamp(self, op: str) -> None:
        """Keep track of what the clamp holds; a thing let go is put where the clamp is."""
        if op == "close" and self.reached.get("left_limb") in self.scene.objects:
            self.held = self.reached["left_limb"]
        elif op == "open" and self.held is not None:
            x, y, _ = self.tips.get("left_limb") or robot_data()["reach_points"]["front"]
            c, s = math.cos(math.radians(self.pose.yaw)), math.sin(math.radians(self.pose.yaw))
            o = self.scene.objects[self.held]
            self.scene.objects[self.held] = dict(o, x=self.pose.x + x * c - y * s, y=self.pose.y + x * s + y * c,
                                                  z=0.0, floor=self.pose.floor)
            self.held = None

    # -- one atom ------------------------------------------------------------------------
    def act(self, prim: Symbol, source: int, index: Optional[int] = None) -> None:
        """Realise one act for the Command action ``source`` (as said), ``index`` the planner's own."""
        name, args = prim.name, prim.arguments
        if name == "walk" and index in self.scene.aways:
            h, d, s, g = args
            self.walk_away(self.scene.aways[index], d.number / 1000, s.number, _str(g), source)
        elif name == "walk":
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
            if what and index in self.scene.looks and self.scene.world is not None:
                self.face_to_look(what, source)
            self.emit("observe", {"object": what or None}, source)
        elif name == "stop":
            self.emit("stop", {}, source)
        elif name == "set_speed":
            self.emit("set_speed", {"speed_mm_s": args[0].number}, source)
        elif name == "set_gait":
            self.emit("set_gait", {"gait": _str(args[0])}, source)
        elif name in ("limb_lift", "limb_lower"):
            self.emit(name, {"limb": _str(args[0])}, source)
            self.tips.pop(_str(args[0]), None)      # down, or in its lifted pose: not where it reached
        elif name == "tool":
            self.emit("tool", {"tool": _str(args[0]), "op": _str(args[1])}, source)
            if _str(args[0]) == "clamp":
                self.clamp(_str(args[1]))
        elif name == "body_height":
            level = _str(args[0])
            self.body_z = robot_data()["body_height_m"][level]
            self.emit("body_height", {"level": level}, source)
        elif name == "reach":
            self.reach(_str(args[0]), _str(args[1]), source)
        elif name == "approach":
            self.approach(str(args[0]), args[1].number, _str(args[2]), source)
        elif name in ("goto", "leave"):
            self.goto(_str(args[0]), args[1].number, _str(args[2]), source, leave=name == "leave")
        else:
            raise PlanningError("bad_value", f"the encodings produced an unknown action {prim}", source)
