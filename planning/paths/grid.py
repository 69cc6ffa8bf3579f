"""An 8-connected occupancy grid prepared for fast search: move masks, flat indices, segment checks.

Cells are (row, col); a move to a diagonal neighbour costs √2 and is allowed only when both
orthogonal cells it passes are free (no corner cutting), as in the movingai benchmarks.
"""
from __future__ import annotations

import math

import numpy as np

from .errors import PathError

SQRT2 = math.sqrt(2.0)
# (d_row, d_col) of the eight moves; bit k of a cell's mask allows move k.
MOVES = ((0, 1), (0, -1), (1, 0), (-1, 0), (1, 1), (1, -1), (-1, 1), (-1, -1))
MOVE_COST = tuple(SQRT2 if dr and dc else 1.0 for dr, dc in MOVES)


def octile(r1: int, c1: int, r2: int, c2: int) -> float:
    """Octile distance: the length of a shortest 8-connected path on an empty grid."""
    dr, dc = abs(r1 - r2), abs(c1 - c2)
    return max(dr, dc) + (SQRT2 - 1.0) * min(dr, dc)


class Grid:
    """A blocked/free grid with what A*, HPA* and smoothing need precomputed.

    ``blocked`` is a (H, W) bool array. Internally cells are also addressed by padded flat index
    ``(r + 1) * P + (c + 1)`` with ``P = W + 2`` so that searches need no bounds checks.
    """

    def __init__(self, blocked: np.ndarray):
        b = np.asarray(blocked)
        if b.ndim != 2 or b.size == 0:
            raise ValueError("grid must be a non-empty 2-D array")
        self.blocked = b.astype(bool, copy=True)
        self.height, self.width = self.blocked.shape
        self.pitch = self.width + 2
        self.offsets = tuple(dr * self.pitch + dc for dr, dc in MOVES)
        # moves_by_mask[m] lists (flat offset, cost) of the moves allowed by mask m.
        self.moves_by_mask = tuple(
            tuple((self.offsets[k], MOVE_COST[k]) for k in range(8) if m >> k & 1) for m in range(256)
        )
        self._rebuild()

    # --- construction and updates -------------------------------------------------------------
    def _masks(self, free_pad: np.ndarray) -> np.ndarray:
        """Move masks of the interior of a padded free array (shape (h+2, w+2) -> (h, w))."""
        h, w = free_pad.shape[0] - 2, free_pad.shape[1] - 2

        def at(dr: int, dc: int) -> np.ndarray:
            return free_pad[1 + dr:1 + dr + h, 1 + dc:1 + dc + w]

        here = at(0, 0)
        mask = np.zeros((h, w), dtype=np.uint16)
        for k, (dr, dc) in enumerate(MOVES):
            ok = here & at(dr, dc)
            if dr and dc:
                ok = ok & at(dr, 0) & at(0, dc)
            mask |= ok.astype(np.uint16) << k
        return mask

    def _rebuild(self) -> None:
        free_pad = np.zeros((self.height + 2, self.width + 2), dtype=bool)
        free_pad[1:-1, 1:-1] = ~self.blocked
        self._free_pad = free_pad
        mask_pad = np.zeros_like(free_pad, dtype=np.uint16)
        mask_pad[1:-1, 1:-1] = self._masks(free_pad)
        self.mask_array = mask_pad[1:-1, 1:-1].astype(np.uint8)
        self.mask = mask_pad.ravel().tolist()
        self._rebuild_segments()

    def _rebuild_segments(self) -> None:
        """Prefix sums of forbidden unit moves along rows, columns and both diagonals."""
        m = self.mask_array
        h, w = m.shape
        hbad = ((m & 1) == 0).astype(np.int32)[:, :-1]          # (r,c)->(r,c+1)
        vbad = ((m & 4) == 0).astype(np.int32)[:-1, :]          # (r,c)->(r+1,c)
        d1bad = ((m & 16) == 0).astype(np.int32)                # (r,c)->(r+1,c+1)
        d2bad = ((m & 32) == 0).astype(np.int32)                # (r,c)->(r+1,c-1)
        self._hc = np.zeros((h, w), dtype=np.int32)
        self._hc[:, 1:] = np.cumsum(hbad, axis=1)
        self._vc = np.zeros((h, w), dtype=np.int32)
        self._vc[1:, :] = np.cumsum(vbad, axis=0)
        d1 = np.zeros((h, w), dtype=np.int32)
        d2 = np.zeros((h, w), dtype=np.int32)
        for r in range(h - 1):
            d1[r + 1, 1:] = d1[r, :-1] + d1bad[r, :-1]
            d2[r + 1, :-1] = d2[r, 1:] + d2bad[r, 1:]
        self._plane = h * w
        self._segcum = np.concatenate([a.ravel() for a in (self._hc, self._vc, d1, d2)])

    def set_blocked(self, cells, value: bool = True) -> tuple[int, int, int, int]:
        """Block (or free) the given (row, col) cells; returns the changed box (r0, c0, r1, c1) inclusive."""
        arr = np.asarray(list(cells), dtype=np.int64).reshape(-1, 2)
        if arr.size == 0:
            return (0, 0, -1, -1)
        for r, c in arr:
            if not self.in_bounds(int(r), int(c)):
                raise PathError("off_map", f"cell ({r}, {c}) is outside the {self.height}x{self.width} grid")
        self.blocked[arr[:, 0], arr[:, 1]] = value
        self._free_pad[arr[:, 0] + 1, arr[:, 1] + 1] = not value
        r0, c0 = int(arr[:, 0].min()), int(arr[:, 1].min())
        r1, c1 = int(arr[:, 0].max()), int(arr[:, 1].max())
        # masks of the changed cells and their ring of neighbours change
        a0, b0 = max(r0 - 1, 0), max(c0 - 1, 0)
        a1, b1 = min(r1 + 1, self.height - 1), min(c1 + 1, self.width - 1)
        window = self._free_pad[a0:a1 + 3, b0:b1 + 3]
        sub = self._masks(window).astype(np.uint8)
        self.mask_array[a0:a1 + 1, b0:b1 + 1] = sub
        p = self.pitch
        for r in range(a0, a1 + 1):
            start = (r + 1) * p + b0 + 1
            self.mask[start:start + (b1 - b0 + 1)] = sub[r - a0].tolist()
        self._rebuild_segments()
        return (r0, c0, r1, c1)

    # --- addressing --------------------------------------------------------------------------
    def in_bounds(self, r: int, c: int) -> bool:
        return 0 <= r < self.height and 0 <= c < self.width

    def is_free(self, r: int, c: int) -> bool:
        return self.in_bounds(r, c) and not self.blocked[r, c]

    def flat(self, r: int, c: int) -> int:
        return (r + 1) * self.pitch + c + 1

    def cell(self, v: int) -> tuple[int, int]:
        r, c = divmod(v, self.pitch)
        return r - 1, c - 1

    def check_endpoints(self, start: tuple[int, int], goal: tuple[int, int]) -> None:
        """Raise PathError when start or goal is off the grid or blocked."""
        for name, (r, c) in (("start", start), ("goal", goal)):
            if not self.in_bounds(r, c):
                raise PathError("off_map", f"{name} ({r}, {c}) is outside the {self.height}x{self.width} grid")
            if self.blocked[r, c]:
                raise PathError(f"{name}_blocked", f"{name} cell ({r}, {c}) is blocked")

    # --- straight segments -------------------------------------------------------------------
    def segments_clear(self, r1, c1, r2, c2) -> np.ndarray:
        """Vectorised: is each straight or diagonal run of unit moves (r1,c1)->(r2,c2) free to walk?

        Each pair must be horizontal, vertical, exactly diagonal, or zero-length. Prefix sums of
        forbidden moves are monotone along each line, so a run is free iff they agree at both ends.
        """
        dr, dc = r2 - r1, c2 - c1
        t = np.where(dr == 0, 0, np.where(dc == 0, 1, np.where((dr > 0) == (dc > 0), 2, 3)))
        base = t * self._plane
        flat = self._segcum
        w = self.width
        return flat[base + r1 * w + c1] == flat[base + r2 * w + c2]

    def octile_clear(self, r1: int, c1: int, r2: np.ndarray, c2: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """For one source and many targets: is a shortest empty-grid path free, and via which corner?

        Tries "diagonal first" (corner A) and "straight first" (corner B). Returns (ok, corner_row,
        corner_col); ``r2``/``c2`` are int64 arrays.
        """
        dr, dc = r2 - r1, c2 - c1
        adr, adc = np.abs(dr), np.abs(dc)
        k = np.minimum(adr, adc)
        kr, kc = np.sign(dr) * k, np.sign(dc) * k
        ar, ac = r1 + kr, c1 + kc
        br, bc = r2 - kr, c2 - kc
        plane, w, flat = self._plane, self.width, self._segcum
        # the diagonal legs are type 2 (down-right/up-left) or 3; the straight legs type 1 or 0
        t_diag = np.where((dr > 0) == (dc > 0), 2 * plane, 3 * plane)
        t_str = np.where(adr > adc, plane, 0)
        here_d = flat[t_diag + (r1 * w + c1)]
        here_s = flat[t_str + (r1 * w + c1)]
        a_idx = ar * w + ac
        b_idx = br * w + bc
        goal = r2 * w + c2
        ok_a = (here_d == flat[t_diag + a_idx]) & (flat[t_str + a_idx] == flat[t_str + goal])
        ok_b = (here_s == flat[t_str + b_idx]) & (flat[t_diag + b_idx] == flat[t_diag + goal])
        return ok_a | ok_b, np.where(ok_a, ar, br), np.where(ok_a, ac, bc)

    def line_of_sight(self, r1: float, c1: float, r2: float, c2: float, step: float = 0.25) -> bool:
        """Any-angle check: does the straight line between two cell centres stay in free cells?"""
        n = int(max(abs(r2 - r1), abs(c2 - c1)) / step) + 2
        t = np.linspace(0.0, 1.0, n)
        rr = np.floor(r1 + (r2 - r1) * t + 0.5).astype(np.int64)
        cc = np.floor(c1 + (c2 - c1) * t + 0.5).astype(np.int64)
        if rr.min() < 0 or cc.min() < 0 or rr.max() >= self.height or cc.max() >= self.width:
            return False
        return not self.blocked[rr, cc].any()
