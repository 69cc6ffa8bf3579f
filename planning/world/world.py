"""The default world: indoor floors as occupancy grids, named places, objects, the outdoor road graph.

Everything is read from ``data/world.json`` (geometry) and ``data/places.json`` (the one place
lexicon); users edit those files, not code. Frame: metres, x east, y north, yaw 0 along +x,
counterclockwise positive. Floor grids: cell (row, col) covers
``x in origin_x + [col, col+1) * res``, ``y in origin_y + [row, row+1) * res``; row 0 is the
southernmost row. Floor number 0 means outdoors (the campus road graph, same x/y frame).
"""
from __future__ import annotations

import base64
import io
import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Optional

import numpy as np
from scipy import ndimage

from .places import DATA_DIR, PlaceEntry, load_places

OUTDOOR = 0
ENTRANCE = "门口"     # a place with a door has a place named <name>门口 just outside it
OUTSIDE_DOOR_M = 1.0  # how far outside its door a place's 门口 is (and "leave the room" ends)
ENTRANCE_HALF_M = 0.6  # half the side of the square that counts as being at a point place (a 门口, the start)
OUTWARD = {"south": (0.0, -1.0), "north": (0.0, 1.0), "west": (-1.0, 0.0), "east": (1.0, 0.0)}


class WorldError(ValueError):
    """The world data is inconsistent (unknown place name, bad rectangle, missing floor ...)."""


Rect = tuple[float, float, float, float]


@dataclass
class Floor:
    """One indoor floor: ``grid`` is a (rows, cols) uint8 occupancy array, 1 = blocked."""

    number: int
    grid: np.ndarray
    resolution_m: float
    origin_xy: tuple[float, float]
    walls: list[Rect] = field(default_factory=list)
    obstacles: list[Rect] = field(default_factory=list)
    clearance_m: float = 0.0
    _inflated: Optional[np.ndarray] = field(default=None, repr=False)

    @property
    def shape(self) -> tuple[int, int]:
        return self.grid.shape

    def to_cell(self, x: float, y: float) -> tuple[int, int]:
        """(row, col) of the cell containing map point (x, y); may lie outside the grid."""
        return (int(math.floor((y - self.origin_xy[1]) / self.resolution_m)),
                int(math.floor((x - self.origin_xy[0]) / self.resolution_m)))

    def to_xy(self, row: float, col: float) -> tuple[float, float]:
        """Map point (x, y) of the centre of cell (row, col) (fractional cells allowed)."""
        return (self.origin_xy[0] + (col + 0.5) * self.resolution_m,
                self.origin_xy[1] + (row + 0.5) * self.resolution_m)

    def in_bounds(self, row: int, col: int) -> bool:
        return 0 <= row < self.grid.shape[0] and 0 <= col < self.grid.shape[1]

    @property
    def inflated(self) -> np.ndarray:
        """The grid the robot plans on: obstacles grown by the robot's radius (bool, True = blocked)."""
        if self._inflated is None:
            r = int(math.ceil(self.clearance_m / self.resolution_m))
            blocked = self.grid.astype(bool)
            if r > 0:
                yy, xx = np.mgrid[-r:r + 1, -r:r + 1]
                disk = xx * xx + yy * yy <= r * r
                blocked = ndimage.binary_dilation(blocked, structure=disk)
            self._inflated = blocked
        return self._inflated

    def set_cells(self, cells, blocked: bool = True) -> None:
        """Change occupancy of (row, col) cells (e.g. from a map update); the inflated grid is recomputed."""
        arr = np.asarray(list(cells), dtype=np.int64).reshape(-1, 2)
        self.grid[arr[:, 0], arr[:, 1]] = 1 if blocked else 0
        self._inflated = None

    def rle(self) -> list[int]:
        """Run lengths of the row-major grid (row 0 first), starting with a run of free cells."""
        flat = self.grid.ravel().astype(np.int8)
        change = np.flatnonzero(np.diff(flat)) + 1
        bounds = np.concatenate(([0], change, [flat.size]))
        runs = np.diff(bounds).tolist()
        if flat[0] != 0:
            runs.insert(0, 0)
        return runs

    def png(self) -> bytes:
        """The grid as a PNG (north up: the last row is drawn at the top; black = blocked)."""
        from PIL import Image
        img = Image.fromarray(np.where(self.grid[::-1] > 0, 0, 255).astype(np.uint8), mode="L")
        buf = io.BytesIO()
        img.save(buf, format="PNG", optimize=True)
        return buf.getvalue()

    def to_json(self, png: bool = False) -> dict[str, Any]:
        d = {"floor": self.number, "resolution_m": self.resolution_m, "origin_xy": list(self.origin_xy),
             "rows": int(self.grid.shape[0]), "cols": int(self.grid.shape[1]),
             "encoding": "rle-row-major-free-first", "rle": self.rle(),
             "walls": [list(w) for w in self.walls], "obstacles": [list(o) for o in self.obstacles]}
        if png:
            d["png_base64"] = base64.b64encode(self.png()).decode("ascii")
        return d


