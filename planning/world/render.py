"""Pictures of a floor for people: the grid, the robot's clearance margin, places and a route."""
from __future__ import annotations

import io

import numpy as np
from PIL import Image, ImageDraw

from .world import World


def render_floor(world: World, floor: int, waypoints=None, scale: int = 1) -> bytes:
    """PNG of one floor, north up: walls black, the clearance margin grey, the route red.

    ``waypoints`` is a route's [[x, y, floor], ...] list; only points on ``floor`` are drawn.
    """
    f = world.floors[floor]
    img = np.full(f.grid.shape + (3,), 255, dtype=np.uint8)
    img[f.inflated] = (205, 205, 205)
    img[f.grid > 0] = (0, 0, 0)
    pic = Image.fromarray(img[::-1].copy(), mode="RGB")
    if scale != 1:
        pic = pic.resize((pic.width * scale, pic.height * scale), Image.NEAREST)
    draw = ImageDraw.Draw(pic)
    rows = f.grid.shape[0]

    def px(x: float, y: float) -> tuple[float, float]:
        r, c = (y - f.origin_xy[1]) / f.resolution_m, (x - f.origin_xy[0]) / f.resolution_m
        return c * scale, (rows - r) * scale

    for p in world.places.values():
        loc = p.location_on(floor)
        if loc is not None:
            cx, cy = px(loc.x, loc.y)
            draw.ellipse([cx - 3, cy - 3, cx + 3, cy + 3], outline=(0, 90, 200))
    if waypoints:
        pts = [px(x, y) for x, y, fl in waypoints if fl == floor]
        if len(pts) >= 2:
            draw.line(pts, fill=(220, 0, 0), width=max(2, scale))
    buf = io.BytesIO()
    pic.save(buf, format="PNG", optimize=True)
    return buf.getvalue()
