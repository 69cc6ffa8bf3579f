"""The stage object: one recognised posture in one frame."""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Optional


@dataclass
class PostureDetection:
    """One posture in a frame: id (spec/postures.md), score 0..1, box [x0, y0, x1, y1] in frame
    pixels, and the hand that makes it ("left", "right" or None when unknown)."""

    posture: str
    score: float
    box: list[float] = field(default_factory=list)
    hand: Optional[str] = None

    def to_json(self) -> dict[str, Any]:
        return {"posture": self.posture, "score": round(float(self.score), 4),
                "box": [round(float(v), 1) for v in self.box], "hand": self.hand}

    @classmethod
    def from_json(cls, d: dict) -> "PostureDetection":
        return cls(posture=d["posture"], score=float(d["score"]), box=[float(v) for v in d["box"]],
                   hand=d.get("hand"))
