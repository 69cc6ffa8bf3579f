"""Temporal filter for video: a posture becomes a command only when held for k frames."""
from __future__ import annotations

from typing import Optional, Sequence

from interaction.postures.detection import PostureDetection


class StableFilter:
    """Emits a detection once, when the same posture has been the best detection of ``k``
    consecutive frames; a hand passing through a shape (or flickering between two) emits nothing.

    ``max_gap_s``: frames further apart than this break the run (a stalled stream is not "held").
    ``min_score``: detections below it count as no posture.
    After emitting, the same posture must be released (another posture or none) before it can
    be emitted again, so holding a posture sends one command, not one per k frames.
    """

    def __init__(self, k: int = 5, min_score: float = 0.5, max_gap_s: float = 1.0):
        if k < 1:
            raise ValueError("k must be >= 1")
        self.k = int(k)
        self.min_score = float(min_score)
        self.max_gap_s = float(max_gap_s)
        self.reset()

    def reset(self) -> None:
        self._current: Optional[str] = None
        self._run = 0
        self._last_t: Optional[float] = None
        self._emitted = False

    def update(self, detections: Sequence[PostureDetection], t: float) -> Optional[PostureDetection]:
        """Feed one frame's detections (best first) seen at time ``t`` (seconds); returns the
        detection when its posture has just become stable, else None."""
        best = next((d for d in detections if d.score >= self.min_score), None)
        if self._last_t is not None and (t - self._last_t > self.max_gap_s or t < self._last_t):
            self._current, self._run, self._emitted = None, 0, False
        self._last_t = t
        posture = best.posture if best is not None else None
        if posture != self._current:
            self._current, self._run, self._emitted = posture, 0, False
        if posture is None:
            return None
        self._run += 1
        if self._run >= self.k and not self._emitted:
            self._emitted = True
            return best
        return None
