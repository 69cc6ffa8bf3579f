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


def in_front_of(world, name: str, floor=None, gap: float = 0.37, side: str = "south") -> dict:
    """A robot state standing ``gap`` metres from the named object's footprint, facing it."""
    o = next(o for o in world.objects if o["name"] == name and (floor is None or o["floor"] == floor))
    sx, sy = o["size"][0], o["size"][1]
    if side == "south":
        pose = {"x": o["x"], "y": o["y"] - sy / 2 - gap, "z": 0.0, "yaw": 90.0}
    else:
        pose = {"x": o["x"] - sx / 2 - gap, "y": o["y"], "z": 0.0, "yaw": 0.0}
    return {"pose": pose, "floor": o["floor"]}


def lifted(limb: str, **extra) -> dict:
    """State fields of a robot with ``limb`` lifted (so in the 1+5 gait)."""
    st = {"gait": "1+5", "limbs": {limb: "lifted"}}
    st.update(extra)
    return st
