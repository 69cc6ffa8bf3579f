"""The structural Command (shared/spec/commands.md): the one type every stage speaks.

Plain dataclasses with ``to_json()`` / ``from_json()``; the JSON form is the
contract checked field by field against ``commands.schema.json``.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Optional

V1_VERBS = (
    "TakeOut", "MoveBack", "PickUp", "PutDown", "Leave", "Keep", "Take", "Turn",
    "Loosen", "PutUp", "MoveIn", "Clamp", "Cut", "TurnAround", "Move", "Observe",
    "TakeBack", "Stretch",
)
V2_VERBS = ("Change", "IncreaseSpeed", "IncreaseSpeedTo", "Stop", "ReduceSpeed", "ReduceSpeedTo")
VERBS = V1_VERBS + V2_VERBS

USES = (
    "left_limb", "right_limb", "leg_1", "leg_2", "leg_3", "leg_4", "leg_5", "leg_6",
    "body", "clamp", "scissors", "speculum", "camera",
)
DIRECTIONS = (
    "forward", "backward", "left", "right", "up", "down", "clockwise", "counterclockwise",
    "north", "south", "east", "west", "northeast", "northwest", "southeast", "southwest",
)
PLACE_KINDS = ("indoor", "outdoor", "object")
RELATIONS = ("to", "into", "in", "from", "beside", "on", "under")
GAITS = ("3+3", "2+4", "1+5")
ERRORS = ("no_action", "empty")

# Limb and manipulation verbs: the ellipsis rule (spec rule 5) applies among these.
LIMB_VERBS = (
    "PutUp", "PutDown", "Keep", "PickUp", "Take", "TakeOut", "TakeBack", "Clamp",
    "Loosen", "Cut", "Stretch",
)
OBJECT_ELLIPSIS_VERBS = ("PutDown", "Take", "TakeOut", "Clamp", "Cut", "PickUp")


@dataclass
class Place:
    name: str
    kind: str = "indoor"
    relation: str = "to"
    in_: list[str] = field(default_factory=list)
    dir: Optional[str] = None

    def to_json(self) -> dict[str, Any]:
        return {"name": self.name, "kind": self.kind, "relation": self.relation,
                "in": list(self.in_), "dir": self.dir}

    @classmethod
    def from_json(cls, d: Optional[dict]) -> Optional["Place"]:
        if d is None:
            return None
        return cls(name=d["name"], kind=d.get("kind", "indoor"), relation=d.get("relation", "to"),
                   in_=list(d.get("in") or []), dir=d.get("dir"))


@dataclass
class Entity:
    name: str
    dir: Optional[str] = None
    at: Optional[Place] = None

    def to_json(self) -> dict[str, Any]:
        return {"name": self.name, "dir": self.dir, "at": self.at.to_json() if self.at else None}

    @classmethod
    def from_json(cls, d: Optional[dict]) -> Optional["Entity"]:
        if d is None:
            return None
        return cls(name=d["name"], dir=d.get("dir"), at=Place.from_json(d.get("at")))


@dataclass
class Deixis:
    word: str
    pos: str  # "pronoun" | "adjective"

    def to_json(self) -> dict[str, Any]:
        return {"word": self.word, "pos": self.pos}

    @classmethod
    def from_json(cls, d: Optional[dict]) -> Optional["Deixis"]:
        return None if d is None else cls(word=d["word"], pos=d["pos"])


@dataclass
class Action:
    verb: str
    use: Optional[str] = None
    object: Optional[Entity] = None
    target: Optional[Place] = None
    direction: Optional[str] = None
    distance: Optional[dict] = None      # {"m": x} | {"steps": n} | {"amount": "little"}
    angle_deg: Optional[float] = None
    duration_s: Optional[float] = None
    speed: Optional[dict] = None         # {"level": "fast"|"slow"} | {"mm_s": x}
    gait: Optional[str] = None

    @property
    def immediate(self) -> bool:
        """v2 verbs run at once, pre-empting the running plan."""
        return self.verb in V2_VERBS

    def to_json(self) -> dict[str, Any]:
        return {
            "verb": self.verb, "use": self.use,
            "object": self.object.to_json() if self.object else None,
            "target": self.target.to_json() if self.target else None,
            "direction": self.direction,
            "distance": dict(self.distance) if self.distance else None,
            "angle_deg": _num(self.angle_deg), "duration_s": _num(self.duration_s),
            "speed": dict(self.speed) if self.speed else None, "gait": self.gait,
        }

    @classmethod
    def from_json(cls, d: dict) -> "Action":
        return cls(verb=d["verb"], use=d.get("use"), object=Entity.from_json(d.get("object")),
                   target=Place.from_json(d.get("target")), direction=d.get("direction"),
                   distance=d.get("distance"), angle_deg=d.get("angle_deg"),
                   duration_s=d.get("duration_s"), speed=d.get("speed"), gait=d.get("gait"))


@dataclass
class Command:
    text: str
    actions: list[Action] = field(default_factory=list)
    deixis: Optional[Deixis] = None
    needs: list[str] = field(default_factory=list)
    error: Optional[str] = None

    @property
    def executable(self) -> bool:
        return self.error is None and not self.needs and bool(self.actions)

    def to_json(self) -> dict[str, Any]:
        return {"text": self.text, "actions": [a.to_json() for a in self.actions],
                "deixis": self.deixis.to_json() if self.deixis else None,
                "needs": list(self.needs), "error": self.error}

    @classmethod
    def from_json(cls, d: dict) -> "Command":
        return cls(text=d.get("text", ""), actions=[Action.from_json(a) for a in d.get("actions") or []],
                   deixis=Deixis.from_json(d.get("deixis")), needs=list(d.get("needs") or []),
                   error=d.get("error"))

    def to_brackets(self) -> str:
        """The paper's bracket notation, a display-only rendering (e.g. [['Cut',0,[[['wire','obj']]],0]])."""
        return "[" + ",".join(_bracket_action(a) for a in self.actions) + "]"