@dataclass
class Location:
    """Where a place is on one floor (or outdoors, floor 0): its goal point and its area."""

    floor: int
    x: float
    y: float
    rect: Optional[Rect] = None
    node: Optional[str] = None
    cell: Optional[tuple[int, int]] = None          # (row, col) of (x, y) on the floor grid
    doors: list[tuple[float, float, str]] = field(default_factory=list)  # door centres (x, y, side)

    def to_json(self) -> dict[str, Any]:
        return {"floor": self.floor, "x": self.x, "y": self.y,
                "rect": list(self.rect) if self.rect else None, "node": self.node,
                "cell": list(self.cell) if self.cell else None,
                "doors": [[x, y, side] for x, y, side in self.doors]}


@dataclass
class WorldPlace:
    """A lexicon place with its locations on the map (several for 电梯, 楼梯, 走廊; none for 室内)."""

    entry: PlaceEntry
    locations: list[Location] = field(default_factory=list)

    @property
    def name(self) -> str:
        return self.entry.name

    @property
    def kind(self) -> str:
        return self.entry.kind

    @property
    def floor(self) -> Optional[int]:
        return self.locations[0].floor if self.locations else None

    @property
    def x(self) -> Optional[float]:
        return self.locations[0].x if self.locations else None

    @property
    def y(self) -> Optional[float]:
        return self.locations[0].y if self.locations else None

    @property
    def node(self) -> Optional[str]:
        return self.locations[0].node if self.locations else None

    @property
    def cell(self) -> Optional[tuple[int, int]]:
        return self.locations[0].cell if self.locations else None

    def location_on(self, floor: int) -> Optional[Location]:
        for loc in self.locations:
            if loc.floor == floor:
                return loc
        return None

    def to_json(self) -> dict[str, Any]:
        e = self.entry
        return {"name": e.name, "kind": e.kind, "aliases": list(e.aliases), "in": list(e.in_),
                "category": e.category, "floor": self.floor, "x": self.x, "y": self.y,
                "locations": [loc.to_json() for loc in self.locations]}


@dataclass
class RoadGraph:
    """The outdoor campus: nodes {id: (x, y)} in metres, undirected edges with lengths, spots by place."""

    nodes: dict[str, tuple[float, float]]
    edges: list[tuple[str, str, float]]
    spots: dict[str, str]

    def neighbours(self) -> dict[str, list[tuple[str, float]]]:
        adj: dict[str, list[tuple[str, float]]] = {n: [] for n in self.nodes}
        for a, b, w in self.edges:
            adj[a].append((b, w))
            adj[b].append((a, w))
        return adj

    def to_json(self) -> dict[str, Any]:
        return {"nodes": [{"id": k, "x": x, "y": y} for k, (x, y) in self.nodes.items()],
                "edges": [[a, b, w] for a, b, w in self.edges], "spots": dict(self.spots)}


