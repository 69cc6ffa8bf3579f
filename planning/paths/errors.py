"""Typed errors of path planning: every bad input ends in one of these, with a reason code."""
from __future__ import annotations


class PathError(Exception):
    """No path can be given. ``reason`` is a stable code, ``detail`` a sentence for people.

    Reasons: ``off_map``, ``start_blocked``, ``goal_blocked``, ``unreachable``,
    ``unknown_place``, ``no_location``, ``no_floor``, ``bad_request``.
    """

    def __init__(self, reason: str, detail: str = ""):
        self.reason = reason
        self.detail = detail or reason
        super().__init__(f"{reason}: {self.detail}" if detail else reason)

    def to_json(self) -> dict:
        return {"error": "PathError", "reason": self.reason, "detail": self.detail}


class MapFormatError(ValueError):
    """A map or scenario file that does not follow its format; says where (file, line) and what."""

    def __init__(self, detail: str, path: str | None = None, line: int | None = None):
        self.path = path
        self.line = line
        self.detail = detail
        where = ""
        if path:
            where = f"{path}:{line}: " if line is not None else f"{path}: "
        super().__init__(where + detail)
