"""What the planner reads from the world (planning.world) and how it asks for routes (planning.paths).

Both are imported lazily: a Command that only walks and turns never loads the maps."""
from __future__ import annotations

import copy
import difflib
import math
import re
import weakref
from collections import OrderedDict
from dataclasses import dataclass
from functools import lru_cache
from typing import Any, Optional, Union

from .errors import PlanningError, zh_reason

Point = tuple[float, float, int]   # x, y (metres, map frame), floor (0 = outdoors)


@lru_cache(maxsize=1)
def default_world():
    """The shipped world, loaded once per process."""
    from planning.world import load_world

    return load_world()


@dataclass
class RouteView:
    waypoints: list[list[float]]
    length_m: float


MOVED_MATCH_M = 0.3    # a moved thing reported within this of where the world has it is that one
ROUTE_CACHE = 256      # routes kept per world (start to the mm, goal): re-planning from a pose repeats them


def view_of(world: Any) -> "WorldView":
    """The WorldView of a World object, made once per world and process (with what it derives:
    place lists, routes), so that only the first Command that needs the world pays for it."""
    # keyed by identity (World is an unhashable dataclass); the entry goes with its world
    hit = _VIEWS.get(id(world))
    if hit is not None and hit[0]() is world:
        return hit[1]
    wv = WorldView(world)
    try:
        ref = weakref.ref(world)
    except TypeError:          # a world that cannot be weakly referenced: a view of its own
        return wv
    _VIEWS[id(world)] = (ref, wv)
    weakref.finalize(world, _VIEWS.pop, id(world), None)
    return wv