@dataclass
class World:
    """The whole default world; ``load_world()`` builds it from the data files."""

    floors: dict[int, Floor]
    places: dict[str, WorldPlace]
    objects: list[dict[str, Any]]
    roads: RoadGraph
    start: dict[str, float]
    elevator: dict[str, Any]
    exits: list[dict[str, Any]]
    building: str
    robot_radius_m: float
    planners: dict[Any, Any] = field(default_factory=dict, repr=False)

    def __post_init__(self) -> None:
        # names and aliases, case folded (room codes: A506 = a506); a name wins over another's alias
        self._index: dict[str, WorldPlace] = {}
        for wp in self.places.values():
            for alias in wp.entry.aliases:
                self._index.setdefault(alias.lower(), wp)
        for wp in self.places.values():
            self._index[wp.name.lower()] = wp

    def place(self, name: str) -> Optional[WorldPlace]:
        """The place whose name or alias is ``name`` (room codes case-insensitive), or None."""
        return self._index.get(name.strip().lower())

    def objects_named(self, name: str) -> list[dict[str, Any]]:
        """Objects whose name is ``name`` (e.g. every 电线 in the building)."""
        return [o for o in self.objects if o["name"] == name.strip()]

    def set_cells(self, floor: int, cells, blocked: bool = True) -> int:
        """Change occupancy on a floor (e.g. a map update from SLAM); returns how many planning cells changed.

        A cached planner of that floor (anything with ``update(cells, blocked)``, such as HPA*) is
        repaired locally with the cells whose inflated occupancy changed.
        """
        if floor not in self.floors:
            raise WorldError(f"there is no floor {floor}")
        f = self.floors[floor]
        before = f.inflated.copy()
        f.set_cells(cells, blocked)
        after = f.inflated
        now_blocked = np.argwhere(after & ~before)
        now_free = np.argwhere(~after & before)
        planner = self.planners.get(floor)
        if planner is not None:
            if len(now_blocked):
                planner.update(now_blocked.tolist(), True)
            if len(now_free):
                planner.update(now_free.tolist(), False)
        return int(len(now_blocked) + len(now_free))

    def to_json(self, png: bool = False) -> dict[str, Any]:
        """JSON for the console and the API: grids run-length encoded (optionally PNG), places, roads."""
        return {"frame": {"units": "m", "x": "east", "y": "north", "yaw": "deg, 0 = +x, ccw positive",
                          "row0": "south", "outdoor_floor": OUTDOOR},
                "building": self.building, "start": dict(self.start),
                "floors": [f.to_json(png=png) for _, f in sorted(self.floors.items())],
                "places": [p.to_json() for p in self.places.values()],
                "objects": [dict(o) for o in self.objects], "roads": self.roads.to_json(),
                "elevator": dict(self.elevator), "exits": [dict(e) for e in self.exits],
                "robot_radius_m": self.robot_radius_m}


# --- building the world from data -------------------------------------------------------------
_SIDES = ("south", "north", "west", "east")


def _wall_rects(rect: Rect, doors: list[dict], t: float) -> list[Rect]:
    """Wall rectangles of a room's four sides (thickness ``t``, centred on the outline), minus doors."""
    x0, y0, x1, y1 = rect
    h = t / 2
    sides = {"south": (y0, x0 - h, x1 + h, True), "north": (y1, x0 - h, x1 + h, True),
             "west": (x0, y0 - h, y1 + h, False), "east": (x1, y0 - h, y1 + h, False)}
    out: list[Rect] = []
    for side, (at, lo, hi, horizontal) in sides.items():
        gaps = sorted((d["at"] - d["width"] / 2, d["at"] + d["width"] / 2) for d in doors if d["side"] == side)
        pos = lo
        for g0, g1 in gaps:
            if g0 > pos:
                out.append((pos, at - h, g0, at + h) if horizontal else (at - h, pos, at + h, g0))
            pos = max(pos, g1)
        if pos < hi:
            out.append((pos, at - h, hi, at + h) if horizontal else (at - h, pos, at + h, hi))
    return out


def _fill(grid: np.ndarray, rect: Rect, origin: tuple[float, float], res: float, value: int = 1) -> None:
    """Set the cells whose centres lie inside ``rect`` (x0, y0, x1, y1)."""
    x0, y0, x1, y1 = rect
    c0 = max(int(math.ceil((x0 - origin[0]) / res - 0.5)), 0)
    c1 = min(int(math.floor((x1 - origin[0]) / res - 0.5)), grid.shape[1] - 1)
    r0 = max(int(math.ceil((y0 - origin[1]) / res - 0.5)), 0)
    r1 = min(int(math.floor((y1 - origin[1]) / res - 0.5)), grid.shape[0] - 1)
    if r1 >= r0 and c1 >= c0:
        grid[r0:r1 + 1, c0:c1 + 1] = value


def outside_door(door: tuple[float, float, str], m: float = OUTSIDE_DOOR_M) -> tuple[float, float]:
    """The point ``m`` outside a door (its centre and the side of the room it is in)."""
    x, y, side = door
    dx, dy = OUTWARD[side]
    return (x + dx * m, y + dy * m)


