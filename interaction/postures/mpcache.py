"""MediaPipe landmarks of the real photos, computed once and cached under var/postures/ (the
photos are read-only data; the landmarks feed the classifier's training and evaluation)."""
from __future__ import annotations

import json
from pathlib import Path
from typing import Iterable, Optional

import numpy as np
from PIL import Image

from interaction.postures.landmarks import HandLandmarks, MediaPipeHands, landmark_complexity
from interaction.postures.realdata import CACHE_DIR, Photo


TRAIN_COMPLEXITY = 1   # the full hand model: its keypoints are the more exact ones to learn from


def _cache_file(source: str, complexity: int) -> Path:
    return CACHE_DIR / "mediapipe" / f"{source}-{('lite', 'full')[complexity]}.json"


def photo_landmarks(photos: Iterable[Photo], source: str,
                    complexity: Optional[int] = None) -> dict[str, list[HandLandmarks]]:
    """{photo path: hands MediaPipe finds in it}, cached per source and hand landmark model:
    ``complexity`` 0 (lite) or 1 (full), None for the one detection runs with
    (``HEX_POSTURE_LANDMARKS_COMPLEXITY``). Training reads the full model's keypoints
    (``TRAIN_COMPLEXITY``), so a trained model does not depend on the runtime setting."""
    complexity = landmark_complexity() if complexity is None else int(complexity)
    f = _cache_file(source, complexity)
    cache = json.loads(f.read_text()) if f.exists() else {}
    hands = None
    dirty = 0
    photos = list(photos)
    for ph in photos:
        key = str(ph.path)
        if key in cache:
            continue
        if hands is None:
            hands = MediaPipeHands(model_complexity=complexity)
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
