"""The fusion window: which postures count for an utterance.

A posture counts for an utterance spoken from ``t0`` to ``t1`` when it was
seen from ``t0 - before_s`` to ``t1 + after_s``, both edges included (the
default is 2 s either side, spec/commands.md). Of those, the deictic posture
with the best score is chosen; ties go to the one seen last. Only stable
detections are recorded (what ``interaction.postures.StableFilter`` lets
through, and the frames that go on holding it). Sightings of one posture no
more than ``merge_gap_s`` apart are one hold, kept as the interval
``[t, t_end]`` with its best score, so a pointing held through a long
utterance counts however long ago it began. The history is bounded in length
and in age.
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
    """One stable posture held from ``t`` to ``t_end`` (seconds, the session's clock)."""
    posture: str
    score: float
    t: float
    t_end: float
    detection: Any = None

    @property
    def direction(self) -> Optional[str]:
        return DEICTIC_DIRECTIONS.get(self.posture)

    def to_json(self) -> dict[str, Any]:
        return {"posture": self.posture, "score": self.score, "t": self.t, "t_end": self.t_end}


class FusionWindow:
    """A bounded history of stable deictic postures, searched by utterance time."""

    def __init__(self, before_s: float = 2.0, after_s: float = 2.0, *,
                 maxlen: int = 64, horizon_s: float = 60.0, merge_gap_s: float = 1.0):
        if before_s < 0 or after_s < 0:
            raise ValueError("fusion window edges must not be negative")
        self.before_s = float(before_s)
        self.after_s = float(after_s)
        self.merge_gap_s = float(merge_gap_s)
        # Older than the horizon can never fall in a window again, utterances being short.
        self.horizon_s = max(float(horizon_s), self.before_s + self.after_s)
        self._seen: deque[Sighting] = deque(maxlen=maxlen)

    def __len__(self) -> int:
        return len(self._seen)

    def add(self, detection, t: float, score: Optional[float] = None) -> Optional[Sighting]:
        """Record a stable detection (id, PostureDetection or its dict) seen at ``t``.

        Returns the Sighting (the hold it starts or extends) when the posture is
        deictic; other postures are not kept, since only deictic ones fill slots.
        """
        pid = posture_id(detection)
        if pid not in DEICTIC_DIRECTIONS:
            return None
        if score is None:
            score = detection.get("score", 1.0) if isinstance(detection, dict) else getattr(detection, "score", 1.0)
        t, score = float(t), float(score)
        last = self._seen[-1] if self._seen else None
        if last is not None and last.posture == pid and 0.0 <= t - last.t_end <= self.merge_gap_s:
            best = detection if score > last.score else last.detection
            sighting = Sighting(pid, max(score, last.score), last.t, t, best)
            self._seen[-1] = sighting
        else:
            sighting = Sighting(pid, score, t, t, detection)
            self._seen.append(sighting)
        self._prune(t)
        return sighting

    def bounds(self, t0: float, t1: float) -> tuple[float, float]:
        """The window ``[t0 - before_s, t1 + after_s]`` of an utterance from t0 to t1."""
        if t1 < t0:
            raise ValueError(f"utterance ends ({t1}) before it starts ({t0})")
        return t0 - self.before_s, t1 + self.after_s

    def inside(self, t: float, t0: float, t1: float, t_end: Optional[float] = None) -> bool:
        """Whether a posture seen at ``t`` (held until ``t_end``) counts for the utterance t0…t1."""
        lo, hi = self.bounds(t0, t1)
        t_end = t if t_end is None else t_end
        return t <= hi + _EDGE_EPS and t_end >= lo - _EDGE_EPS

    def candidates(self, t0: float, t1: float) -> list[Sighting]:
        """Every recorded deictic posture inside the utterance's window, oldest first."""
        return [s for s in self._seen if self.inside(s.t, t0, t1, s.t_end)]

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
        while self._seen and self._seen[0].t_end < now - self.horizon_s:
            self._seen.popleft()