def _entrances(places: dict[str, WorldPlace], floors: dict[int, Floor]) -> dict[str, WorldPlace]:
    """The 门口 of each place with a door (a306门口, 会议室门口 as its alias, 电梯门口 on each
    floor): a place OUTSIDE_DOOR_M outside its first door on each floor, where the robot
    counts as there within a square of 2 * ENTRANCE_HALF_M. A lexicon place of that name wins."""
    out: dict[str, WorldPlace] = {}
    for wp in places.values():
        name = wp.name + ENTRANCE
        locs = []
        for loc in wp.locations:
            if not loc.doors or loc.floor not in floors:
                continue
            x, y = outside_door(loc.doors[0])
            f = floors[loc.floor]
            h = ENTRANCE_HALF_M
            cell = _cell(f.origin_xy, f.resolution_m, (x, y))
            locs.append(Location(loc.floor, x, y, (x - h, y - h, x + h, y + h), None, cell))
        if locs and name not in places:
            e = wp.entry
            entry = PlaceEntry(name=name, kind=e.kind, aliases=tuple(a + ENTRANCE for a in e.aliases), in_=e.in_,
                               floor=e.floor, category="entrance")
            out[name] = WorldPlace(entry, locs)
    return out


END_INSET_M = 1.0      # how far in from the end of a corridor its 东头/西头 … is
MIDDLE_WORD = "中间"    # 走廊中间: the middle of its centre line
MIDDLE_SAID = ("半程",)  # ... as the language stage says it (走到走廊中间: 中间 is a locative there)
_ENDS = {"x": (("西头", -1), ("东头", 1)), "y": (("南头", -1), ("北头", 1))}


def _corridor_ends(places: dict[str, WorldPlace], floors: dict[int, Floor]) -> dict[str, WorldPlace]:
    """The two ends of each corridor along its length (走廊东头 and 走廊西头, 过道东头 by its
    alias …; 北头/南头 for one that runs north-south), END_INSET_M in from each end on its centre
    line, and its middle (走廊中间), on every floor it is on. A lexicon place of that name wins."""
    out: dict[str, WorldPlace] = {}
    for wp in places.values():
        if wp.entry.category != "corridor":
            continue
        ends: dict[str, list[Location]] = {}
        for loc in wp.locations:
            if loc.rect is None or loc.floor not in floors:
                continue
            x0, y0, x1, y1 = loc.rect
            axis = "x" if x1 - x0 >= y1 - y0 else "y"
            if max(x1 - x0, y1 - y0) < 3 * min(x1 - x0, y1 - y0):
                continue        # not long enough to have ends
            f = floors[loc.floor]
            h = ENTRANCE_HALF_M
            x, y = (x0 + x1) / 2, (y0 + y1) / 2
            ends.setdefault(MIDDLE_WORD, []).append(Location(loc.floor, x, y, (x - h, y - h, x + h, y + h), None,
                                                             _cell(f.origin_xy, f.resolution_m, (x, y))))
            for word, sign in _ENDS[axis]:
                if axis == "x":
                    x, y = (x0 + END_INSET_M if sign < 0 else x1 - END_INSET_M), (y0 + y1) / 2
                else:
                    x, y = (x0 + x1) / 2, (y0 + END_INSET_M if sign < 0 else y1 - END_INSET_M)
                h = ENTRANCE_HALF_M
                ends.setdefault(word, []).append(Location(loc.floor, x, y, (x - h, y - h, x + h, y + h), None,
                                                          _cell(f.origin_xy, f.resolution_m, (x, y))))
        for word, locs in ends.items():
            name = wp.name + word
            if name not in places:
                e = wp.entry
                aliases = tuple(a + w for a in (wp.name, *e.aliases) for w in MIDDLE_SAID) if word == MIDDLE_WORD else ()
                entry = PlaceEntry(name=name, kind=e.kind, aliases=tuple(a + word for a in e.aliases) + aliases,
                                   in_=e.in_, floor=e.floor, category="end")
                out[name] = WorldPlace(entry, locs)
    return out


_DIGITS = "零一二三四五六七八九"


def chinese_number(n: int) -> str:
    """1..99 as spoken (五, 十二, 二十); other numbers as digits."""
    if not 0 < n < 100:
        return str(n)
    tens, ones = divmod(n, 10)
    return ((_DIGITS[tens] if tens > 1 else "") + "十" if tens else "") + (_DIGITS[ones] if ones else "")


