"""Static stability: the support polygon of the standing feet and the centre of mass over it.

:class:`StabilityMonitor` measures it from the simulation every control step; :func:`gait_margin`
predicts it for a gait over a whole cycle from the pure gait functions, so an action that would
make the robot statically unstable is refused before it moves.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Iterable, Sequence

import numpy as np

from . import gaits
from .gaits import GaitSpec, Stance
from .model import LEG_IDS, HexapodDimensions

# The smallest static margin (m) the controller accepts for a planned motion.
MIN_MARGIN = 0.015
# Body height (m, hip plane above the floor) and tilt (deg) beyond which the robot has fallen.
MIN_BODY_HEIGHT = 0.04
MAX_TILT_DEG = 20.0


def convex_hull(points: Iterable[Sequence[float]]) -> list[tuple[float, float]]:
    """Counterclockwise convex hull of 2-D points (Andrew's monotone chain)."""
    pts = sorted({(float(p[0]), float(p[1])) for p in points})
    if len(pts) <= 2:
        return pts

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower: list[tuple[float, float]] = []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    upper: list[tuple[float, float]] = []
    for p in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    return lower[:-1] + upper[:-1]


def polygon_margin(point: Sequence[float], hull: Sequence[tuple[float, float]]) -> float:
    """Signed distance (m) from ``point`` to the edge of convex ``hull``: positive inside."""
    if len(hull) < 3:
        if not hull:
            return -math.inf
        return -min(_seg_dist(point, hull[0], hull[-1]), math.inf)
    best = math.inf
    px, py = float(point[0]), float(point[1])
    for (ax, ay), (bx, by) in zip(hull, list(hull[1:]) + [hull[0]]):
        ex, ey = bx - ax, by - ay
        n = math.hypot(ex, ey)
        if n < 1e-12:
            continue
        # Inward distance to the edge's line (counterclockwise hull: interior on the left).
        best = min(best, (ex * (py - ay) - ey * (px - ax)) / n)
    return best


def _seg_dist(p, a, b) -> float:
    a, b, p = np.asarray(a), np.asarray(b), np.asarray(p[:2])
    ab = b - a
    t = 0.0 if not ab.any() else float(np.clip(np.dot(p - a, ab) / np.dot(ab, ab), 0, 1))
    return float(np.linalg.norm(p - (a + t * ab)))


@dataclass
class StabilityReport:
    """One measurement: which legs stand, the support polygon, the COM and the margin."""

    stable: bool
    margin_m: float
    com: tuple[float, float, float]
    support: list[tuple[float, float]] = field(default_factory=list)
    feet_down: tuple[int, ...] = ()
    body_height: float = 0.0
    tilt_deg: float = 0.0

    def to_json(self) -> dict:
        return {"stable": self.stable, "margin_m": round(self.margin_m, 4),
                "feet_down": list(self.feet_down), "body_height": round(self.body_height, 4),
                "tilt_deg": round(self.tilt_deg, 2)}


class StabilityMonitor:
    """Measures static stability from MuJoCo state: feet below a contact height count as standing."""

    def __init__(self, model, dims: HexapodDimensions):
        import mujoco
        self._dims = dims
        self._foot_sites = [mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, f"leg{i}_foot") for i in LEG_IDS]
        self._body = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "body")
        self._floor_z = 0.0

    def foot_site(self, leg: int) -> int:
        """MuJoCo site id of the foot of ``leg``."""
        return self._foot_sites[leg - 1]

    def measure(self, data) -> StabilityReport:
        """The report for the current ``data`` (reads only; call under the simulation lock)."""
        thresh = self._floor_z + self._dims.foot_radius + 0.006
        feet, down = [], []
        for leg, sid in zip(LEG_IDS, self._foot_sites):
            p = data.site_xpos[sid]
            if p[2] <= thresh:
                feet.append((p[0], p[1]))
                down.append(leg)
        com = data.subtree_com[self._body]
        hull = convex_hull(feet)
        margin = polygon_margin(com, hull) if len(hull) >= 3 else -1.0
        zaxis = data.xmat[self._body].reshape(3, 3)[:, 2]
        tilt = math.degrees(math.acos(max(-1.0, min(1.0, float(zaxis[2])))))
        return StabilityReport(margin > 0.0, float(margin), (float(com[0]), float(com[1]), float(com[2])),
                               hull, tuple(down), float(data.xpos[self._body][2]), tilt)


def gait_margin(spec: GaitSpec, twist, stance: Stance, com_xy=None, samples: int = 48) -> float:
    """Smallest static margin (m) over one cycle of ``spec`` at ``twist``, COM at ``com_xy`` (body frame).

    ``com_xy`` defaults to the stance's own ``com``.

    Uses the gait's own foot targets, so it is what the controller will command.
    """
    period = gaits.cycle_period(spec, twist, stance)
    com_xy = stance.com if com_xy is None else com_xy
    worst = math.inf
    for k in range(samples):
        phase = (k + 0.5) / samples
        feet = gaits.foot_targets(spec, phase, twist, period, stance)
        down = [(x, y) for leg, (x, y, z) in feet.items() if z <= -stance.height + 1e-4]
        worst = min(worst, polygon_margin(com_xy, convex_hull(down)) if len(down) >= 3 else -1.0)
    return worst


def stance_margin(feet: Iterable[Sequence[float]], com_xy=(0.0, 0.0)) -> float:
    """Static margin (m) of ``com_xy`` over the feet ``feet`` (body frame xy or xyz)."""
    pts = [(p[0], p[1]) for p in feet]
    return polygon_margin(com_xy, convex_hull(pts)) if len(pts) >= 3 else -1.0
