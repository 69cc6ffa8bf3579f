"""Follow mode: the hand box's position in the image drives the active limb's end-effector target."""
from __future__ import annotations

from typing import Sequence

from interaction.postures import vocab
from interaction.postures.errors import PostureError


def _lerp(lo_hi: Sequence[float], u: float) -> float:
    lo, hi = lo_hi
    return lo + (hi - lo) * min(1.0, max(0.0, u))


def follow_target(box: Sequence[float], frame_w: int, frame_h: int, mirrored: bool = False) -> dict:
    """Map a hand box [x0, y0, x1, y1] (frame pixels) to a ``limb_reach`` target
    ``{"x", "y", "z"}`` in the robot's body frame, metres (x forward, y left, z up).

    Image x -> lateral y: the operator moving the hand to their own left moves the limb to the
    robot's left; in a raw camera frame the operator's left is the image's right (``mirrored``
    for a selfie-flipped frame). Image y -> height z (higher in the image = higher). Box size
    (its side relative to the frame height) -> reach x (hand nearer the camera = reach further).
    Values are clamped to the ranges in postures.json.
    """
    if frame_w <= 0 or frame_h <= 0:
        raise PostureError("frame size must be positive")
    if len(box) != 4:
        raise PostureError("box must be [x0, y0, x1, y1]")
    x0, y0, x1, y1 = (float(v) for v in box)
    cfg = vocab.follow_config()
    u = (x0 + x1) / 2 / frame_w          # 0 = image left
    v = (y0 + y1) / 2 / frame_h          # 0 = image top
    side = max(x1 - x0, y1 - y0) / frame_h
    lat_u = (1.0 - u) if mirrored else u  # 1 = operator's far left
    fmin, fmax = cfg["box_fraction"]
    size_u = (side - fmin) / (fmax - fmin)
    return {"x": round(_lerp(cfg["reach_m"], size_u), 4),
            "y": round(_lerp(cfg["lateral_m"], lat_u), 4),
            "z": round(_lerp(cfg["height_m"], 1.0 - v), 4)}
