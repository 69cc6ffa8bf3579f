"""A* on an 8-connected grid with the octile heuristic and no corner cutting."""
from __future__ import annotations

import heapq
from dataclasses import dataclass, field

from .errors import PathError
from .grid import SQRT2, Grid

INF = float("inf")


@dataclass
class GridPath:
    """A path on a grid: cells from start to goal, its length in cells, and the search effort."""

    cells: list[tuple[int, int]]
    length: float
    expanded: int
    corners: list[tuple[int, int]] = field(default_factory=list)

    def to_json(self) -> dict:
        return {"cells": [list(c) for c in self.cells], "length": self.length, "expanded": self.expanded}


def astar(grid: Grid, start: tuple[int, int], goal: tuple[int, int],
          max_expanded: int | None = None) -> GridPath | None:
    """Shortest path from ``start`` to ``goal`` (row, col).

    Raises PathError (off_map, start_blocked, goal_blocked, unreachable). With ``max_expanded``,
    returns None once that many nodes were expanded without reaching the goal.
    """
    grid.check_endpoints(start, goal)
    s = grid.flat(*start)
    g = grid.flat(*goal)
    if s == g:
        return GridPath([start], 0.0, 0)
    pitch = grid.pitch
    gr, gc = divmod(g, pitch)
    mask = grid.mask
    moves_by_mask = grid.moves_by_mask
    diag = SQRT2 - 2.0
    gcost: dict[int, float] = {s: 0.0}
    parent: dict[int, int] = {s: -1}
    closed: set[int] = set()
    r, c = divmod(s, pitch)
    dr, dc = abs(r - gr), abs(c - gc)
    h0 = dr + dc + diag * (dr if dr < dc else dc)
    heap = [(h0, h0, 0.0, s)]
    push, pop = heapq.heappush, heapq.heappop
    expanded = 0
    limit = max_expanded if max_expanded is not None else -1
    while heap:
        _f, _h, gu, u = pop(heap)
        if u in closed:
            continue
        if u == g:
            break
        closed.add(u)
        expanded += 1
        if expanded == limit:
            return None
        for off, w in moves_by_mask[mask[u]]:
            v = u + off
            if v in closed:
                continue
            nv = gu + w
            old = gcost.get(v)
            if old is not None and old <= nv:
                continue
            gcost[v] = nv
            parent[v] = u
            r, c = divmod(v, pitch)
            dr = r - gr if r > gr else gr - r
            dc = c - gc if c > gc else gc - c
            h = dr + dc + diag * (dr if dr < dc else dc)
            push(heap, (nv + h, h, nv, v))
    else:
        raise PathError("unreachable", f"no path from {start} to {goal}")
    cells = []
    v = g
    while v != -1:
        cells.append(grid.cell(v))
        v = parent[v]
    cells.reverse()
    return GridPath(cells, gcost[g], expanded)