def _num(x):
    """Keep integral floats as ints so 5.0 prints as 5, like the spec's examples."""
    if isinstance(x, float) and x.is_integer():
        return int(x)
    return x


def _bracket_action(a: Action) -> str:
    def q(s):
        return "'" + str(s) + "'"

    mods = []
    if a.direction:
        mods.append(f"[{q('towards')},{q('pre')}],[{q(a.direction)},{q('dir')}]")
    if a.distance:
        k, v = next(iter(a.distance.items()))
        mods.append(f"[{q(v)},{q('dis')}],[{q(k)},{q('unit')}]")
    if a.angle_deg:
        mods.append(f"[{q(_num(a.angle_deg))},{q('dis')}],[{q('deg')},{q('unit')}]")
    if a.duration_s:
        mods.append(f"[{q(_num(a.duration_s))},{q('t')}],[{q('s')},{q('unit')}]")
    if a.speed:
        k, v = next(iter(a.speed.items()))
        mods.append(f"[{q(v)},{q('ve')}]")
    if a.gait:
        mods.append(f"[{q(a.gait)},{q('bt')}]")
    if a.target:
        t = a.target
        parts = [f"[{q(x)},{q('dis_g')}]" for x in t.in_] + [f"[{q(t.name)},{q('dis_g')}]"]
        if t.dir:
            parts.append(f"[{q(t.dir)},{q('dir')}]")
        mods.append(",".join(parts))
    mod = f"[[{','.join(mods)}]]" if mods else "0"
    obj = "0"
    if a.object:
        parts = [f"[{q(a.object.name)},{q('obj')}]"]
        if a.object.dir:
            parts.append(f"[{q(a.object.dir)},{q('dir')}]")
        obj = f"[[{','.join(parts)}]]"
    use = f"[[{q(a.use)},{q('use')}]]" if a.use else "0"
    return f"[{q(a.verb)},{mod},{obj},{use}]"
