"""What robots found in the way that the map does not show (models.Blockage), on the map planning reads.

A route that a robot could not finish because something blocked it comes back with the points
its range finder saw (robotsim.executor, the result's ``blocked``). They are stored, and every
plan made in this process first puts them on the world's floors (``planning``): the cells
around each point are blocked, so the grown grid keeps routes a robot's radius off them and the
floor's HPA* planner is repaired where they changed it. A cleared blockage frees its cells again
(those the map itself has blocked stay blocked). Each host process keeps the world in step with
the table, so a blockage one worker stored is on every worker's map at its next plan.

The operator clears them: one at a time in the console or the API, or by saying the way is
clear (路通了 near the robot, a302门口的路通了 at a place, 清除所有障碍记录: ``near_robot``,
``at_place``, ``clear``; hexweb.dispatch.answer_cleared).
"""
from __future__ import annotations

import logging
import math
import re
import threading
from contextlib import contextmanager

from django.db import DatabaseError
from django.db.models import Count, Max

from .models import Blockage

log = logging.getLogger(__name__)

MAX_POINTS = 400            # points taken from one report
MARK_CELLS = 1              # a point blocks its cell and this many cells around it


class _ReadWriteLock:
    """Many plans at once (readers); a map change waits for them and holds them off (writer)."""

    def __init__(self):
        self._cond = threading.Condition()
        self._readers = 0
        self._writing = False

    @contextmanager
    def reading(self):
        with self._cond:
            while self._writing:
                self._cond.wait()
            self._readers += 1
        try:
            yield
        finally:
            with self._cond:
                self._readers -= 1
                self._cond.notify_all()

    @contextmanager
    def writing(self):
        with self._cond:
            while self._writing or self._readers:
                self._cond.wait()
            self._writing = True
        try:
            yield
        finally:
            with self._cond:
                self._writing = False
                self._cond.notify_all()


_lock = _ReadWriteLock()
_seen: tuple | None = None                      # the table's state last put on the map
_marked: dict[int, set[tuple[int, int]]] = {}   # floor -> cells this process blocked (free on the map)


def clean_points(blocked) -> tuple[int, list[list[float]]] | None:
    """(floor, points) of a report's ``blocked`` {floor, points: [[x, y], ...]}, the numbers that
    are finite kept (at most MAX_POINTS); None when it holds none."""
    if not isinstance(blocked, dict) or isinstance(blocked.get("floor"), bool) \
            or not isinstance(blocked.get("floor"), int) or not isinstance(blocked.get("points"), list):
        return None
    points = []
    for p in blocked["points"][:MAX_POINTS]:
        if isinstance(p, (list, tuple)) and len(p) == 2 and all(
                isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) and abs(v) < 1e4
                for v in p):
            points.append([round(float(p[0]), 3), round(float(p[1]), 3)])
    return (blocked["floor"], points) if points else None


def _cells(floor, points) -> set[tuple[int, int]]:
    out = set()
    for x, y in points:
        r, c = floor.to_cell(x, y)
        for dr in range(-MARK_CELLS, MARK_CELLS + 1):
            for dc in range(-MARK_CELLS, MARK_CELLS + 1):
                if floor.in_bounds(r + dr, c + dc):
                    out.add((r + dr, c + dc))
    return out


def _sync(world) -> None:
    """Put the blockages not cleared on ``world``'s floors and take the cleared ones off."""
    global _seen
    state = tuple(Blockage.objects.aggregate(n=Count("id"), last=Max("id"), cleared=Max("cleared")).values())
    if state == _seen:
        return
    wanted: dict[int, set[tuple[int, int]]] = {}
    for b in Blockage.objects.filter(cleared__isnull=True).only("floor", "points"):
        floor = world.floors.get(b.floor)
        if floor is not None:
            wanted.setdefault(b.floor, set()).update(_cells(floor, b.points))
    with _lock.writing():
        changed = False
        for n in set(wanted) | set(_marked):
            floor = world.floors[n]
            had = _marked.get(n, set())
            # only cells the map has free are this module's to block, and to free again
            add = {c for c in wanted.get(n, set()) - had if not floor.grid[c]}
            drop = had - wanted.get(n, set())
            if add:
                world.set_cells(n, sorted(add), True)
            if drop:
                world.set_cells(n, sorted(drop), False)
            _marked[n] = (had - drop) | add
            changed = changed or bool(add or drop)
        if changed:
            from planning.tasks.worldview import view_of

            view_of(world).forget_routes()
        _seen = state


