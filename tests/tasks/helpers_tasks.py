"""Builders for Command JSON dicts in the tasks tests (planning never imports interaction)."""
from __future__ import annotations

SLOTS = ("verb", "use", "object", "target", "direction", "distance", "angle_deg", "duration_s",
         "speed", "gait")


def act(verb: str, **slots) -> dict:
    d = {k: None for k in SLOTS}
    d["verb"] = verb
    d.update(slots)
    return d


def cmd(*actions: dict, text: str = "", needs=None) -> dict:
    return {"text": text, "actions": list(actions), "deixis": None, "needs": list(needs or []),
            "error": None}


def obj(name: str, dir=None, at=None) -> dict:
    return {"name": name, "dir": dir, "at": at}


def place(name: str, kind: str = "indoor", relation: str = "to") -> dict:
    return {"name": name, "kind": kind, "relation": relation, "in": [], "dir": None}


def kinds(plan) -> list[str]:
    return [a["type"] for a in plan.to_json()["actions"]]
