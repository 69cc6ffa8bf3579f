"""Routes in the world: indoor floors (HPA* on the inflated grid), the elevator between floors,
the building exit, and the outdoor road graph. ``route(world, start, goal) -> Route``.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Any, Optional, Union

import numpy as np

from planning.world.world import OUTDOOR, OUTSIDE_DOOR_M, outside_door

from .errors import PathError
from .grid import Grid
from .hpa import HPAStar
from .roads import road_route
from .smoothing import string_pull

CLUSTER_SIZE = 32
SNAP_M = 0.5  # a start or goal inside the robot's clearance margin is moved at most this far


@dataclass
class Segment:
    """One leg of a route: ``walk`` on a floor, ``elevator`` between floors, or ``road`` outdoors."""

    kind: str
    floor: int
    waypoints: list[tuple[float, float]]
    to_floor: Optional[int] = None

    @property
    def length_m(self) -> float:
        return sum(math.dist(a, b) for a, b in zip(self.waypoints, self.waypoints[1:]))

    def to_json(self) -> dict[str, Any]:
        d = {"kind": self.kind, "floor": self.floor, "length_m": round(self.length_m, 3),
             "waypoints": [[round(x, 3), round(y, 3)] for x, y in self.waypoints]}
        if self.to_floor is not None:
            d["to_floor"] = self.to_floor
        return d


@dataclass
class Route:
    """A planned route. ``waypoints`` are [x, y, floor] in metres (floor 0 = outdoors)."""

    segments: list[Segment]
    goal: str
    kind: str
    waypoints: list[list[float]] = field(default_factory=list)

    @property
    def length_m(self) -> float:
        """Distance walked (elevator rides count zero)."""
        return sum(s.length_m for s in self.segments if s.kind != "elevator")

    @property
    def floors(self) -> list[int]:
        out: list[int] = []
        for s in self.segments:
            for f in (s.floor, s.to_floor):
                if f is not None and (not out or out[-1] != f):
                    out.append(f)
        return out

    def to_json(self) -> dict[str, Any]:
        return {"goal": self.goal, "kind": self.kind, "length_m": round(self.length_m, 3),
                "floors": self.floors, "waypoints": [[round(x, 3), round(y, 3), f] for x, y, f in self.waypoints],
                "segments": [s.to_json() for s in self.segments]}


def _planner(world, floor: int) -> HPAStar:
    """The floor's HPA* planner over its inflated grid, built once per world and floor."""
    p = world.planners.get(floor)
    if p is None:
        p = HPAStar(Grid(world.floors[floor].inflated), CLUSTER_SIZE)
        world.planners[floor] = p
    return p


def prepare(world, floors=None) -> dict[int, float]:
    """Build the floors' planners now (e.g. at server start) instead of on the first route.

    Returns the build time in seconds per floor.
    """
    out = {}
    for n in sorted(world.floors) if floors is None else floors:
        t0 = time.perf_counter()
        _planner(world, n)
        out[n] = time.perf_counter() - t0
    return out


def _free_cell(world, floor: int, x: float, y: float, what: str) -> tuple[int, int]:
    """The planning cell for a point: its own cell, or the nearest free one within SNAP_M."""
    f = world.floors[floor]
    r, c = f.to_cell(x, y)
    if not f.in_bounds(r, c):
        raise PathError("off_map", f"{what} ({x:.2f}, {y:.2f}) is outside floor {floor}")
    if f.grid[r, c]:
        raise PathError(f"{what}_blocked", f"{what} ({x:.2f}, {y:.2f}) on floor {floor} is inside an obstacle")
    inf = f.inflated
    if not inf[r, c]:
        return r, c
    k = int(math.ceil(SNAP_M / f.resolution_m))
    r0, c0 = max(r - k, 0), max(c - k, 0)
    win = inf[r0:r + k + 1, c0:c + k + 1]
    free = np.argwhere(~win)
    if free.size == 0:
        raise PathError(f"{what}_blocked", f"{what} ({x:.2f}, {y:.2f}) on floor {floor} is too close to walls")
    d = (free[:, 0] + r0 - r) ** 2 + (free[:, 1] + c0 - c) ** 2
    rr, cc = free[int(np.argmin(d))]
    return int(rr + r0), int(cc + c0)