def _floor_places(places: dict[str, WorldPlace], floors: dict[int, Floor]) -> dict[str, WorldPlace]:
    """A place per floor the elevator serves, ``<n>楼`` (aliases 五楼, 五层, 第五层, 5层 …): the
    robot is there anywhere on that floor, and going there ends outside the elevator's door,
    where it comes out. A lexicon place of that name wins."""
    out: dict[str, WorldPlace] = {}
    lift = places.get("电梯" + ENTRANCE)
    for n, f in floors.items():
        loc = lift.location_on(n) if lift is not None else None
        name = f"{n}楼"
        if loc is None or name in places:
            continue
        h, w = f.shape
        ox, oy = f.origin_xy
        rect = (ox, oy, ox + w * f.resolution_m, oy + h * f.resolution_m)
        spelled = (f"{pre}{num}{suf}" for pre in ("", "第") for num in (str(n), chinese_number(n))
                   for suf in ("楼", "层"))
        aliases = tuple(a for a in dict.fromkeys(spelled) if a != name)
        entry = PlaceEntry(name=name, kind="indoor", aliases=aliases, floor=n, category="floor")
        out[name] = WorldPlace(entry, [Location(n, loc.x, loc.y, rect, None, loc.cell)])
    return out


def _door_centre(rect: Rect, door: dict) -> tuple[float, float, str]:
    x0, y0, x1, y1 = rect
    at = float(door["at"])
    side = door["side"]
    x, y = {"south": (at, y0), "north": (at, y1), "west": (x0, at), "east": (x1, at)}[side]
    return (x, y, side)


def _cell(origin: tuple[float, float], res: float, pt) -> tuple[int, int]:
    return (int(math.floor((float(pt[1]) - origin[1]) / res)), int(math.floor((float(pt[0]) - origin[0]) / res)))


def _rect(v, what: str) -> Rect:
    if not (isinstance(v, (list, tuple)) and len(v) == 4):
        raise WorldError(f"{what}: a rectangle is [x0, y0, x1, y1], got {v!r}")
    x0, y0, x1, y1 = (float(a) for a in v)
    if x1 <= x0 or y1 <= y0:
        raise WorldError(f"{what}: empty rectangle {v!r}")
    return (x0, y0, x1, y1)


def _entry(lexicon: dict[str, PlaceEntry], name: str, what: str) -> PlaceEntry:
    e = lexicon.get(name)
    if e is None:
        raise WorldError(f"{what}: place {name!r} is not in the place lexicon (places.json)")
    return e


