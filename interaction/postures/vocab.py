"""The posture vocabulary, read from ``data/postures.json`` (spec/postures.md).

Everything that depends on the 25 ids (class order of the models, mirror pairs,
deictic directions, follow postures) comes from that one file.
"""
from __future__ import annotations

import json
from functools import lru_cache
from pathlib import Path

DATA_DIR = Path(__file__).resolve().parent / "data"
MODELS_DIR = Path(__file__).resolve().parent / "models"


@lru_cache(maxsize=1)
def _table() -> dict:
    with open(DATA_DIR / "postures.json", encoding="utf-8") as f:
        return json.load(f)


def posture_rows() -> list[dict]:
    """The 25 posture rows in class order."""
    return list(_table()["postures"])


POSTURES: tuple[str, ...] = tuple(r["id"] for r in posture_rows())
INDEX: dict[str, int] = {p: i for i, p in enumerate(POSTURES)}
_ROWS = {r["id"]: r for r in posture_rows()}
INTENTIONS: dict[str, str] = {r["id"]: r["intention"] for r in posture_rows() if "intention" in r}
DEICTIC: dict[str, str] = {r["id"]: r["direction"] for r in posture_rows() if r.get("deictic")}
FOLLOW_POSTURES: tuple[str, ...] = tuple(r["id"] for r in posture_rows() if r.get("follow"))


def row(posture: str) -> dict:
    """The data row of one posture id; raises KeyError for an unknown id."""
    return _ROWS[posture]


def mirror(posture: str) -> str:
    """The posture a left<->right mirrored hand shows (1Left <-> 1Right, ...); itself when symmetric."""
    return _ROWS[posture].get("mirror", posture)


def follow_config() -> dict:
    """Ranges of the follow-mode mapping (box in image -> limb target)."""
    return dict(_table()["follow"])