def _walk(world, floor: int, a: tuple[float, float], b: tuple[float, float]) -> Segment:
    if floor not in world.floors:
        raise PathError("no_floor", f"there is no floor {floor}")
    f = world.floors[floor]
    sa = _free_cell(world, floor, a[0], a[1], "start")
    sb = _free_cell(world, floor, b[0], b[1], "goal")
    planner = _planner(world, floor)
    path = planner.find(sa, sb)
    corners = string_pull(planner.grid, path.corners or path.cells)
    pts = [f.to_xy(r, c) for r, c in corners]
    pts[0] = (float(a[0]), float(a[1])) if sa == f.to_cell(*a) else pts[0]
    if sb == f.to_cell(*b):
        pts[-1] = (float(b[0]), float(b[1]))
    if len(pts) == 1:
        pts.append(pts[0])
    return Segment("walk", floor, pts)


@dataclass
class _Spot:
    floor: int
    x: float
    y: float
    name: str
    node: Optional[str] = None


LEAVE_M = OUTSIDE_DOOR_M  # how far outside a door "leave the room" ends


def leave_point(world, name: str, near_floor: Optional[int] = None) -> dict:
    """Where "leave <place>" ends: LEAVE_M outside the place's first door, or outside the building.

    Returns {"floor", "x", "y", "name"}; raises PathError for unknown places and doorless areas.
    """
    place = world.place(name)
    if place is None:
        raise PathError("unknown_place", f"{name!r} is not a place in the lexicon")
    if place.name == world.building:
        ex = _exit(world)
        x, y = world.roads.nodes[ex["node"]]
        return {"floor": OUTDOOR, "x": x, "y": y, "name": f"{place.name}外"}
    loc = (place.location_on(near_floor) if near_floor is not None else None) or \
        next((loc for loc in place.locations if loc.doors), None)
    if loc is None or not loc.doors:
        raise PathError("no_location", f"{place.name} has no door to leave by")
    x, y = outside_door(loc.doors[0], LEAVE_M)
    return {"floor": loc.floor, "x": x, "y": y, "name": f"{place.name}外"}


def _object_spot(world, name: str, place: Optional[str], near: Optional[_Spot]) -> _Spot:
    """Beside the object called ``name`` (in ``place`` if given), the nearest one to ``near``."""
    objs = world.objects_named(name)
    if place:
        wp = world.place(place)
        objs = [o for o in objs if wp is not None and o["place"] == wp.name]
    if not objs:
        where = f" in {place}" if place else ""
        raise PathError("unknown_place", f"no object {name!r}{where} on the map")

    def key(o):
        if near is None:
            return (0, o["floor"], 0.0)
        return (o["floor"] != near.floor, o["floor"], math.dist((o["x"], o["y"]), (near.x, near.y)))

    o = min(objs, key=key)
    x, y = _approach(world, o)
    return _Spot(o["floor"], x, y, o["name"])


def _as_spot(world, where: Union[str, dict], near: Optional[_Spot], what: str) -> _Spot:
    near_floor = near.floor if near is not None else None
    if isinstance(where, dict) and "object" in where:
        return _object_spot(world, str(where["object"]), where.get("place"), near)
    if isinstance(where, dict) and "leave" in where:
        where = leave_point(world, str(where["leave"]), near_floor)
    elif isinstance(where, dict) and "x" not in where and where.get("name"):
        where = str(where["name"])      # a Command Place: resolve by its name
    if isinstance(where, dict):
        try:
            floor = int(where["floor"] if "floor" in where or near_floor is None else near_floor)
            x, y = float(where["x"]), float(where["y"])
        except (KeyError, TypeError, ValueError) as exc:
            raise PathError("bad_request", f"{what} must be {{'floor', 'x', 'y'}}: {exc}") from exc
        if floor != OUTDOOR and floor not in world.floors:
            raise PathError("no_floor", f"{what}: there is no floor {floor}")
        return _Spot(floor, x, y, where.get("name") or f"({x:.2f}, {y:.2f})@{floor}")
    if not isinstance(where, str) or not where.strip():
        raise PathError("bad_request", f"{what} must be a place name or {{'floor', 'x', 'y'}}")
    place = world.place(where)
    if place is None:
        if world.objects_named(where):
            return _object_spot(world, where, None, near)
        raise PathError("unknown_place", f"{where!r} is neither a place in the lexicon nor an object")
    if not place.locations:
        raise PathError("no_location", f"{place.name} has no location on the map")
    loc = place.location_on(near_floor) if near_floor is not None else None
    if loc is None:
        loc = place.locations[0]
    return _Spot(loc.floor, loc.x, loc.y, place.name, loc.node)


