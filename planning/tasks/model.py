"""The planner's output: a Plan of the executable actions of shared/spec/robot.md."""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any


@dataclass
class PlannedAction:
    """One executable action: ``type`` and its flat ``params`` (spec/robot.md names), the index of
    the Command action it serves (``source``) and its estimated duration."""

    id: str
    type: str
    params: dict[str, Any]
    source: int
    estimate_s: float

    def to_json(self) -> dict[str, Any]:
        return {"id": self.id, "type": self.type, **self.params, "source": self.source,
                "estimate_s": round(self.estimate_s, 2)}


@dataclass
class Plan:
    """An ordered list of actions; ``immediate`` plans (v2 verbs) pre-empt whatever runs."""

    id: str
    immediate: bool
    actions: list[PlannedAction] = field(default_factory=list)
    text: str = ""
    # the map point each limb_reach on a thing goes to, by action id: the agent reaches it from
    # where the robot stands (robotsim.link ``aims``); the actions keep spec/robot.md's params
    aims: dict[str, list[float]] = field(default_factory=dict)

    @property
    def estimate_s(self) -> float:
        return sum(a.estimate_s for a in self.actions)

    def to_json(self) -> dict[str, Any]:
        out = {"id": self.id, "immediate": self.immediate,
               "actions": [a.to_json() for a in self.actions],
               "estimate_s": round(self.estimate_s, 2), "text": self.text}
        if self.aims:
            out["aims"] = dict(self.aims)
        return out
