"""The one place lexicon (indoor and outdoor names, aliases), read by planning and by language."""
from __future__ import annotations

import json
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Optional

DATA_DIR = Path(__file__).resolve().parent / "data"


@dataclass(frozen=True)
class PlaceEntry:
    name: str
    kind: str                      # "indoor" | "outdoor"
    aliases: tuple[str, ...] = ()
    in_: tuple[str, ...] = ()      # containing places, outermost first
    floor: Optional[int] = None
    category: Optional[str] = None

    @property
    def names(self) -> tuple[str, ...]:
        return (self.name,) + self.aliases


@lru_cache(maxsize=4)
def load_places(path: Optional[str] = None) -> tuple[PlaceEntry, ...]:
    """Read the place lexicon (``data/places.json`` unless ``path``); users edit that file, not code."""
    p = Path(path) if path else DATA_DIR / "places.json"
    raw = json.loads(p.read_text(encoding="utf-8"))
    return tuple(
        PlaceEntry(name=d["name"], kind=d["kind"], aliases=tuple(d.get("aliases", ())),
                   in_=tuple(d.get("in", ())), floor=d.get("floor"), category=d.get("category"))
        for d in raw["places"]
    )


def find_place(name: str) -> Optional[PlaceEntry]:
    """The entry whose name or alias is ``name`` (room codes case-insensitive), or None."""
    key = name.strip().lower()
    for e in load_places():
        if key in (n.lower() for n in e.names):
            return e
    return None
