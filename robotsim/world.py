"""The world in the MuJoCo scene, built from the same map data the planners use (``planning.world``).

``load_world(name)`` gives a :class:`~robotsim.model.WorldScene`:

- ``"flat"``: a flat floor with a few objects (tests and benchmarks);
- ``"floor3"``, ``"floor5"``, ``"floor1"`` (or ``"indoor"``, the start floor): that floor's
  occupancy grid merged into wall boxes, its objects as small bodies (obstacles collide), the robot
  at the world's start (or the elevator on another floor);
- ``"outdoor"``: the campus ground with a landmark post at every named spot.

``None`` is the default world: the indoor start floor when ``planning.world`` is importable,
otherwise the flat floor. Object colours and categories (危险品 covers 易燃物 …) are data in
``data/objects.json``.
"""
from __future__ import annotations

import json
import logging
from functools import lru_cache
from pathlib import Path
from typing import Optional, Union

import numpy as np

from .model import SceneObject, Wall, WorldScene, default_world

log = logging.getLogger(__name__)

DATA = Path(__file__).resolve().parent / "data" / "objects.json"
WALL_HEIGHT_M = 1.0


@lru_cache(maxsize=1)
def _object_data() -> dict:
    return json.loads(DATA.read_text(encoding="utf-8"))


def categories_of(name: str) -> tuple[str, ...]:
    """The broader names an object answers to (e.g. 易燃物 → 危险品)."""
    return tuple(cat for cat, members in _object_data()["categories"].items() if name in members)


def colour_of(name: str) -> tuple[float, float, float, float]:
    data = _object_data()
    return tuple(data["colors"].get(name, data["default"]))


def grid_boxes(grid: np.ndarray) -> list[tuple[int, int, int, int]]:
    """Cover the occupied cells of ``grid`` with few axis-aligned boxes (r0, c0, r1, c1), inclusive.

    Greedy: each row's runs of occupied cells are extended downwards while the next rows hold
    the same run, so walls become a handful of long boxes.
    """
    occ = grid.astype(bool).copy()
    rows, cols = occ.shape
    boxes = []
    for r in range(rows):
        c = 0
        row = occ[r]
        while c < cols:
            if not row[c]:
                c += 1
                continue
            c1 = c
            while c1 + 1 < cols and row[c1 + 1]:
                c1 += 1
            r1 = r
            while r1 + 1 < rows and occ[r1 + 1, c:c1 + 1].all() and \
                    (c == 0 or not occ[r1 + 1, c - 1]) and (c1 + 1 >= cols or not occ[r1 + 1, c1 + 1]):
                r1 += 1
            occ[r:r1 + 1, c:c1 + 1] = False
            boxes.append((r, c, r1, c1))
            c = c1 + 1
    return boxes


@lru_cache(maxsize=1)
def _planning_world():
    try:
        from planning.world import load_world as load_map
    except ImportError as e:
        log.info("planning.world is not importable (%s); using the flat world", e)
        return None
    return load_map()


