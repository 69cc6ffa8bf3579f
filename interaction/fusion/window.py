"""The fusion window: which postures count for an utterance.

A posture counts for an utterance spoken from ``t0`` to ``t1`` when it was
seen from ``t0 - before_s`` to ``t1 + after_s``, both edges included (the
default is 2 s either side, spec/commands.md). Of those, the deictic posture
with the best score is chosen; ties go to the one seen last. Only stable
detections are recorded (the host passes what ``interaction.postures.StableFilter``
lets through). The history is bounded in length and in age.
"""
from __future__ import annotations

from collections import deque
from dataclasses import dataclass
from typing import Any, Optional

from interaction.fusion.slots import DEICTIC_DIRECTIONS, posture_id

# Float timestamps: an edge computed as t0 - 2.0 must still include a posture stamped exactly there.
_EDGE_EPS = 1e-9


@dataclass(frozen=True)
class Sighting:
    """One stable posture seen at time ``t`` (seconds, the session's clock)."""
    posture: str
    score: float
    t: float
    detection: Any = None

    @property
    def direction(self) -> Optional[str]:
        return DEICTIC_DIRECTIONS.get(self.posture)

    def to_json(self) -> dict[str, Any]:
        return {"posture": self.posture, "score": self.score, "t": self.t}


class FusionWindow:
    """A bounded history of stable deictic postures, searched by utterance time."""

    def __init__(self, before_s: float = 2.0, after_s: float = 2.0, *,
                 maxlen: int = 64, horizon_s: float = 60.0):
        if before_s < 0 or after_s < 0:
            raise ValueError("fusion window edges must not be negative")
        self.before_s = float(before_s)
        self.after_s = float(after_s)
        # Older than the horizon can never fall in a window again, utterances being short.
        self.horizon_s = max(float(horizon_s), self.before_s + self.after_s)
        self._seen: deque[Sighting] = deque(maxlen=maxlen)

    def __len__(self) -> int:
        return len(self._seen)

    def add(self, detection, t: float, score: Optional[float] = None) -> Optional[Sighting]:
        """Record a stable detection (id, PostureDetection or its dict) seen at ``t``.

        Returns the Sighting when the posture is deictic; other postures are not
        kept, since only deictic ones fill slots.
        """
        pid = posture_id(detection)
        if pid not in DEICTIC_DIRECTIONS:
            return None
        if score is None:
            score = detection.get("score", 1.0) if isinstance(detection, dict) else getattr(detection, "score", 1.0)
        sighting = Sighting(posture=pid, score=float(score), t=float(t), detection=detection)
        self._seen.append(sighting)
        self._prune(sighting.t)
        return sighting

    def bounds(self, t0: float, t1: float) -> tuple[float, float]:
        """The window ``[t0 - before_s, t1 + after_s]`` of an utterance from t0 to t1."""
        if t1 < t0:
            raise ValueError(f"utterance ends ({t1}) before it starts ({t0})")
        return t0 - self.before_s, t1 + self.after_s

    def inside(self, t: float, t0: float, t1: float) -> bool:
        lo, hi = self.bounds(t0, t1)
        return lo - _EDGE_EPS <= t <= hi + _EDGE_EPS

    def candidates(self, t0: float, t1: float) -> list[Sighting]:
        """Every recorded deictic posture inside the utterance's window, oldest first."""
        return [s for s in self._seen if self.inside(s.t, t0, t1)]

    def select(self, t0: float, t1: float) -> Optional[Sighting]:
        """The best-scoring deictic posture inside the window (the latest on a tie), or None."""
        best = None
        for s in self.candidates(t0, t1):
            if best is None or s.score >= best.score:
                best = s
        return best

    def clear(self) -> None:
        self._seen.clear()

    def _prune(self, now: float) -> None:
        while self._seen and self._seen[0].t < now - self.horizon_s:
            self._seen.popleft()
