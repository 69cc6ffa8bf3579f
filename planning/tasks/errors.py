"""The typed error of task planning."""
from __future__ import annotations

from typing import Any, Optional


class PlanningError(Exception):
    """A Command that cannot be planned. ``reason`` is a stable code, ``detail`` the sentence the
    console shows, ``source`` the index of the Command action at fault (None: the whole Command)."""

    def __init__(self, reason: str, detail: str, source: Optional[int] = None):
        self.reason = reason
        self.detail = detail
        self.source = source
        super().__init__(detail)

    def to_json(self) -> dict[str, Any]:
        return {"error": "PlanningError", "reason": self.reason, "detail": self.detail,
                "source": self.source}