def floor_scene(world_map, number: int) -> WorldScene:
    """The scene of indoor floor ``number`` of ``world_map`` (a ``planning.world.World``)."""
    floor = world_map.floors[number]
    grid = floor.grid.copy()
    res = floor.resolution_m
    ox, oy = floor.origin_xy
    # Obstacle objects are bodies of their own; keep them out of the wall boxes.
    for (x0, y0, x1, y1) in floor.obstacles:
        r0, c0 = floor.to_cell(x0 + res / 2, y0 + res / 2)
        r1, c1 = floor.to_cell(x1 - res / 2, y1 - res / 2)
        grid[max(r0, 0):r1 + 1, max(c0, 0):c1 + 1] = 0
    for (x0, y0, x1, y1) in floor.walls:
        r0, c0 = floor.to_cell(x0 + 1e-6, y0 + 1e-6)
        r1, c1 = floor.to_cell(x1 - 1e-6, y1 - 1e-6)
        grid[max(r0, 0):r1 + 1, max(c0, 0):c1 + 1] = 1
    walls = []
    for r0, c0, r1, c1 in grid_boxes(grid):
        x0, y0 = ox + c0 * res, oy + r0 * res
        x1, y1 = ox + (c1 + 1) * res, oy + (r1 + 1) * res
        walls.append(Wall((x0 + x1) / 2, (y0 + y1) / 2, (x1 - x0) / 2, (y1 - y0) / 2, WALL_HEIGHT_M))
    objects = []
    for o in world_map.objects:
        if o["floor"] != number:
            continue
        sx, sy, sz = o["size"]
        objects.append(SceneObject(o["name"], o["x"], o["y"], sx / 2, sy / 2, sz / 2, colour_of(o["name"]),
                                   categories=categories_of(o["name"]) + tuple(o.get("aliases", ())), z=o.get("z", 0.0),
                                   obstacle=bool(o.get("obstacle")), look_only=bool(o.get("look_only"))))
    start = world_map.start
    if start["floor"] == number:
        pose = (start["x"], start["y"], start.get("yaw", 0.0))
    else:
        # Arriving by the elevator: inside the car, facing its door (south).
        lift = world_map.elevator
        pose = (lift["x"], lift["y"], -90.0)
    half = max(floor.grid.shape) * res / 2 + 2.0
    return WorldScene(name=f"floor{number}", floor_half_size=half, walls=walls, objects=objects, start=pose,
                      floor=number, centre=(ox + floor.grid.shape[1] * res / 2, oy + floor.grid.shape[0] * res / 2))


def outdoor_scene(world_map) -> WorldScene:
    """The campus: open ground with a landmark post at each named spot of the road graph."""
    posts = []
    for place, node in world_map.roads.spots.items():
        x, y = world_map.roads.nodes[node]
        posts.append(SceneObject(place, x, y, 0.3, 0.3, 1.5, tuple(_object_data()["landmark"]),
                                 categories=("landmark",), obstacle=True))
    main = world_map.exits[0] if world_map.exits else {"node": next(iter(world_map.roads.nodes))}
    x, y = world_map.roads.nodes[main["node"]]
    xs = [p[0] for p in world_map.roads.nodes.values()]
    ys = [p[1] for p in world_map.roads.nodes.values()]
    half = max(max(xs) - min(xs), max(ys) - min(ys)) / 2 + 20.0
    return WorldScene(name="outdoor", floor_half_size=half, objects=posts, start=(x, y - 1.0, -90.0), floor=0,
                      centre=((max(xs) + min(xs)) / 2, (max(ys) + min(ys)) / 2))


def scene_exists(floor: int) -> bool:
    """True when the map data has indoor floor ``floor`` (0: the outdoor campus)."""
    world_map = _planning_world()
    return world_map is not None and (floor == 0 or floor in world_map.floors)


def load_world(world: Optional[Union[str, WorldScene]] = None) -> WorldScene:
    """The scene for ``world`` (see the module docstring); raises ValueError for an unknown name."""
    if isinstance(world, WorldScene):
        return world
    if world == "flat":
        return default_world()
    world_map = _planning_world()
    if world is None:
        if world_map is None:
            return default_world()
        return floor_scene(world_map, int(world_map.start["floor"]))
    if world_map is None:
        raise ValueError(f"world {world!r} needs planning.world, which is not importable")
    if world == "indoor":
        return floor_scene(world_map, int(world_map.start["floor"]))
    if world == "outdoor":
        return outdoor_scene(world_map)
    if isinstance(world, str) and world.startswith("floor") and world[5:].isdigit():
        n = int(world[5:])
        if n not in world_map.floors:
            raise ValueError(f"there is no floor {n}; floors: {sorted(world_map.floors)}")
        return floor_scene(world_map, n)
    raise ValueError(f"unknown world {world!r}; use flat, indoor, floorN or outdoor")
