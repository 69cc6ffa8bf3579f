"""Readers for the real data in shared/data (README there), each with its own test split.

- hands-dataset: the authors' train/test split (``split`` in annotations.json).
- sign-language-digits: split by person. Each student took digits 0..9 as consecutive photo
  numbers, so a person is a run of increasing digits over the sorted photo numbers; every
  ``test_every``-th person is test.
- hand-keypoints: no person ids; its rows are grouped by label in recording order, and
  neighbouring rows are near-copies (frames logged one after another), so the last
  ``test_tail`` of each label's rows is test, not every n-th row.
The posture each source's labels stand for is in ``data/real_sources.json``.
"""
from __future__ import annotations

import json
import os
import re
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Optional

import numpy as np

from interaction.postures import vocab

REPO_ROOT = Path(__file__).resolve().parents[2]
CACHE_DIR = Path(os.environ.get("HEX_VAR_DIR", REPO_ROOT / "var")) / "postures"


def data_root() -> Path:
    """shared/data, from ``HEX_DATA_DIR`` or ``../shared/data`` beside the project root."""
    return Path(os.environ.get("HEX_DATA_DIR", REPO_ROOT.parent / "shared" / "data"))


@lru_cache(maxsize=1)
def source_map() -> dict:
    with open(vocab.DATA_DIR / "real_sources.json", encoding="utf-8") as f:
        return json.load(f)


@dataclass
class HandBox:
    posture: Optional[str]
    label: str
    box: list[float]


@dataclass
class Photo:
    path: Path
    objects: list[HandBox]
    split: str
    group: str = ""


def hands_dataset(split: Optional[str] = None) -> list[Photo]:
    """hands-dataset photos of ``split`` ("train"/"test"/None for all) with their hand boxes."""
    root = data_root() / "hands-dataset"
    m = source_map()["hands-dataset"]
    with open(root / "annotations.json", encoding="utf-8") as f:
        rows = json.load(f)
    out = []
    for r in rows:
        if split is not None and r["split"] != split:
            continue
        objs = [HandBox(m.get(o["label"]), o["label"], [float(v) for v in o["box"]]) for o in r["objects"]]
        out.append(Photo(root / r["file"], objs, r["split"]))
    return out


def sign_digits(split: Optional[str] = None) -> list[Photo]:
    """sign-language-digits photos (one hand each, box unknown = []) split by person."""
    root = data_root() / "sign-language-digits"
    m = source_map()["sign-language-digits"]
    every = int(source_map()["sign-language-digits-test-every"])
    items = []
    for d in sorted(p for p in root.iterdir() if p.is_dir()):
        for f in d.iterdir():
            num = re.findall(r"\d+", f.stem)
            if f.suffix.lower() in (".jpg", ".jpeg", ".png") and num:
                items.append((int(num[-1]), d.name, f))
    items.sort()
    out, person, prev_num, prev_digit = [], -1, None, None
    for num, digit, f in items:
        if prev_num is None or int(digit) <= int(prev_digit) or num - prev_num > 3:
            person += 1
        prev_num, prev_digit = num, digit
        s = "test" if person % every == every - 1 else "train"
        if split is None or s == split:
            out.append(Photo(f, [HandBox(m[digit], digit, [])], s, group=f"p{person}"))
    return out


def hand_keypoints(split: Optional[str] = None) -> tuple[np.ndarray, list[str]]:
    """hand-keypoints rows: (N, 21, 2) keypoints (wrist-relative, scaled) and, per row, what its
    label stands for: a posture, or "open" (train_landmarks.hand_keypoint_targets)."""
    root = data_root() / "hand-keypoints"
    m = source_map()["hand-keypoints"]
    tail = float(source_map()["hand-keypoints-test-tail"])
    raw = np.loadtxt(root / "keypoint.csv", delimiter=",", dtype=np.float64)
    test = np.zeros(len(raw), bool)
    for v in np.unique(raw[:, 0]):
        rows = np.flatnonzero(raw[:, 0] == v)
        test[rows[int(round((1 - tail) * len(rows))):]] = True
    if split is not None:
        raw = raw[test == (split == "test")]
    labels = [m[str(int(v))] for v in raw[:, 0]]
    return raw[:, 1:].reshape(-1, 21, 2), labels