@contextmanager
def planning():
    """Plan inside this: the map has every blockage on it, and no change comes in meanwhile."""
    from planning.tasks.worldview import default_world

    try:
        _sync(default_world())
    except DatabaseError as exc:      # no table yet (a database not migrated): the map as shipped
        log.warning("blockages not read: %s", exc)
    with _lock.reading():
        yield


def record(robot_id: str, interaction_id: int | None, blocked) -> Blockage | None:
    """Store what a robot's blocked route saw (its result's ``blocked``); None when it saw nothing."""
    cleaned = clean_points(blocked)
    if cleaned is None:
        return None
    floor, points = cleaned
    from planning.tasks.worldview import default_world

    f = default_world().floors.get(floor)
    if f is not None:       # what the map has already (its walls, its furniture) is no news
        with _lock.reading():
            points = [p for p in points if not _on_the_map(f, floor, p)]
    if not points:
        return None
    return Blockage.objects.create(floor=floor, points=points, robot_id=robot_id, interaction_id=interaction_id)


def _on_the_map(f, n: int, point) -> bool:
    """Whether a sensed point is on (or a cell off) something the shipped map has blocked."""
    r, c = f.to_cell(*point)
    mine = _marked.get(n, set())
    return any(f.in_bounds(r + dr, c + dc) and f.grid[r + dr, c + dc] and (r + dr, c + dc) not in mine
               for dr in (-1, 0, 1) for dc in (-1, 0, 1))


NEAR_M = 3.0        # 路通了: the blockages with a point this close to the robot
AT_PLACE_M = 1.5    # a302门口的路通了: those with a point this close to the place's area
_FLOOR_SAID = re.compile(r"^(\d{1,2}|[一二两三四五六七八九十]{1,3})(?:楼|层)(?:的)?")


def clear(rows) -> list[Blockage]:
    """Mark ``rows`` cleared (those not cleared yet); the rows, as they are now."""
    from django.utils import timezone

    now = timezone.now()
    out = []
    for b in rows:
        if b.cleared is None:
            b.cleared = now
            b.save(update_fields=["cleared"])
        out.append(b)
    return out


def centre(b: Blockage) -> tuple[float, float]:
    xs, ys = zip(*b.points)
    return sum(xs) / len(xs), sum(ys) / len(ys)


def _gap(p, loc) -> float:
    """How far point ``p`` is from a place's location (its area, else its point)."""
    if loc.rect:
        x0, y0, x1, y1 = loc.rect
        return math.hypot(max(x0 - p[0], 0.0, p[0] - x1), max(y0 - p[1], 0.0, p[1] - y1))
    return math.hypot(p[0] - loc.x, p[1] - loc.y)


def near_robot(rows, floor: int, x: float, y: float, radius: float = NEAR_M) -> list[Blockage]:
    """The blockages of ``rows`` on ``floor`` with a point within ``radius`` of (x, y)."""
    return [b for b in rows if b.floor == floor and min(math.hypot(px - x, py - y) for px, py in b.points) <= radius]


def at_place(rows, said: str, robot_floor: int | None) -> tuple[list[Blockage], str | None]:
    """The blockages of ``rows`` at the place ``said`` (3楼走廊, a302门口), and None; or [] and
    why the place is not known. A place on several floors (走廊) is taken on the floor said, else
    on the robot's floor when it has one there, else on each."""
    from interaction.language.numbers import cn_int
    from planning.tasks.worldview import default_world

    floor = None
    m = _FLOOR_SAID.match(said)
    if m:
        floor = int(m.group(1)) if m.group(1).isdigit() else cn_int(m.group(1))
        said = said[m.end():] or said
    place = default_world().place(said)
    if place is None or not place.locations:
        return [], f"不知道「{said}」在地图上的哪里"
    locs = place.locations
    if floor is not None:
        locs = [loc for loc in locs if loc.floor == floor]
        if not locs:
            return [], f"{floor}楼没有{said}"
    elif robot_floor is not None and any(loc.floor == robot_floor for loc in locs):
        locs = [loc for loc in locs if loc.floor == robot_floor]
    return [b for b in rows if any(loc.floor == b.floor and min(_gap(p, loc) for p in b.points) <= AT_PLACE_M
                                   for loc in locs)], None