class WorldView:
    """Places, objects and routes of one World object, in the terms the planner needs."""

    def __init__(self, world: Any):
        self.world = world
        self._located: Optional[list[str]] = None
        self._generic: Optional[list[str]] = None
        self._routes: OrderedDict[tuple, RouteView] = OrderedDict()
        self._objects: Optional[list[dict[str, Any]]] = None     # with_moves: things set down elsewhere

    # -- places --------------------------------------------------------------------------
    def canonical(self, name: str) -> str:
        """The lexicon name of a place word (aliases, room-code case folded); the word itself if unknown."""
        wp = self.world.place(name)
        if wp is not None:
            return wp.name
        from planning.world import find_place

        entry = find_place(name)
        return entry.name if entry is not None else name

    def location(self, name: str, floor: Optional[int]):
        """The location of a place, on ``floor`` when it has one there, else its first."""
        wp = self.world.place(name)
        if wp is None or not wp.locations:
            return None
        if floor is not None:
            loc = wp.location_on(floor)
            if loc is not None:
                return loc
        return wp.locations[0]

    def similar_places(self, name: str, n: int = 3, things: bool = False) -> tuple[str, list[str]]:
        """What the operator may have meant by a place word the world does not know: ``("floors",
        every floor)`` for a floor it has not (四楼); ``("similar", up to ``n`` words)`` for a room
        code (a401: the rooms a_01 of other floors) or a word close to a name or an alias (``difflib``;
        the word as written, 会议室 rather than a305); ``("rooms", ["a301–a310", …])`` for another
        room code: the rooms of its floor (a311), or of every floor (a999); ``("similar", [])`` when
        nothing is close.
        With ``things``, the world's objects are among the close words too (a word that named
        neither: 图书管 may be 图书馆)."""
        word = name.strip().lower()
        if re.fullmatch(r"第?[0-9一二三四五六七八九十两]+(?:楼|层)(?:楼层)?", word):
            return "floors", [wp.name for wp in sorted(
                (wp for wp in self.world.places.values() if wp.entry.category == "floor"),
                key=lambda wp: wp.entry.floor or 0)]
        rooms = sorted(wp.name for wp in self.world.places.values() if wp.entry.category == "room")
        code = re.fullmatch(r"([a-z])(\d)(\d\d)", word)
        if code:
            same_number = [r for r in rooms if r[0] == code[1] and r[2:] == code[3]]
            if same_number:
                return "similar", same_number[:n]
            by_floor: dict[str, list[str]] = {}
            for r in rooms:
                by_floor.setdefault(r[:2], []).append(r)
            floors = [f for f in by_floor if f[0] == code[1]] or list(by_floor)
            ranges = [f"{by_floor[f][0]}–{by_floor[f][-1]}" for f in ([word[:2]] if word[:2] in floors else floors)]
            if ranges:
                return "rooms", ranges
        spots = {wp.name: wp.name for wp in self.world.places.values()
                 if wp.entry.category not in ("entrance", "generic", "collective", "previous", "previous_room",
                                             "origin", "end")}
        for wp in self.world.places.values():
            if wp.name in spots:
                spots.update({a.lower(): wp.name for a in wp.entry.aliases if len(a) > 1})
        if things:
            spots.update({o["name"].lower(): o["name"] for o in self.world.objects})
        # the word itself is no suggestion (打开那个箱子 + 1Right with the only 箱子 on the left)
        close = [c for c in difflib.get_close_matches(word, list(spots), n=n * 3 + 1, cutoff=0.5) if c != word]
        seen: dict[str, str] = {}
        for c in close:
            seen.setdefault(spots[c], c)
        return "similar", list(seen.values())[:n]

    def located_places(self) -> list[str]:
        if self._located is None:
            self._located = [name for name, wp in self.world.places.items() if wp.locations]
        return self._located

    def generic_places(self) -> list[str]:
        if self._generic is None:
            # 刚才的位置 has no geometry of its own but is a spot to go to (the state's "previous")
            self._generic = [name for name, wp in self.world.places.items()
                             if not wp.locations and wp.entry.category != "previous"]
        return self._generic

    def places_at(self, x: float, y: float, floor: int) -> list[str]:
        """Places whose area contains the point (rooms and areas), or outdoor spots within 5 m."""
        out = []
        for name, wp in self.world.places.items():
            for loc in wp.locations:
                if loc.floor != floor:
                    continue
                if loc.rect is not None:
                    x0, y0, x1, y1 = loc.rect
                    if x0 <= x <= x1 and y0 <= y <= y1:
                        out.append(name)
                elif math.hypot(loc.x - x, loc.y - y) <= 5.0:
                    out.append(name)
        return out

    # -- objects -------------------------------------------------------------------------
    def objects(self) -> list[dict[str, Any]]:
        if self._objects is not None:
            return list(self._objects)
        return list(getattr(self.world, "objects", []) or [])

    def with_moves(self, moved: Optional[list[dict[str, Any]]], held: Optional[str] = None,
                   held_from: Optional[dict[str, Any]] = None) -> "WorldView":
        """This view with the world's things where the robot has set them down (the state's
        ``moved``: name, from, to), sharing its places and routes. A thing is the one of that name
        on that floor within MOVED_MATCH_M of ``from``; it is then in the room (or hall, corridor)
        it was left in. The one in the clamp (``held``, taken where ``held_from`` says) lies
        nowhere: the planner has it as the thing held. A report that matches no thing changes
        nothing."""
        if not moved and not (held and held_from):
            return self
        objs = self.objects()
        for m in moved or ():
            src, to = m["from"], m["to"]
            k = next((k for k, o in enumerate(objs) if o["name"] == m["name"] and o.get("floor") == src.get("floor")
                      and math.hypot(o["x"] - src["x"], o["y"] - src["y"]) <= MOVED_MATCH_M), None)
            if k is None:
                continue
            floor = to.get("floor") if to.get("floor") is not None else objs[k].get("floor")
            here = [n for n in self.places_at(to["x"], to["y"], floor)
                    if self.world.place(n).entry.category not in ("floor", "building")]
            rooms = [n for n in here if self.world.place(n).entry.category == "room"]
            objs[k] = dict(objs[k], x=to["x"], y=to["y"], z=to.get("z") or 0.0, floor=floor,
                           place=(rooms or here or [objs[k].get("place")])[0])
        if held and held_from:
            objs = [o for o in objs if not (o["name"] == held and o.get("floor") == held_from.get("floor") and
                                            math.hypot(o["x"] - held_from["x"], o["y"] - held_from["y"]) <= MOVED_MATCH_M)]
        view = copy.copy(self)          # the same caches: places and routes do not move
        view._objects = objs
        return view

    # -- routes --------------------------------------------------------------------------
    def forget_routes(self) -> None:
        """Drop the routes found so far (the floors' occupancy changed: a map update)."""
        self._routes.clear()

    def route(self, start: Point, goal: Union[str, Point], goal_name: str) -> RouteView:
        """The route planning.paths finds from ``start`` to ``goal`` (a place name, resolved on the
        start's floor, or a point); PlanningError when there is none."""
        from planning.paths import PathError, route

        key = (round(start[0], 3), round(start[1], 3), start[2],
               goal if isinstance(goal, str) else (round(goal[0], 3), round(goal[1], 3), goal[2]))
        hit = self._routes.get(key)
        if hit is not None:
            self._routes.move_to_end(key)
            return RouteView([list(w) for w in hit.waypoints], hit.length_m)
        g = goal if isinstance(goal, str) else {"x": goal[0], "y": goal[1], "floor": goal[2]}
        try:
            r = route(self.world, {"x": start[0], "y": start[1], "floor": start[2]}, g)
        except PathError as exc:
            raise PlanningError("no_route", f"no route to {goal_name}: {exc.detail}",
                                zh=zh_reason("no_route", [goal_name])) from exc
        view = RouteView([[round(w[0], 3), round(w[1], 3), *w[2:]] for w in r.waypoints], float(r.length_m))
        self._routes[key] = view
        if len(self._routes) > ROUTE_CACHE:
            self._routes.popitem(last=False)
        return RouteView([list(w) for w in view.waypoints], view.length_m)


_VIEWS: dict[int, tuple[weakref.ref, WorldView]] = {}