def _approach(world, obj: dict) -> tuple[float, float]:
    """A free point to stand at beside an object: the nearest plannable cell to its centre."""
    f = world.floors[obj["floor"]]
    r, c = f.to_cell(obj["x"], obj["y"])
    k = int(math.ceil(2.0 / f.resolution_m))
    r0, c0 = max(r - k, 0), max(c - k, 0)
    free = np.argwhere(~f.inflated[r0:r + k + 1, c0:c + k + 1])
    if free.size == 0:
        raise PathError("goal_blocked", f"no free place to stand near {obj['name']}")
    d = (free[:, 0] + r0 - r) ** 2 + (free[:, 1] + c0 - c) ** 2
    rr, cc = free[int(np.argmin(d))]
    return f.to_xy(int(rr + r0), int(cc + c0))


def _exit(world) -> dict:
    if not world.exits:
        raise PathError("unreachable", "the building has no exit to the road graph")
    return world.exits[0]


def _elevator_xy(world) -> tuple[float, float]:
    e = world.elevator
    if not e:
        raise PathError("unreachable", "the world has no elevator between floors")
    return float(e["x"]), float(e["y"])


def _indoor_legs(world, a: _Spot, b: _Spot) -> list[Segment]:
    """Walk on a's floor, ride the elevator if b is elsewhere, walk on b's floor."""
    if a.floor == b.floor:
        return [_walk(world, a.floor, (a.x, a.y), (b.x, b.y))]
    served = set(world.elevator.get("floors", [])) if world.elevator else set()
    for f in (a.floor, b.floor):
        if f not in served:
            raise PathError("unreachable", f"the elevator does not serve floor {f}")
    ex, ey = _elevator_xy(world)
    return [_walk(world, a.floor, (a.x, a.y), (ex, ey)),
            Segment("elevator", a.floor, [(ex, ey), (ex, ey)], to_floor=b.floor),
            _walk(world, b.floor, (ex, ey), (b.x, b.y))]


def route(world, start: Union[dict, str], goal: Union[str, dict]) -> Route:
    """Plan from ``start`` ({"floor", "x", "y"}; floor 0 = outdoors; or a place name) to ``goal``.

    ``goal`` is a place name or alias (room, 电梯, 走廊, an outdoor spot), an object name (the route
    ends beside the nearest one), {"object": name, "place": room} (that room's one),
    {"floor", "x", "y"} (floor defaults to the start's), a Command Place {"name": ...}, or
    {"leave": name} (outside that place's door, see ``leave_point``).
    Multi-floor places (电梯, 楼梯, 走廊) resolve on the start's floor.
    Raises PathError with a reason code.
    """
    a = _as_spot(world, start, None, "start")
    b = _as_spot(world, goal, a, "goal")
    segs: list[Segment] = []
    if a.floor != OUTDOOR and b.floor != OUTDOOR:
        segs = _indoor_legs(world, a, b)
        kind = "indoor"
    elif a.floor == OUTDOOR and b.floor == OUTDOOR:
        pts, _ = road_route(world.roads, a.node or (a.x, a.y), b.node or (b.x, b.y))
        segs = [Segment("road", OUTDOOR, pts)]
        kind = "outdoor"
    else:
        ex = _exit(world)
        door = _Spot(int(ex["floor"]), float(ex["x"]), float(ex["y"]), "exit")
        if a.floor != OUTDOOR:
            segs = _indoor_legs(world, a, door)
            pts, _ = road_route(world.roads, ex["node"], b.node or (b.x, b.y))
            segs.append(Segment("road", OUTDOOR, [(door.x, door.y)] + pts))
        else:
            pts, _ = road_route(world.roads, a.node or (a.x, a.y), ex["node"])
            segs = [Segment("road", OUTDOOR, pts + [(door.x, door.y)])]
            segs.extend(_indoor_legs(world, door, b))
        kind = "mixed"
    waypoints: list[list[float]] = []
    for s in segs:
        for x, y in s.waypoints:
            wp = [x, y, s.floor]
            if not waypoints or waypoints[-1] != wp:
                waypoints.append(wp)
        if s.kind == "elevator":
            waypoints.append([s.waypoints[-1][0], s.waypoints[-1][1], s.to_floor])
    return Route(segs, b.name, kind, waypoints)