def load_world(path: Optional[str | Path] = None, places_path: Optional[str | Path] = None) -> World:
    """Build the world from ``data/world.json`` (or ``path``) and the place lexicon.

    Raises WorldError when the data is inconsistent.
    """
    p = Path(path) if path else DATA_DIR / "world.json"
    try:
        raw = json.loads(p.read_text(encoding="utf-8"))
    except (OSError, json.JSONDecodeError) as exc:
        raise WorldError(f"{p}: cannot read world data: {exc}") from exc
    lexicon = {e.name: e for e in load_places(str(places_path) if places_path else None)}
    res = float(raw.get("resolution_m", 0.05))
    t = float(raw.get("wall_thickness_m", 0.2))
    radius = float(raw.get("robot", {}).get("radius_m", 0.3))
    located: dict[str, list[Location]] = {}
    floors: dict[int, Floor] = {}
    for fd in raw["floors"]:
        n = int(fd["floor"])
        origin = (float(fd["origin_xy"][0]), float(fd["origin_xy"][1]))
        wm, hm = (float(v) for v in fd["size_m"])
        grid = np.zeros((int(round(hm / res)), int(round(wm / res))), dtype=np.uint8)
        rooms = fd.get("rooms", [])
        walls: list[Rect] = []
        if rooms:
            # everything outside the building outline (the first room) is not floor
            outline = _rect(rooms[0]["rect"], f"floor {n} outline")
            grid[:] = 1
            _fill(grid, outline, origin, res, 0)
        for k, room in enumerate(rooms):
            what = f"floor {n} room {room.get('place') or k}"
            rect = _rect(room["rect"], what)
            for d in room.get("doors", []):
                if d.get("side") not in _SIDES:
                    raise WorldError(f"{what}: door side must be one of {_SIDES}, got {d.get('side')!r}")
            walls.extend(_wall_rects(rect, room.get("doors", []), t))
            if room.get("place"):
                _entry(lexicon, room["place"], what)
                pt = room.get("point") or [(rect[0] + rect[2]) / 2, (rect[1] + rect[3]) / 2]
                doors = [_door_centre(rect, d) for d in room.get("doors", [])]
                located.setdefault(room["place"], []).append(
                    Location(n, float(pt[0]), float(pt[1]), rect, None, _cell(origin, res, pt), doors))
        for area in fd.get("areas", []):
            what = f"floor {n} area {area.get('place')}"
            rect = _rect(area["rect"], what)
            _entry(lexicon, area["place"], what)
            pt = area.get("point") or [(rect[0] + rect[2]) / 2, (rect[1] + rect[3]) / 2]
            located.setdefault(area["place"], []).append(
                Location(n, float(pt[0]), float(pt[1]), rect, None, _cell(origin, res, pt)))
        walls.extend(_rect(w, f"floor {n} wall") for w in fd.get("walls", []))
        for w in walls:
            _fill(grid, w, origin, res)
        floors[n] = Floor(n, grid, res, origin, walls, [], radius)
    objects = []
    aliases = raw.get("thing_aliases", {})      # 炸弹 for 爆炸物, 导线 for 电线: other words for a thing
    for o in raw.get("objects", []):
        f = int(o["floor"])
        if f not in floors:
            raise WorldError(f"object {o['name']}: no floor {f}")
        if o.get("place"):
            _entry(lexicon, o["place"], f"object {o['name']}")
        size = [float(s) for s in o.get("size", [0.1, 0.1, 0.1])]
        obj = {"name": o["name"], "place": o.get("place"), "floor": f, "x": float(o["x"]), "y": float(o["y"]),
               "z": float(o.get("z", 0.0)), "size": size, "obstacle": bool(o.get("obstacle", False)),
               "look_only": bool(o.get("look_only", False)), "aliases": [str(a) for a in aliases.get(o["name"], [])]}
        if obj["obstacle"]:
            r = (obj["x"] - size[0] / 2, obj["y"] - size[1] / 2, obj["x"] + size[0] / 2, obj["y"] + size[1] / 2)
            floors[f].obstacles.append(r)
            _fill(floors[f].grid, r, floors[f].origin_xy, res)
        objects.append(obj)
    od = raw.get("outdoor", {"nodes": [], "edges": [], "spots": []})
    nodes = {nd["id"]: (float(nd["x"]), float(nd["y"])) for nd in od["nodes"]}
    edges = []
    for a, b, *w in od["edges"]:
        if a not in nodes or b not in nodes:
            raise WorldError(f"road edge {a}-{b}: unknown node")
        length = float(w[0]) if w else math.dist(nodes[a], nodes[b])
        edges.append((a, b, length))
    spots = {}
    for s in od.get("spots", []):
        _entry(lexicon, s["place"], "outdoor spot")
        if s["node"] not in nodes:
            raise WorldError(f"spot {s['place']}: unknown node {s['node']!r}")
        spots[s["place"]] = s["node"]
        x, y = nodes[s["node"]]
        located.setdefault(s["place"], []).append(Location(OUTDOOR, x, y, None, s["node"]))
    elevator = dict(raw.get("elevator", {}))
    if elevator:
        for f in elevator.get("floors", []):
            if f not in floors:
                raise WorldError(f"elevator serves floor {f}, which has no grid")
    exits = [dict(e) for e in raw.get("exits", [])]
    for e in exits:
        if e["node"] not in nodes or int(e["floor"]) not in floors:
            raise WorldError(f"exit {e}: unknown node or floor")
    places = {name: WorldPlace(entry, located.get(name, [])) for name, entry in lexicon.items()}
    places.update(_entrances(places, floors))
    places.update(_floor_places(places, floors))
    places.update(_corridor_ends(places, floors))
    start = {k: float(v) for k, v in raw["start"].items() if k != "place"}
    start["floor"] = int(start["floor"])
    start_place = raw["start"].get("place")   # the lexicon place where the robot starts (起点, 出发点 …)
    if start_place:
        _entry(lexicon, start_place, "start")
        f = floors.get(start["floor"])
        if f is None and start["floor"] != OUTDOOR:
            raise WorldError(f"start: no floor {start['floor']}")
        x, y, h = start["x"], start["y"], ENTRANCE_HALF_M
        cell = _cell(f.origin_xy, f.resolution_m, (x, y)) if f is not None else None
        places[start_place].locations.append(Location(start["floor"], x, y, (x - h, y - h, x + h, y + h), None, cell))
    return World(floors, places, objects, RoadGraph(nodes, edges, spots), start, elevator, exits,
                 raw.get("building", ""), radius)
