"""Path smoothing: octile shortcuts that stay valid on the grid, and any-angle string pulling for robots."""
from __future__ import annotations

import numpy as np

from .grid import MOVE_COST, MOVES, Grid, octile

_COST = {m: w for m, w in zip(MOVES, MOVE_COST)}


def path_length(cells) -> float:
    """Length of an 8-connected cell path (each step a unit or diagonal move)."""
    total = 0.0
    for (r1, c1), (r2, c2) in zip(cells, cells[1:]):
        total += _COST[(r2 - r1, c2 - c1)]
    return total


def polyline_length(points) -> float:
    """Sum of octile lengths between consecutive corner cells (each leg a straight+diagonal run)."""
    return sum(octile(r1, c1, r2, c2) for (r1, c1), (r2, c2) in zip(points, points[1:]))


def expand_corners(points) -> list[tuple[int, int]]:
    """The cells visited by a polyline whose legs are straight or exactly diagonal runs."""
    out = [tuple(points[0])]
    for (r1, c1), (r2, c2) in zip(points, points[1:]):
        n = max(abs(r2 - r1), abs(c2 - c1))
        sr = (r2 > r1) - (r2 < r1)
        sc = (c2 > c1) - (c2 < c1)
        out.extend((r1 + sr * k, c1 + sc * k) for k in range(1, n + 1))
    return out


def smooth_octile(grid: Grid, cells, window: int = 128) -> list[tuple[int, int]]:
    """Shorten a cell path by replacing stretches with free shortest empty-grid paths (Botea et al. 2004).

    From each kept cell, jump to the furthest later path cell (within ``window`` steps) reachable by a
    straight+diagonal run that is free and does not cut corners; the result is a list of corner cells
    whose legs are straight or diagonal runs, so it is still a valid 8-connected path.
    """
    n = len(cells)
    if n <= 2:
        return [tuple(c) for c in cells]
    arr = np.asarray(cells, dtype=np.int64)
    pr, pc = arr[:, 0], arr[:, 1]
    corners = [(int(pr[0]), int(pc[0]))]
    i = 0
    while i < n - 1:
        hi = min(n, i + 1 + window)
        ok, cr, cc = grid.octile_clear(int(pr[i]), int(pc[i]), pr[i + 1:hi], pc[i + 1:hi])
        k = int(np.flatnonzero(ok)[-1])
        j = i + 1 + k
        corner = (int(cr[k]), int(cc[k]))
        if corner != corners[-1] and corner != (int(pr[j]), int(pc[j])):
            corners.append(corner)
        corners.append((int(pr[j]), int(pc[j])))
        i = j
    return corners


def string_pull(grid: Grid, points) -> list[tuple[float, float]]:
    """Any-angle simplification: drop corners while the straight line between kept ones stays free."""
    pts = [tuple(p) for p in points]
    if len(pts) <= 2:
        return pts
    out = [pts[0]]
    i = 0
    while i < len(pts) - 1:
        j = len(pts) - 1
        while j > i + 1 and not grid.line_of_sight(pts[i][0], pts[i][1], pts[j][0], pts[j][1]):
            j -= 1
        out.append(pts[j])
        i = j
    return out
