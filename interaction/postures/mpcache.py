"""MediaPipe landmarks of the real photos, computed once and cached under var/postures/ (the
photos are read-only data; the landmarks feed the classifier's training and evaluation)."""
from __future__ import annotations

import json
from pathlib import Path
from typing import Iterable

import numpy as np
from PIL import Image

from interaction.postures.landmarks import HandLandmarks, MediaPipeHands
from interaction.postures.realdata import CACHE_DIR, Photo


def _cache_file(source: str) -> Path:
    return CACHE_DIR / "mediapipe" / f"{source}.json"


def photo_landmarks(photos: Iterable[Photo], source: str) -> dict[str, list[HandLandmarks]]:
    """{photo path: hands MediaPipe finds in it}, cached per source."""
    f = _cache_file(source)
    cache = json.loads(f.read_text()) if f.exists() else {}
    hands = None
    dirty = 0
    photos = list(photos)
    for ph in photos:
        key = str(ph.path)
        if key in cache:
            continue
        if hands is None:
            hands = MediaPipeHands()
        rgb = np.asarray(Image.open(ph.path).convert("RGB"))
        cache[key] = [{"kp": h.keypoints.round(2).tolist(), "hand": h.hand, "score": round(h.hand_score, 3)}
                      for h in hands.process(rgb)]
        dirty += 1
        if dirty % 200 == 0:
            _save(f, cache)
    if dirty:
        _save(f, cache)
    return {str(ph.path): [HandLandmarks(np.array(h["kp"]), h["hand"], h["score"]) for h in cache[str(ph.path)]]
            for ph in photos}


def _save(f: Path, cache: dict) -> None:
    f.parent.mkdir(parents=True, exist_ok=True)
    tmp = f.with_suffix(".tmp")
    tmp.write_text(json.dumps(cache))
    tmp.replace(f)
